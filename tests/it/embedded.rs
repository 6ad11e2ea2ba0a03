//! The reference suite compiled into xcheck (src/embedded.rs, build.rs): equal to this checkout's files, and
//! run outside any checkout it gives what the checkout gives.

use std::path::Path;
use std::process::Command;

use crate::common::{root, xcheck};

/// Every file under reference/ that is embedded, with its path there.
fn checkout_files() -> Vec<String> {
    let mut files = vec!["agreement.toml".to_string(), "deviations.toml".to_string()];
    for folder in ["scenes", "paper"] {
        let mut found: Vec<String> = std::fs::read_dir(root().join("reference").join(folder))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .map(|p| format!("{folder}/{}", p.file_name().unwrap().to_string_lossy()))
            .collect();
        found.sort();
        files.extend(found);
    }
    files
}

#[test]
fn the_embedded_reference_files_are_the_checkouts() {
    let files = checkout_files();
    let embedded: Vec<&str> = impact_xcheck::embedded::all().iter().map(|(p, _)| *p).collect();
    println!("{} files embedded", embedded.len());
    assert_eq!(embedded, files, "the embedded set is the checkout's set");
    for f in &files {
        let text = std::fs::read_to_string(root().join("reference").join(f)).unwrap();
        assert!(
            impact_xcheck::embedded::file(f) == Some(text.as_str()),
            "reference/{f} differs from its embedded copy"
        );
    }
    let printed = xcheck(&["agreement"]);
    assert_eq!(printed.status.code(), Some(0));
    let text = std::fs::read_to_string(root().join("reference/agreement.toml")).unwrap();
    assert_eq!(String::from_utf8_lossy(&printed.stdout), text, "`xcheck agreement` prints the bounds as they are");
}

/// Every summary.json under `dir`, by scene, as data without the fields that name where the scene was read.
fn summaries(dir: &Path) -> std::collections::BTreeMap<String, serde_json::Value> {
    let mut all = std::collections::BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path().join("summary.json");
        if p.is_file() {
            let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
            strip_sources(&mut v);
            all.insert(p.parent().unwrap().file_name().unwrap().to_string_lossy().into_owned(), v);
        }
    }
    all
}

/// Removes what depends on where the scene was read from or when it ran (file paths, run times).
fn strip_sources(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            m.retain(|k, _| !matches!(k.as_str(), "source" | "scene_file" | "wall_time_s" | "run_time_s"));
            m.values_mut().for_each(strip_sources);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(strip_sources),
        _ => {}
    }
}

#[test]
fn the_reference_suite_runs_outside_a_checkout_as_in_it() {
    let tmp = tempfile::tempdir().unwrap();
    let outside = Command::new(env!("CARGO_BIN_EXE_xcheck"))
        .current_dir(tmp.path())
        .args(["reference", "--out", "out", "--quiet"])
        .output()
        .unwrap();
    println!("{}{}", String::from_utf8_lossy(&outside.stdout), String::from_utf8_lossy(&outside.stderr));
    assert_eq!(outside.status.code(), Some(0));
    let inside_dir = tempfile::tempdir().unwrap();
    let inside = xcheck(&["run", "--out", inside_dir.path().to_str().unwrap(), "--quiet"]);
    assert_eq!(inside.status.code(), Some(0));
    let (a, b) = (summaries(&tmp.path().join("out")), summaries(inside_dir.path()));
    println!("{} scenes outside, {} in the checkout", a.len(), b.len());
    assert_eq!(a.len(), checkout_files().iter().filter(|f| f.starts_with("scenes/")).count());
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (scene, summary) in &a {
        assert!(summary == &b[scene], "{scene}: the built-in suite's summary differs from the checkout's");
    }
    // The same reports: every scene's page, its log and the suite's index.
    for scene in a.keys() {
        for f in ["index.html", "run.mcap"] {
            assert!(tmp.path().join("out").join(scene).join(f).is_file(), "{scene}/{f}");
        }
    }
    assert!(tmp.path().join("out/index.html").is_file());
    // Outside a checkout `check` with no scene judges the built-in suite, against its own records.
    let check = Command::new(env!("CARGO_BIN_EXE_xcheck")).current_dir(tmp.path()).arg("check").output().unwrap();
    let text = String::from_utf8_lossy(&check.stdout);
    println!("{text}");
    assert_eq!(check.status.code(), Some(0), "the built-in suite passes its own gate");
    assert!(text.contains("No regression"));
}

#[test]
fn the_reference_records_never_excuse_a_scene_named_like_a_reference_scene() {
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("reference/scenes/bouncing-disk.toml")).unwrap();
    let mine = tmp.path().join("bouncing-disk.toml");
    std::fs::write(&mine, text.replace("duration = 12.0", "duration = 11.0")).unwrap();
    assert_ne!(std::fs::read_to_string(&mine).unwrap(), text, "the copy differs from the reference scene");
    let reference = xcheck(&["check", "reference/scenes/bouncing-disk.toml"]);
    let judged = xcheck(&["check", mine.to_str().unwrap()]);
    let (r, j) = (String::from_utf8_lossy(&reference.stdout), String::from_utf8_lossy(&judged.stdout));
    // The reference scene is excused by its records; the same name with other content is not.
    assert_eq!(reference.status.code(), Some(0));
    assert!(r.contains("known deviation") && !r.contains("NEW DEVIATION"));
    assert_eq!(judged.status.code(), Some(1));
    assert!(j.contains("NEW DEVIATION") && !j.contains("known deviation"), "{j}");
    assert!(j.contains("is named like the reference scene 'bouncing-disk' but differs from it"));
    // And --accept will not write records for it into the reference file, which would never apply.
    let before = std::fs::read(root().join("reference/deviations.toml")).unwrap();
    let accept = xcheck(&["check", mine.to_str().unwrap(), "--accept"]);
    assert_eq!(accept.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&accept.stderr).contains("is not one of the reference scenes"));
    assert_eq!(std::fs::read(root().join("reference/deviations.toml")).unwrap(), before);
}
