//! The gate's verdicts as JUnit XML: one test suite per scene, one test case per metric; failing verdicts are
//! failures, known deviations pass with their finding in `system-out`, undocumented records fail in a
//! `records` suite.

use std::fmt::Write;

use super::text::xml;
use super::words;
use crate::gate::{Gate, Status, Verdict};
use crate::model::EngineId;

/// JUnit XML of all verdicts: failing verdicts are failures, known deviations pass with their finding in
/// `system-out`, and undocumented records fail in a `records` suite.
pub fn junit(verdicts: &[Verdict], gate: &Gate) -> String {
    // One suite per engine and scene, in the verdicts' order.
    let mut suites: Vec<(EngineId, &str)> = Vec::new();
    for v in verdicts {
        if suites.last() != Some(&(v.engine, v.scene.as_str())) {
            suites.push((v.engine, v.scene.as_str()));
        }
    }
    let undocumented = gate.undocumented();
    // A gate that judged nothing has not passed: it is one failing test case, never an empty (green) file.
    let nothing = verdicts.is_empty();
    let failures = verdicts.iter().filter(|v| v.status.fails()).count() + undocumented.len() + usize::from(nothing);
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        s,
        "<testsuites name=\"xcheck\" tests=\"{}\" failures=\"{failures}\">",
        verdicts.len() + undocumented.len() + usize::from(nothing)
    );
    if nothing {
        let _ = writeln!(
            s,
            "  <testsuite name=\"gate\" tests=\"1\" failures=\"1\">\n    <testcase classname=\"xcheck.gate\" \
             name=\"judged\" time=\"0\">\n      <failure message=\"no metric was judged: no scene was compared in \
             any engine\"/>\n    </testcase>\n  </testsuite>"
        );
    }
    for (engine, scene) in suites {
        let vs: Vec<&Verdict> = verdicts.iter().filter(|v| v.engine == engine && v.scene == scene).collect();
        let f = vs.iter().filter(|v| v.status.fails()).count();
        let name = format!("{engine}.{scene}");
        let _ = writeln!(s, "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{f}\">", xml(&name), vs.len());
        for v in vs {
            let _ = write!(s, "    <testcase classname=\"xcheck.{}\" name=\"{}\" time=\"0\"", xml(&name), v.metric);
            if v.status.fails() {
                let msg = format!("{}: {}", words::status(v.status), words::advice(v, gate));
                let _ = writeln!(s, ">\n      <failure message=\"{}\"/>\n    </testcase>", xml(&msg));
            } else if v.status == Status::KnownDeviation {
                let msg = format!(
                    "known deviation: {} (agreement {}): {}",
                    words::value(v.unit, v.measured.value),
                    words::value(v.unit, v.agreement),
                    gate.finding_text(v).unwrap_or("no finding written")
                );
                let _ = writeln!(s, ">\n      <system-out>{}</system-out>\n    </testcase>", xml(&msg));
            } else {
                let _ = writeln!(s, "/>");
            }
        }
        let _ = writeln!(s, "  </testsuite>");
    }
    if !undocumented.is_empty() {
        let _ = writeln!(s, "  <testsuite name=\"records\" tests=\"{0}\" failures=\"{0}\">", undocumented.len());
        for k in &undocumented {
            let _ = writeln!(
                s,
                "    <testcase classname=\"xcheck.records\" name=\"{}.{}.{}\" time=\"0\">\n      <failure \
                 message=\"recorded deviation without a finding\"/>\n    </testcase>",
                k.engine,
                xml(&k.scene),
                k.metric
            );
        }
        let _ = writeln!(s, "  </testsuite>");
    }
    s.push_str("</testsuites>\n");
    s
}
