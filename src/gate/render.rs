//! Verdicts as terminal lines, JUnit XML (one test suite per scene, one test case per metric) and a Markdown
//! summary for a CI job.

use std::fmt::Write;

use super::verdict::{Status, Verdict};
use super::{fmt_num, fmt_pct, Gate, Metric};

/// Counts of each status, as "6 agree, 14 known deviation, 1 regressed" (zero counts left out).
pub fn counts<I: IntoIterator<Item = Status>>(statuses: I) -> String {
    let mut n = [0usize; 5];
    for s in statuses {
        n[Status::ALL.iter().position(|x| *x == s).expect("every status is listed")] += 1;
    }
    let parts: Vec<String> =
        Status::ALL.iter().zip(n).filter(|(_, k)| *k > 0).map(|(s, k)| format!("{k} {}", s.counted(k))).collect();
    if parts.is_empty() {
        "none".into()
    } else {
        parts.join(", ")
    }
}

/// The scene's largest disagreement in words: "tangential (friction) impulse off by 33.3 % (known deviation)".
pub fn in_words(v: &Verdict) -> String {
    let less_more = |more: f64| if more < 0.0 { "less" } else { "more" };
    let how = match (v.metric, v.measured.signed) {
        (Metric::CycleWorkRel, Some(more)) if v.measured.value > 0.0 => {
            let amount = fmt_pct(v.measured.value);
            return format!("the engine dissipates {amount} {} friction work per platform cycle", less_more(more));
        }
        (Metric::FrictionWork, Some(more)) if v.measured.value > 0.0 => {
            return format!(
                "the engine dissipates {} J {} by friction ({})",
                fmt_num(v.measured.raw),
                less_more(more),
                v.unit.format(v.measured.value)
            );
        }
        // `e` is the error along the reference impulse's direction: below -1 the engine's points the other way.
        (Metric::LambdaNRel | Metric::LambdaHRel, Some(e)) if e < -1.0 => {
            format!("of the opposite sign (off by {})", v.unit.format(v.measured.value))
        }
        (Metric::LambdaNRel | Metric::LambdaHRel, Some(e)) if e != 0.0 => {
            format!("{} {}", if e < 0.0 { "short by" } else { "over by" }, v.unit.format(v.measured.value))
        }
        (m, _) if m.is_count() => return format!("{}: {}", m.quantity(), fmt_num(v.measured.value)),
        _ => format!("off by {}", v.unit.format(v.measured.value)),
    };
    format!("{} {how}", v.metric.quantity())
}

/// Failing verdicts and undocumented records, one line each, with what to do.
pub fn failures(verdicts: &[Verdict], gate: &Gate) -> String {
    let mut s = String::new();
    for v in verdicts.iter().filter(|v| v.status.fails()) {
        let _ = writeln!(s, "{} {}: {}: {}", v.status.name().to_uppercase(), v.scene, v.metric, v.advice());
    }
    let undocumented = gate.undocumented();
    let mut scenes: Vec<&str> = undocumented.iter().map(|(s, _)| s.as_str()).collect();
    scenes.dedup();
    for scene in scenes {
        let metrics: Vec<&str> = undocumented.iter().filter(|(s, _)| s == scene).map(|(_, m)| m.name()).collect();
        let _ = writeln!(
            s,
            "UNDOCUMENTED {scene}: {}: recorded without a finding: name one in {} ([deviations.{scene}.<metric>] finding)",
            metrics.join(", "),
            gate.deviations.file.display()
        );
    }
    s
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace('\'', "&apos;")
}

/// JUnit XML of all verdicts: failing verdicts are failures, known deviations pass with their finding in
/// `system-out`, and undocumented records fail in a `records` suite.
pub fn junit(verdicts: &[Verdict], gate: &Gate) -> String {
    let mut scenes: Vec<&str> = verdicts.iter().map(|v| v.scene.as_str()).collect();
    scenes.dedup();
    let undocumented = gate.undocumented();
    let failures = verdicts.iter().filter(|v| v.status.fails()).count() + undocumented.len();
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        s,
        "<testsuites name=\"xcheck\" tests=\"{}\" failures=\"{failures}\">",
        verdicts.len() + undocumented.len()
    );
    for scene in scenes {
        let vs: Vec<&Verdict> = verdicts.iter().filter(|v| v.scene == scene).collect();
        let f = vs.iter().filter(|v| v.status.fails()).count();
        let _ = writeln!(s, "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{f}\">", xml_escape(scene), vs.len());
        for v in vs {
            let _ =
                write!(s, "    <testcase classname=\"xcheck.{}\" name=\"{}\" time=\"0\"", xml_escape(scene), v.metric);
            if v.status.fails() {
                let msg = format!("{}: {}", v.status, v.advice());
                let _ = writeln!(s, ">\n      <failure message=\"{}\"/>\n    </testcase>", xml_escape(&msg));
            } else if v.status == Status::KnownDeviation {
                let msg = format!(
                    "known deviation: {} (agreement {}): {}",
                    v.unit.format(v.measured.value),
                    v.unit.format(v.agreement),
                    gate.finding_text(v).unwrap_or("no finding written")
                );
                let _ = writeln!(s, ">\n      <system-out>{}</system-out>\n    </testcase>", xml_escape(&msg));
            } else {
                let _ = writeln!(s, "/>");
            }
        }
        let _ = writeln!(s, "  </testsuite>");
    }
    if !undocumented.is_empty() {
        let _ = writeln!(s, "  <testsuite name=\"records\" tests=\"{0}\" failures=\"{0}\">", undocumented.len());
        for (scene, metric) in &undocumented {
            let _ = writeln!(
                s,
                "    <testcase classname=\"xcheck.records\" name=\"{}.{metric}\" time=\"0\">\n      <failure \
                 message=\"recorded deviation without a finding\"/>\n    </testcase>",
                xml_escape(scene)
            );
        }
        let _ = writeln!(s, "  </testsuite>");
    }
    s.push_str("</testsuites>\n");
    s
}

/// Markdown: a headline, then every verdict that is not plain agreement (failures first), then the counts.
pub fn markdown(verdicts: &[Verdict], gate: &Gate) -> String {
    let failed = verdicts.iter().filter(|v| v.status.fails()).count() + gate.undocumented().len();
    let mut s = format!(
        "### xcheck gate: {}\n\n{} metrics: {}.\n\n",
        if failed == 0 { "no regression (agreement or known deviations)" } else { "FAILED" },
        verdicts.len(),
        counts(verdicts.iter().map(|v| v.status))
    );
    let mut shown: Vec<&Verdict> = verdicts.iter().filter(|v| v.status != Status::Agrees).collect();
    shown.sort_by_key(|v| std::cmp::Reverse(v.status));
    if !shown.is_empty() {
        s.push_str("| scene | metric | value | agreement | recorded band | verdict | finding |\n|---|---|---:|---:|---:|---|---|\n");
        for v in shown {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} |",
                v.scene,
                v.metric,
                v.unit.format(v.measured.value),
                v.unit.format(v.agreement),
                v.band.map_or("-".into(), |[lo, hi]| v.unit.format_range(lo, hi)),
                if v.status.fails() { format!("**{}**", v.status) } else { v.status.to_string() },
                gate.finding_text(v).unwrap_or("-").replace('|', "\\|")
            );
        }
    }
    let agree = verdicts.iter().filter(|v| v.status == Status::Agrees).count();
    let _ = writeln!(s, "\n{agree} metrics agree with exact mechanics (not listed).");
    for (scene, metric) in gate.undocumented() {
        let _ = writeln!(s, "- **undocumented**: {scene} / {metric}: the recorded deviation has no finding");
    }
    s
}

/// The findings of a deviations file as a Markdown list, one item per finding with the scenes and metrics it
/// explains (README's "What the comparison shows" is this list, checked by a test).
pub fn findings_markdown(d: &super::Deviations) -> String {
    let mut s = String::new();
    for (id, f) in &d.findings {
        let records: Vec<&(String, Metric)> =
            d.records.iter().filter(|(_, r)| &r.finding == id).map(|(k, _)| k).collect();
        let mut scenes: Vec<&str> = records.iter().map(|(s, _)| s.as_str()).collect();
        scenes.dedup();
        let _ = writeln!(
            s,
            "- **{id}**: {}{} *({} records in {})*",
            f.text,
            f.upstream.as_ref().map_or(String::new(), |u| format!(" Upstream: {u}.")),
            records.len(),
            scenes.join(", ")
        );
    }
    s
}
