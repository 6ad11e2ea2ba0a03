//! One scene file per bug found (by the stress run or a user), under `tests/regressions/`: each starts with
//! `# regression: <cause>` and must keep every invariant of the stress run, on the exact side and on every
//! engine, under the same watchdog.

use std::path::Path;
use std::time::{Duration, Instant};

use impact_xcheck::scene::Scene;
use impact_xcheck::stress::{self, run_bounded, Outcome};

use super::common::root;

/// Longest one regression scene may take.
const LIMIT: Duration = Duration::from_secs(20);

#[test]
fn every_regression_scene_keeps_the_invariants() {
    let dir = root().join("tests/regressions");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 4, "the regression scenes are there");
    let mut failures = String::new();
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        // After the schema directive (which editors read on the first line).
        let cause = text.lines().find(|l| !l.starts_with("#:schema")).and_then(|l| l.strip_prefix("# regression: "));
        assert!(
            cause.is_some_and(|c| !c.trim().is_empty()),
            "{}: first line after `#:schema`: `# regression: <cause>`",
            file.display()
        );
        let scene = Scene::parse(&text, Path::new(&file)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(Some(scene.name.as_str()), file.file_stem().and_then(|s| s.to_str()), "scene name = file name");
        let (name, body) = (scene.name.clone(), text.clone());
        let c = match run_bounded(
            move || stress::run_case(&name, &body, &scene, impact_xcheck::engine::built()),
            Instant::now() + LIMIT,
        ) {
            Outcome::Done(c) => c,
            other => panic!("{}: {other:?}", file.display()),
        };
        println!(
            "{}: {} analytic impacts ({}), engines {:?}, {} violations; cause: {}",
            c.name,
            c.measurements.analytic_impacts,
            c.measurements.termination,
            c.measurements.engines.iter().map(|e| (e.engine, e.impacts)).collect::<Vec<_>>(),
            c.findings.len(),
            cause.unwrap()
        );
        for f in &c.findings {
            failures.push_str(&format!("\n{}: [{:?}, {}] {}", file.display(), f.kind, f.side, f.detail));
        }
    }
    assert!(failures.is_empty(), "{failures}");
}
