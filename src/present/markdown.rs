//! The gate's verdicts as Markdown (a CI job's step summary) and the findings of a deviations file as a list.

use std::fmt::Write;

use super::text::markdown_cell;
use super::words;
use crate::gate::{Deviations, Gate, RecordKey, Status, Verdict};
use crate::model::EngineId;

/// Markdown: a headline, then every verdict that is not plain agreement (failures first), then the counts.
pub fn markdown(verdicts: &[Verdict], gate: &Gate) -> String {
    let failed = verdicts.iter().filter(|v| v.status.fails()).count() + gate.undocumented().len();
    let mut s = format!(
        "### xcheck gate: {}\n\n{} metrics: {}.\n\n",
        if failed == 0 { "no regression (agreement or known deviations)" } else { "FAILED" },
        verdicts.len(),
        words::counts(verdicts.iter().map(|v| v.status))
    );
    let mut shown: Vec<&Verdict> = verdicts.iter().filter(|v| v.status != Status::Agrees).collect();
    shown.sort_by_key(|v| std::cmp::Reverse(v.status));
    if !shown.is_empty() {
        s.push_str(
            "| engine | scene | metric | value | agreement | recorded band | verdict | finding |\n\
             |---|---|---|---:|---:|---:|---|---|\n",
        );
        for v in shown {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                v.engine,
                markdown_cell(&v.scene),
                v.metric,
                words::value(v.unit, v.measured.value),
                words::value(v.unit, v.agreement),
                v.band.map_or("-".into(), |[lo, hi]| words::range(v.unit, lo, hi)),
                if v.status.fails() {
                    format!("**{}**", words::status(v.status))
                } else {
                    words::status(v.status).into()
                },
                markdown_cell(gate.finding_text(v).unwrap_or("-"))
            );
        }
    }
    let agree = verdicts.iter().filter(|v| v.status == Status::Agrees).count();
    let _ = writeln!(s, "\n{agree} metrics agree with exact mechanics (not listed).");
    for k in gate.undocumented() {
        let _ = writeln!(
            s,
            "- **undocumented**: {} / {} / {}: the recorded deviation has no finding",
            k.engine,
            markdown_cell(&k.scene),
            k.metric
        );
    }
    s
}

/// The findings of a deviations file as a Markdown list, one item per finding with the engines, scenes and
/// records it explains (docs/verdicts.md's list is this, checked by a test).
pub fn findings_markdown(d: &Deviations) -> String {
    let mut s = String::new();
    for (id, f) in &d.findings {
        let records: Vec<&RecordKey> =
            d.records.iter().filter(|(_, r)| r.finding.as_ref() == Some(id)).map(|(k, _)| k).collect();
        let mut per_engine: Vec<String> = Vec::new();
        for engine in EngineId::ALL {
            let mut scenes: Vec<&str> =
                records.iter().filter(|k| k.engine == engine).map(|k| k.scene.as_str()).collect();
            scenes.dedup();
            if !scenes.is_empty() {
                per_engine.push(format!("{engine}: {}", scenes.join(", ")));
            }
        }
        let sources: String = f.source.iter().map(|(e, src)| format!(" In {e}: {src}.")).collect();
        let _ = writeln!(
            s,
            "- **{id}**: {}{}{sources} *({} records; {})*",
            f.text,
            f.upstream.as_ref().map_or(String::new(), |u| format!(" Upstream: {u}.")),
            records.len(),
            per_engine.join("; ")
        );
    }
    s
}
