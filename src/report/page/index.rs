//! The suite index: first a figure of where the engines differ from exact mechanics (a row per finding, a
//! marker per engine at its largest effect, see [`crate::report::findings`]), then the same as a table (one row
//! per finding, one column per engine, so that a reader sees at a glance which deviations the engines share and
//! which belong to one), then every scene with each engine's verdict.

use std::fmt::Write;

use super::scene::figure_html;
use super::verdicts::status_cell;
use crate::gate::{Gate, Status, Verdict};
use crate::model::EngineId;
use crate::present::html::{esc, page};
use crate::present::words::{self, in_words};
use crate::report::figure::Figure;

/// One engine's part of an index row.
#[derive(Clone, Debug, PartialEq)]
pub struct IndexEngine {
    /// The engine.
    pub engine: EngineId,
    /// Its settings in short.
    pub settings: String,
    /// Its impacts.
    pub impacts: usize,
    /// Its verdict on the scene (the worst of its metrics), if judged.
    pub verdict: Option<Status>,
    /// Its largest deviation in words, when it does not agree.
    pub largest: Option<String>,
}

/// One row of the suite index.
#[derive(Clone, Debug, PartialEq)]
pub struct IndexRow {
    /// The scene's name.
    pub scene: String,
    /// `law / friction model` of the scene's own contact law.
    pub law: String,
    /// Impacts of the exact run.
    pub exact_impacts: usize,
    /// Each engine that ran.
    pub engines: Vec<IndexEngine>,
    /// Every metric's verdict, every engine's.
    pub verdicts: Vec<Verdict>,
}

/// The deviations one finding (or one kind of unexplained deviation) stands for.
struct Group<'a> {
    text: String,
    upstream: Option<String>,
    /// Where it sits in each engine's source.
    source: Vec<(EngineId, String)>,
    worst: Status,
    verdicts: Vec<&'a Verdict>,
}

impl Group<'_> {
    /// The verdicts of engine `e`.
    fn of(&self, e: EngineId) -> Vec<&Verdict> {
        self.verdicts.iter().copied().filter(|v| v.engine == e).collect()
    }
}

/// The most important verdict of a list: of the most important metric, the farthest outside.
fn headline<'a>(vs: &[&'a Verdict]) -> Option<&'a Verdict> {
    vs.iter()
        .copied()
        .max_by(|a, c| c.metric.importance().cmp(&a.metric.importance()).then(a.excess().total_cmp(&c.excess())))
}

/// The scenes of `vs`, each once, in order.
fn scenes<'a>(vs: &[&'a Verdict]) -> Vec<&'a str> {
    let mut s: Vec<&str> = Vec::new();
    for v in vs {
        if !s.contains(&v.scene.as_str()) {
            s.push(&v.scene);
        }
    }
    s
}

/// One engine's cell of a finding's row: its largest effect, the scenes it shows in, its verdict.
fn engine_cell(vs: &[&Verdict]) -> String {
    let Some(top) = headline(vs) else { return "<td class=\"l\">-</td>".into() };
    let worst = vs.iter().map(|v| v.status).max().unwrap_or(Status::Agrees);
    let links: Vec<String> = scenes(vs).iter().map(|s| format!("<a href=\"{0}/index.html\">{0}</a>", esc(s))).collect();
    let mut metrics: Vec<&str> = vs.iter().map(|v| v.metric.name()).collect();
    metrics.sort();
    metrics.dedup();
    format!(
        "<td class=\"l\"><span class=\"{}\">{}</span>: <b>{}</b><br/>{}; agreement {}<br/>in {}<br/><small>{}</small></td>",
        words::css(worst),
        words::status(worst),
        esc(&in_words(top)),
        esc(&top.scene),
        esc(&words::value(top.unit, top.agreement)),
        links.join(", "),
        esc(&metrics.join(", "))
    )
}

/// "Where the engines differ from exact mechanics": one row per finding (and per kind of unexplained deviation),
/// most important first, one column per engine.
fn findings_table(rows: &[IndexRow], engines: &[EngineId], gate: &Gate) -> String {
    let mut groups: Vec<Group> = Vec::new();
    for v in rows.iter().flat_map(|r| &r.verdicts).filter(|v| v.status != Status::Agrees) {
        let finding = v.finding.as_deref().and_then(|id| gate.deviations.findings.get(id));
        let (text, upstream, source) = match finding {
            Some(f) => (f.text.clone(), f.upstream.clone(), f.source.iter().map(|(e, s)| (*e, s.clone())).collect()),
            None if v.is_recorded() => ("Recorded, but no finding written yet".to_string(), None, Vec::new()),
            None => ("Not recorded: a new deviation".to_string(), None, Vec::new()),
        };
        match groups.iter_mut().find(|g| g.text == text) {
            Some(g) => {
                g.worst = g.worst.max(v.status);
                g.verdicts.push(v);
            }
            None => groups.push(Group { text, upstream, source, worst: v.status, verdicts: vec![v] }),
        }
    }
    let title = format!(
        "<h2>Where {} differ{} from exact mechanics</h2>\n",
        engines.iter().map(|e| e.name()).collect::<Vec<_>>().join(" and "),
        if engines.len() == 1 { "s" } else { "" }
    );
    if groups.is_empty() {
        return format!("{title}<p class=\"agrees\">Nowhere: every metric of every scene agrees.</p>\n");
    }
    // Most important first: the worst verdict, then the most important metric, then the most scenes.
    let importance = |g: &Group| headline(&g.verdicts).map_or(usize::MAX, |v| v.metric.importance());
    groups.sort_by(|a, c| {
        c.worst
            .cmp(&a.worst)
            .then(importance(a).cmp(&importance(c)))
            .then(scenes(&c.verdicts).len().cmp(&scenes(&a.verdicts).len()))
    });
    let mut b = title;
    let heads: String = engines.iter().map(|e| format!("<th class=\"l\">{e}</th>")).collect();
    let _ = writeln!(
        b,
        "<table class=\"findings\">\n<tr><th class=\"l\">finding</th>{heads}<th class=\"l\">verdict</th></tr>"
    );
    for g in &groups {
        let cells: String = engines.iter().map(|&e| engine_cell(&g.of(e))).collect();
        let sources: String = g.source.iter().map(|(e, s)| format!("<br/><small>in {e}: {}</small>", esc(s))).collect();
        let _ = writeln!(
            b,
            "<tr><td class=\"l\">{}{}{sources}</td>{cells}{}</tr>",
            esc(&g.text),
            g.upstream.as_ref().map_or(String::new(), |u| format!(" <small>(upstream: {})</small>", esc(u))),
            status_cell(g.worst)
        );
    }
    b.push_str("</table>\n");
    b
}

/// The engines of the index's rows, each once, in the order they first appear.
pub fn index_engines(rows: &[IndexRow]) -> Vec<EngineId> {
    let mut engines: Vec<EngineId> = Vec::new();
    for e in rows.iter().flat_map(|r| &r.engines) {
        if !engines.contains(&e.engine) {
            engines.push(e.engine);
        }
    }
    engines
}

/// The suite index: the verdict line, the findings `figure` (when there is one), where the engines differ from
/// exact mechanics, then every scene with each engine's verdict.
pub fn index_page(rows: &[IndexRow], gate: Option<&Gate>, figure: Option<&Figure>) -> String {
    let engines = index_engines(rows);
    let statuses: Vec<Status> =
        rows.iter().filter(|r| !r.verdicts.is_empty()).map(|r| crate::gate::verdict::worst(&r.verdicts)).collect();
    let failing = statuses.iter().filter(|s| s.fails()).count();
    let names = if engines.is_empty() {
        "the exact model".to_string()
    } else {
        engines.iter().map(|e| e.name()).collect::<Vec<_>>().join(" and ")
    };
    let mut b = format!(
        "<h1>impact-xcheck: {names} against exact impact mechanics</h1>\n<p class=\"verdict {}\">{} scenes: {}.{}</p>\n",
        if failing > 0 { "bad" } else if statuses.iter().all(|s| *s == Status::Agrees) { "agrees" } else { "known" },
        rows.len(),
        esc(&words::counts(statuses.iter().copied())),
        if failing > 0 { " The gate fails: see the red rows." } else { "" }
    );
    if let Some(f) = figure {
        b.push_str(&figure_html(f));
    }
    if let Some(g) = gate.filter(|_| !engines.is_empty()) {
        b.push_str(&findings_table(rows, &engines, g));
    }
    let heads: String = engines
        .iter()
        .map(|e| {
            format!("<th>{e} impacts</th><th class=\"l\">{e} verdict</th><th class=\"l\">{e}: largest deviation</th>")
        })
        .collect();
    let _ = writeln!(
        b,
        "<h2>Scenes</h2>\n<table>\n<tr><th class=\"l\">scene</th><th class=\"l\">law / friction</th><th>exact impacts</th>{heads}</tr>"
    );
    for r in rows {
        let mut cells = String::new();
        for &e in &engines {
            match r.engines.iter().find(|x| x.engine == e) {
                Some(x) => {
                    let verdict = x.verdict.map_or("<td class=\"l\">not judged</td>".to_string(), status_cell);
                    let _ = write!(
                        cells,
                        "<td>{}</td>{verdict}<td class=\"l\">{}</td>",
                        x.impacts,
                        esc(x.largest.as_deref().unwrap_or("-"))
                    );
                }
                None => cells.push_str("<td>-</td><td class=\"l\">not run</td><td class=\"l\">-</td>"),
            }
        }
        let _ = writeln!(
            b,
            "<tr><td class=\"l\"><a href=\"{s}/index.html\">{s}</a></td><td class=\"l\">{}</td><td>{}</td>{cells}</tr>",
            esc(&r.law),
            r.exact_impacts,
            s = esc(&r.scene)
        );
    }
    b.push_str(
        "</table>\n<p>Each scene page has its verdicts, figures, observations and impact tables; summary.json beside \
         it has every number. Green: agrees with exact mechanics; amber: a known deviation (outside agreement, \
         inside its recorded band); blue: improved (the record is stale); red: regressed or a new deviation.</p>\n",
    );
    page("impact-xcheck: reference suite", &b)
}
