//! The CI gate: passes on the reference suite with the pinned engine, fails (exit 1, metric named) when the
//! engine is given a wrong restitution or friction, exits 2 on a bad tolerance file.

mod common;

use common::{root, xcheck};

#[test]
fn the_reference_suite_passes_the_gate_and_writes_junit_and_markdown() {
    let dir = tempfile::tempdir().unwrap();
    let junit = dir.path().join("gate.xml");
    let md = dir.path().join("gate.md");
    let out = xcheck(&["check", "--junit", junit.to_str().unwrap(), "--markdown", md.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let xml = std::fs::read_to_string(&junit).unwrap();
    let scenes = std::fs::read_dir(root().join("reference/scenes")).unwrap().count();
    assert!(xml.starts_with("<?xml") && xml.trim_end().ends_with("</testsuites>"));
    assert_eq!(xml.matches("<testsuite ").count(), scenes);
    assert_eq!(xml.matches("<testcase ").count(), impact_xcheck::gate::METRICS.len() * scenes);
    assert_eq!(xml.matches("<failure").count(), 0);
    let table = std::fs::read_to_string(&md).unwrap();
    assert!(table.contains("| scene | metric | value | bound | verdict |"));
    assert_eq!(table.matches("| pass |").count(), impact_xcheck::gate::METRICS.len() * scenes);
}

#[test]
fn a_wrong_engine_restitution_fails_the_gate() {
    let dir = tempfile::tempdir().unwrap();
    let junit = dir.path().join("gate.xml");
    let out = xcheck(&[
        "check",
        "reference/scenes/paper-fitted-newton-frictionless.toml",
        "--override-engine-restitution",
        "0.9",
        "--junit",
        junit.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("FAIL paper-fitted-newton-frictionless: g_ne"), "the failing metric is named");
    assert!(stdout.contains("exceeds"), "and by how much");
    assert!(std::fs::read_to_string(&junit).unwrap().contains("<failure message=\"g_ne"));
}

#[test]
fn a_wrong_engine_friction_fails_the_gate() {
    let out = xcheck(&["check", "reference/scenes/disk-oblique-stick.toml", "--override-engine-mu", "0.1"]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("FAIL disk-oblique-stick: lambda_h_rel"));
}

#[test]
fn a_bad_tolerance_file_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(root().join("reference/tolerances.toml")).unwrap();
    let cases = [
        ("negative bound", good.replacen("impact_time = 1.5e-3", "impact_time = -1.0", 1), "impact_time"),
        ("missing default", good.replacen("lambda_n_rel = 0.01\n", "", 1), "lambda_n_rel"),
        ("unknown metric", good.replacen("[default]\n", "[default]\nspeed = 1.0\n", 1), "speed"),
        ("not TOML", "[default\n".to_string(), "TOML parse error"),
    ];
    for (what, text, needle) in cases {
        let f = dir.path().join("tol.toml");
        std::fs::write(&f, text).unwrap();
        let out = xcheck(&["check", "reference/scenes/disk-oblique-stick.toml", "--tolerances", f.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{what}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("tol.toml") && stderr.contains(needle), "{what}: {stderr}");
    }
}
