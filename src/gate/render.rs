//! Verdicts as a terminal list, JUnit XML (one test suite per scene, one test case per metric) and a
//! Markdown table for a CI job summary.

use std::fmt::Write;

use super::Verdict;

fn fmt_bound(b: f64) -> String {
    if b.is_infinite() {
        "off".to_string()
    } else {
        format!("{b:.3e}")
    }
}

/// Failing verdicts, one line each, with how far outside they are.
pub fn failures(verdicts: &[Verdict]) -> String {
    let mut s = String::new();
    for v in verdicts.iter().filter(|v| !v.pass) {
        let _ = writeln!(
            s,
            "FAIL {}: {} = {:.4e} exceeds {} by {:.4e} ({:.1}x)",
            v.scene,
            v.metric,
            v.value,
            fmt_bound(v.bound),
            v.value - v.bound,
            if v.bound > 0.0 { v.value / v.bound } else { f64::INFINITY }
        );
    }
    s
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace('\'', "&apos;")
}

/// JUnit XML of all verdicts.
pub fn junit(verdicts: &[Verdict]) -> String {
    let mut scenes: Vec<&str> = verdicts.iter().map(|v| v.scene.as_str()).collect();
    scenes.dedup();
    let failures = verdicts.iter().filter(|v| !v.pass).count();
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(s, "<testsuites name=\"xcheck\" tests=\"{}\" failures=\"{failures}\">", verdicts.len());
    for scene in scenes {
        let vs: Vec<&Verdict> = verdicts.iter().filter(|v| v.scene == scene).collect();
        let f = vs.iter().filter(|v| !v.pass).count();
        let _ = writeln!(s, "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{f}\">", xml_escape(scene), vs.len());
        for v in vs {
            let name = xml_escape(&v.metric);
            let _ = write!(s, "    <testcase classname=\"xcheck.{}\" name=\"{name}\" time=\"0\"", xml_escape(scene));
            if v.pass {
                let _ = writeln!(s, "/>");
            } else {
                let msg = format!("{} = {:.4e} exceeds {}", v.metric, v.value, fmt_bound(v.bound));
                let _ = writeln!(s, ">\n      <failure message=\"{}\"/>\n    </testcase>", xml_escape(&msg));
            }
        }
        let _ = writeln!(s, "  </testsuite>");
    }
    s.push_str("</testsuites>\n");
    s
}

/// Markdown table of all verdicts.
pub fn markdown(verdicts: &[Verdict]) -> String {
    let failed = verdicts.iter().filter(|v| !v.pass).count();
    let mut s = format!(
        "### xcheck gate: {}\n\n{} checks, {failed} failed.\n\n| scene | metric | value | bound | verdict |\n|---|---|---:|---:|---|\n",
        if failed == 0 { "pass" } else { "FAIL" },
        verdicts.len()
    );
    for v in verdicts {
        let _ = writeln!(
            s,
            "| {} | {} | {:.3e} | {} | {} |",
            v.scene,
            v.metric,
            v.value,
            fmt_bound(v.bound),
            if v.pass { "pass" } else { "**FAIL**" }
        );
    }
    s
}
