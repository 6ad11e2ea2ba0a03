//! An engine's verdicts on a scene page: its verdict line, the findings its records name, and its metrics
//! against their bounds and bands (those outside agreement first).

use std::fmt::Write;

use crate::gate::{Deviations, Status, Verdict};
use crate::model::EngineId;
use crate::present::html::esc;
use crate::present::words;

/// A verdict cell: the status in its colour.
pub fn status_cell(st: Status) -> String {
    format!("<td class=\"l {}\">{}</td>", words::css(st), words::status(st))
}

/// Each engine's verdict line, one row per engine: what a reader sees first.
pub fn verdict_lines(engines: &[EngineId], vs: &[Verdict]) -> String {
    let mut b = String::from("<h2>Verdicts</h2>\n<table class=\"verdicts\">\n");
    for &e in engines {
        let mine: Vec<Verdict> = vs.iter().filter(|v| v.engine == e).cloned().collect();
        let worst = crate::gate::verdict::worst(&mine);
        let _ = writeln!(
            b,
            "<tr><th class=\"l\">{e}</th><td class=\"l verdict {}\">{}</td></tr>",
            words::css(worst),
            esc(&words::verdict_line(&mine))
        );
    }
    b.push_str("</table>\n");
    b
}

/// Engine `engine`'s metrics: the findings its records name, the metrics outside agreement (worst first), the
/// ones that agree folded.
pub fn engine_verdicts(engine: EngineId, vs: &[Verdict], deviations: Option<&Deviations>) -> String {
    let mut sorted: Vec<&Verdict> = vs.iter().filter(|v| v.engine == engine).collect();
    sorted.sort_by(|a, c| c.status.cmp(&a.status).then(a.metric.importance().cmp(&c.metric.importance())));
    let outside = sorted.iter().filter(|v| v.status != Status::Agrees).count();
    let mut b =
        format!("<h3>{engine}: {outside} of {} metrics outside agreement with exact mechanics</h3>\n", sorted.len());
    // The findings this engine's records name, each once.
    let mut ids: Vec<&str> = Vec::new();
    for id in sorted.iter().filter_map(|v| v.finding.as_deref()) {
        if !ids.contains(&id) {
            ids.push(id);
        }
    }
    let label = |id: &str| ids.iter().position(|x| *x == id).map_or(String::new(), |k| format!("[{}]", k + 1));
    let row = |v: &Verdict| {
        format!(
            "<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td>{}<td class=\"l\">{}</td></tr>\n",
            v.metric,
            esc(v.metric.quantity()),
            esc(&words::value(v.unit, v.measured.value)),
            esc(&words::value(v.unit, v.agreement)),
            v.band.map_or("-".into(), |[lo, hi]| esc(&words::range(v.unit, lo, hi))),
            status_cell(v.status),
            match v.finding.as_deref() {
                Some(id) => label(id),
                None if v.is_recorded() => "not written".into(),
                None => String::new(),
            }
        )
    };
    let head = "<table>\n<tr><th class=\"l\">metric</th><th class=\"l\">quantity</th><th>value</th><th>agreement</th>\
                <th>recorded band</th><th class=\"l\">verdict</th><th class=\"l\">finding</th></tr>\n";
    if !ids.is_empty() {
        b.push_str("<ol class=\"findings\">\n");
        for id in &ids {
            let f = deviations.and_then(|d| d.findings.get(*id));
            let source = f.and_then(|f| f.source.get(&engine));
            let _ = writeln!(
                b,
                "<li>{}{}{}</li>",
                esc(f.map_or("(no finding written)", |f| f.text.as_str())),
                source.map_or(String::new(), |s| format!(" <small>(in {engine}: {})</small>", esc(s))),
                f.and_then(|f| f.upstream.as_ref())
                    .map_or(String::new(), |u| format!(" <small>(upstream: {})</small>", esc(u)))
            );
        }
        b.push_str("</ol>\n");
    }
    if outside > 0 {
        b.push_str(head);
        for v in sorted.iter().filter(|v| v.status != Status::Agrees) {
            b.push_str(&row(v));
        }
        b.push_str("</table>\n");
    }
    let agree: Vec<&&Verdict> = sorted.iter().filter(|v| v.status == Status::Agrees).collect();
    if !agree.is_empty() {
        let _ = writeln!(b, "<details><summary>{} metrics that agree</summary>\n{head}", agree.len());
        for v in agree {
            b.push_str(&row(v));
        }
        b.push_str("</table>\n</details>\n");
    }
    b
}
