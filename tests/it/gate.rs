//! The CI gate's verdicts: the pinned engine on the reference suite is agreement or known deviation (exit 0); a
//! wrong restitution or friction given to the engine is `regressed` (exit 1, metric named); compensating a
//! deviation's cause is `improved`; a disagreeing scene with no record is a `new deviation`; scenes where the
//! engine agrees pass on the default bounds; `--accept` keeps comments and findings; `diff` names what changed;
//! bad gate files exit 2.

use crate::common::{root, xcheck};
use impact_xcheck::gate::Metric;

fn stdout(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A copy of a reference scene with `edit` applied to its text, written into `dir`.
fn edited_scene(dir: &std::path::Path, name: &str, edit: impl Fn(String) -> String) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join(format!("reference/scenes/{name}.toml"))).unwrap();
    let p = dir.join(format!("{name}-edited.toml"));
    std::fs::write(&p, edit(text)).unwrap();
    p
}

#[test]
fn the_reference_suite_is_agreement_or_known_deviation_in_junit_and_markdown() {
    let dir = tempfile::tempdir().unwrap();
    let junit = dir.path().join("gate.xml");
    let md = dir.path().join("gate.md");
    let out = xcheck(&["check", "--junit", junit.to_str().unwrap(), "--markdown", md.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let text = stdout(&out);
    assert!(text.contains("No regression"), "{text}");
    assert!(text.contains("known deviation") && !text.contains(" pass"), "never reads as a plain pass");
    let xml = std::fs::read_to_string(&junit).unwrap();
    let scenes = std::fs::read_dir(root().join("reference/scenes")).unwrap().count();
    // One suite per scene and engine, one case per metric.
    assert_eq!(xml.matches("<testsuite ").count(), scenes * impact_xcheck::engine::built().len());
    assert_eq!(xml.matches("<testcase ").count(), Metric::ALL.len() * scenes * impact_xcheck::engine::built().len());
    assert_eq!(xml.matches("<failure").count(), 0);
    let known = xml.matches("<system-out>known deviation").count();
    let records = impact_xcheck::gate::Deviations::load(&root().join("reference/deviations.toml")).unwrap();
    println!("{known} known deviations in JUnit, {} records", records.records.len());
    assert_eq!(known, records.records.len(), "every record is a known deviation, with its finding");
    let table = std::fs::read_to_string(&md).unwrap();
    assert!(table.contains("| engine | scene | metric | value | agreement | recorded band | verdict | finding |"));
    assert_eq!(table.matches("| known deviation |").count(), records.records.len());
    // The headline finding is there in words, for both engines.
    assert!(table.contains("restitution in a velocity pass that carries no friction"));
    for e in impact_xcheck::engine::built() {
        assert!(table.contains(&format!("| {e} | disk-oblique-slip | lambda_h_rel |")), "{e}");
    }
}

#[test]
fn a_wrong_engine_restitution_is_a_regression() {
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
    let text = stdout(&out);
    // Each engine given the wrong restitution regresses, named with its engine and metric.
    for e in impact_xcheck::engine::built() {
        let line = format!("REGRESSED {e} paper-fitted-newton-frictionless: lambda_n_rel");
        assert!(text.contains(&line), "the engine and the metric are named: {line}");
    }
    assert!(text.contains("worse than the recorded band"), "and how");
    assert!(
        text.contains("NEW DEVIATION rapier2d paper-fitted-newton-frictionless: g_ne"),
        "a metric that agreed before"
    );
    assert!(std::fs::read_to_string(&junit).unwrap().contains("<failure message=\"regressed: "));
}

#[test]
fn a_wrong_engine_friction_is_a_new_deviation_where_the_engine_agreed() {
    let out = xcheck(&["check", "reference/scenes/disk-oblique-stick.toml", "--override-engine-mu", "0.1"]);
    assert_eq!(out.status.code(), Some(1));
    for e in impact_xcheck::engine::built() {
        assert!(stdout(&out).contains(&format!("NEW DEVIATION {e} disk-oblique-stick: lambda_h_rel")), "{e}");
    }
}

#[test]
fn compensating_a_deviation_s_cause_is_an_improvement() {
    // disk-oblique-slip: both engines' friction acts on the compression impulse only, Lambda_H = -mu Lambda_N /
    // (1 + e). Giving them mu (1 + e) = 0.15 restores Coulomb's -mu Lambda_N: the recorded deviations are stale.
    let out = xcheck(&["check", "reference/scenes/disk-oblique-slip.toml", "--override-engine-mu", "0.15"]);
    assert_eq!(out.status.code(), Some(1));
    let text = stdout(&out);
    for e in impact_xcheck::engine::built() {
        assert!(text.contains(&format!("IMPROVED {e} disk-oblique-slip: lambda_h_rel")), "{e}: {text}");
    }
    assert!(
        text.contains("now agrees") && text.contains("check reference/scenes/disk-oblique-slip.toml --accept"),
        "says what to do"
    );
}

#[test]
fn a_disagreeing_scene_without_records_is_a_new_deviation() {
    let dir = tempfile::tempdir().unwrap();
    let scene = edited_scene(dir.path(), "disk-oblique-slip", |t| {
        t.replace("name = \"disk-oblique-slip\"", "name = \"disk-oblique-slip-unrecorded\"")
    });
    let out = xcheck(&["check", scene.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let text = stdout(&out);
    for e in impact_xcheck::engine::built() {
        assert!(text.contains(&format!("NEW DEVIATION {e} disk-oblique-slip-unrecorded: lambda_h_rel")), "{e}: {text}");
    }
    assert!(text.contains("new deviation: tangential (friction) impulse short by 33.3 %"), "in words: {text}");
}

/// Regression (issue 24): an engine that did not simulate the scene read as agreement (0 steps: "20 agree",
/// exit 0). A body angle of 1e300 is what made both engines refuse the scene at the first step (rapier's f32
/// build quarantines the body, Box2D's body definition rejects it); scene files can no longer give it
/// (`body.angle` is limited), and no scene inside the limits was found that an engine cannot step, so the state
/// is set on the loaded scene. Each engine must really fail: `engine failed` in the verdicts, the terminal line
/// and JUnit, and `--accept` must record nothing of it.
#[test]
fn an_engine_that_did_not_run_the_scene_fails_the_gate() {
    use impact_xcheck::gate::{Gate, Status};
    use impact_xcheck::sides::{run_scene, RunOptions};
    let mut scene =
        impact_xcheck::scene::Scene::load(&root().join("reference/scenes/disk-oblique-stick.toml")).unwrap();
    scene.initial.angle = 1e300;
    scene.engine.own.rapier2d.precision = impact_xcheck::model::Precision::F32;
    let r = run_scene(&scene, &RunOptions::default());
    let gate = Gate::load(&root().join("reference/agreement.toml"), &root().join("reference/deviations.toml")).unwrap();
    let verdicts = gate.judge(&r);
    let line = impact_xcheck::present::terminal::scene_line(&r, Some(&verdicts), 20);
    println!("{line}");
    for &e in impact_xcheck::engine::built() {
        let mine: Vec<_> = verdicts.iter().filter(|v| v.engine == e).collect();
        let side = r.engines.iter().find(|s| s.engine == e).unwrap();
        println!("{e}: {} steps, verdicts {:?}", side.run.steps, mine.iter().map(|v| v.status).collect::<Vec<_>>());
        assert_eq!(side.run.steps, 0, "{e} stepped a body at angle 1e300");
        assert!(!mine.is_empty() && mine.iter().all(|v| v.status == Status::EngineFailed), "{e}: {mine:?}");
    }
    assert!(verdicts.iter().all(|v| v.status.fails()), "an engine failure fails the gate");
    assert!(line.contains("engine failed") && line.contains("stopped after 0 steps"), "{line}");
    assert!(!line.contains("agree"), "nothing of a run that did not happen agrees: {line}");
    let xml = impact_xcheck::present::junit::junit(&verdicts, &gate);
    assert_eq!(xml.matches("<failure").count(), impact_xcheck::engine::built().len(), "{xml}");
    let text = std::fs::read_to_string(root().join("reference/deviations.toml")).unwrap();
    let (after, accepted) =
        impact_xcheck::gate::accept(&text, std::path::Path::new("deviations.toml"), &verdicts, 0.25).unwrap();
    assert_eq!(after, text, "no record written for a failed run");
    assert_eq!(accepted.not_run.len(), impact_xcheck::engine::built().len(), "{accepted:?}");
}

#[test]
fn scenes_where_the_engine_agrees_pass_on_the_default_bounds() {
    let dir = tempfile::tempdir().unwrap();
    // Rolling from the start (v = -w R): no slip, so no friction work on either side.
    let rolling = edited_scene(dir.path(), "disk-spin-to-roll", |t| {
        t.replace("name = \"disk-spin-to-roll\"", "name = \"disk-rolling\"")
            .replace("velocity = [3.0, 0.0]", "velocity = [2.0, 0.0]")
            .replace("angular_velocity = 4.0", "angular_velocity = -4.0")
    });
    let mut args = vec!["check", "--verbose", rolling.to_str().unwrap()];
    let agreeing = ["box-slide-to-rest", "disk-spin-to-roll", "incline-slide", "incline-stick", "disk-oblique-stick"];
    let files: Vec<String> = agreeing.iter().map(|s| format!("reference/scenes/{s}.toml")).collect();
    args.extend(files.iter().map(String::as_str));
    let out = xcheck(&args);
    assert_eq!(out.status.code(), Some(0));
    let text = stdout(&out);
    // Every engine's line of every scene agrees.
    let engine_lines: Vec<&str> = text
        .lines()
        .filter(|l| impact_xcheck::engine::built().iter().any(|e| l.trim_start().starts_with(e.name())))
        .collect();
    assert_eq!(engine_lines.len(), (agreeing.len() + 1) * impact_xcheck::engine::built().len());
    for l in engine_lines {
        assert!(l.contains("  agrees"), "{l}");
    }
    let n = Metric::ALL.len() * 6 * impact_xcheck::engine::built().len();
    assert!(text.contains(&format!("{n} metrics: {n} agree.")), "{text}");
}

#[test]
fn accept_rewrites_records_and_keeps_comments_and_findings() {
    let dir = tempfile::tempdir().unwrap();
    let dev = dir.path().join("deviations.toml");
    let original = std::fs::read_to_string(root().join("reference/deviations.toml")).unwrap();
    let marked = original.replacen(
        "[deviations.rapier2d.disk-oblique-slip.lambda_h_rel]",
        "# a reviewer's note on this record\n[deviations.rapier2d.disk-oblique-slip.lambda_h_rel]",
        1,
    );
    std::fs::write(&dev, &marked).unwrap();
    let d = dev.to_str().unwrap();
    // Half the friction: the deviation grows (regressed), then is accepted at its new value.
    let scene = "reference/scenes/disk-oblique-slip.toml";
    let before = xcheck(&["check", scene, "--deviations", d, "--override-engine-mu", "0.05"]);
    assert_eq!(before.status.code(), Some(1));
    let accepted = xcheck(&["check", scene, "--deviations", d, "--override-engine-mu", "0.05", "--accept"]);
    assert_eq!(accepted.status.code(), Some(0), "accepted: no regression left");
    assert!(stdout(&accepted).contains("records updated"));
    let after = std::fs::read_to_string(&dev).unwrap();
    assert!(after.contains("# a reviewer's note on this record"));
    assert!(after.contains("finding = \"restitution-pass-without-friction\""));
    assert!(after.contains("[findings.restitution-pass-without-friction]\ntext = \"Both engines apply restitution"));
    let other = |t: &str| t.split("[deviations.rapier2d.disk-oblique-slip").next().unwrap().to_string();
    assert_eq!(other(&after), other(&marked), "other scenes' records and every finding untouched");
    assert_ne!(after, marked);
    let again = xcheck(&["check", scene, "--deviations", d, "--override-engine-mu", "0.05"]);
    assert_eq!(again.status.code(), Some(0));
    // A new scene accepted gets records without findings, which the gate reports until they are written.
    let dir2 = tempfile::tempdir().unwrap();
    let renamed =
        edited_scene(dir2.path(), "disk-oblique-slip", |t| t.replace("\"disk-oblique-slip\"", "\"slip-copy\""));
    let add = xcheck(&["check", renamed.to_str().unwrap(), "--deviations", d, "--accept"]);
    assert_eq!(add.status.code(), Some(1), "records without findings fail the gate");
    for e in impact_xcheck::engine::built() {
        assert!(stdout(&add).contains(&format!("UNDOCUMENTED {e} slip-copy: lambda_h_rel")), "{e}");
        let record = format!("[deviations.{e}.slip-copy.lambda_h_rel]\nfinding = \"\"");
        assert!(std::fs::read_to_string(&dev).unwrap().contains(&record), "{record}");
    }
}

#[test]
fn diff_names_the_metrics_and_verdicts_that_changed() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let finer = edited_scene(dir.path(), "paper-newton-frictionless", |t| format!("{t}\n[engine]\ndt = 5e-4\n"));
    assert!(std::fs::read_to_string(&finer).unwrap().contains("dt = 5e-4"));
    let run = |scene: &str, out: &std::path::Path| {
        let o = xcheck(&["run", scene, "--out", out.to_str().unwrap(), "--no-log", "--no-report"]);
        assert_eq!(o.status.code(), Some(0));
    };
    run("reference/scenes/paper-newton-frictionless.toml", &a);
    run(finer.to_str().unwrap(), &b);
    let md = dir.path().join("diff.md");
    let html = dir.path().join("diff.html");
    let out = xcheck(&[
        "diff",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--markdown",
        md.to_str().unwrap(),
        "--html",
        html.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let text = stdout(&out);
    assert!(text.contains("rapier2d paper-newton-frictionless: impact_time"), "half the step: {text}");
    assert!(std::fs::read_to_string(&md).unwrap().contains("| rapier2d | paper-newton-frictionless | impact_time |"));
    let page = std::fs::read_to_string(&html).unwrap();
    let options = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
    roxmltree::Document::parse_with_options(&page, options).expect("well-formed page");
    let same = xcheck(&["diff", a.to_str().unwrap(), a.to_str().unwrap()]);
    assert!(stdout(&same).contains("0 changed, 0 verdicts changed"));
    let bad = xcheck(&["diff", a.to_str().unwrap(), dir.path().join("missing").to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn bad_gate_files_exit_2_naming_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let agreement = std::fs::read_to_string(root().join("reference/agreement.toml")).unwrap();
    let deviations = std::fs::read_to_string(root().join("reference/deviations.toml")).unwrap();
    // The first record's band `[low, high]`, and its two numbers.
    let at = deviations.find("band = [").unwrap() + "band = [".len();
    let end = at + deviations[at..].find(']').unwrap();
    let (low, high) = deviations[at..end].split_once(", ").unwrap();
    let band = |b: &str| format!("{}{b}{}", &deviations[..at], &deviations[end..]);
    let cases = [
        ("negative bound", "agreement", agreement.replacen("bound = 1.5,", "bound = -1.0,", 1), "impact_time"),
        (
            "missing default",
            "agreement",
            agreement.replacen("lambda_n_rel = {", "# lambda_n_rel = {", 1),
            "lambda_n_rel",
        ),
        (
            "unknown metric",
            "agreement",
            agreement.replacen("[default]\n", "[default]\nspeed = { bound = 1, reason = \"x\" }\n", 1),
            "speed",
        ),
        (
            "no reason",
            "agreement",
            agreement.replacen(
                "[scenes.box-flat-landing]\n",
                "[scenes.box-flat-landing]\ng_ne = { bound = 1, reason = \"\" }\n",
                1,
            ),
            "reason",
        ),
        ("not TOML", "agreement", "[default\n".to_string(), "TOML parse error"),
        ("band without measured", "deviations", deviations.replacen("band = [", "band = [9, ", 1), "band"),
        // Issue 29: a band of four numbers was read as its first two.
        ("a band of four numbers", "deviations", band(&format!("{low}, {high}, 0.5, 9")), "exactly two numbers"),
        ("a band of one number", "deviations", band(low), "found 1 number"),
        ("a band upside down", "deviations", band(&format!("{high}, {low}")), "low <= high"),
        (
            "unknown finding",
            "deviations",
            deviations.replacen("finding = \"bounce-energy-loss\"", "finding = \"nope\"", 1),
            "nope",
        ),
    ];
    for (what, which, text, needle) in cases {
        let f = dir.path().join(format!("{which}.toml"));
        std::fs::write(&f, text).unwrap();
        let flag = format!("--{which}");
        let out = xcheck(&["check", "reference/scenes/disk-oblique-stick.toml", &flag, f.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{what}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(&format!("{which}.toml")) && stderr.contains(needle), "{what}: {stderr}");
        if which == "deviations" && what.contains("band") {
            assert!(
                stderr.contains("`deviations.") && stderr.contains(".band"),
                "{what}: the record is named: {stderr}"
            );
        }
    }
}

/// Issue 29: an agreement override of a scene that does not exist (a typo) was accepted, leaving the default
/// bounds in force. An override must name a scene of the suite folder beside the agreement file (`scenes/`:
/// reference/scenes/ for reference/agreement.toml) or a scene being judged; so checking one reference scene keeps
/// the reference file's overrides of the others, and a typo'd one is refused with the scene named.
#[test]
fn an_override_of_a_scene_outside_its_suite_is_refused() {
    // The reference file with one reference scene: its overrides of the 22 others are not refused.
    let out = xcheck(&["check", "reference/scenes/bouncing-disk.toml"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    // A copy of the reference suite whose agreement file misspells a scene.
    let dir = tempfile::tempdir().unwrap();
    let suite = dir.path().join("suite");
    std::fs::create_dir_all(suite.join("scenes")).unwrap();
    for e in std::fs::read_dir(root().join("reference/scenes")).unwrap().flatten() {
        std::fs::copy(e.path(), suite.join("scenes").join(e.file_name())).unwrap();
    }
    let text = std::fs::read_to_string(root().join("reference/agreement.toml")).unwrap();
    assert!(text.contains("[scenes.bouncing-disk]\n"));
    let typo = suite.join("agreement.toml");
    std::fs::write(&typo, text.replacen("[scenes.bouncing-disk]\n", "[scenes.bouncing-disc]\n", 1)).unwrap();
    let a = typo.to_str().unwrap();
    let one = suite.join("scenes/bouncing-disk.toml");
    let one = one.to_str().unwrap();
    let whole = suite.join("scenes");
    for args in [
        vec!["check", one, "--agreement", a],
        vec!["check", whole.to_str().unwrap(), "--agreement", a],
        vec!["run", one, "--agreement", a, "--out", dir.path().join("out").to_str().unwrap()],
    ] {
        let out = xcheck(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("agreement.toml") && err.contains("[scenes.bouncing-disc]"), "{err}");
        assert!(err.contains("did you mean `bouncing-disk`?"), "{err}");
    }
    assert!(!dir.path().join("out").exists(), "nothing written");
    // A scene of that name, given: the override is its own.
    let disc = dir.path().join("bouncing-disc.toml");
    let scene = std::fs::read_to_string(one).unwrap();
    std::fs::write(&disc, scene.replacen("name = \"bouncing-disk\"", "name = \"bouncing-disc\"", 1)).unwrap();
    let out = xcheck(&["check", disc.to_str().unwrap(), "--agreement", a]);
    assert_ne!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn docs_list_the_recorded_findings_not_a_copy_that_drifts() {
    let d = impact_xcheck::gate::Deviations::load(&root().join("reference/deviations.toml")).unwrap();
    let expected = impact_xcheck::present::markdown::findings_markdown(&d);
    let readme = std::fs::read_to_string(root().join("docs/verdicts.md")).unwrap();
    let (begin, end) = ("<!-- findings:begin -->\n", "<!-- findings:end -->");
    let start = readme.find(begin).expect("docs/verdicts.md has the findings block") + begin.len();
    let block = &readme[start..readme[start..].find(end).unwrap() + start];
    println!("{} findings", d.findings.len());
    assert!(
        block == expected,
        "docs/verdicts.md's findings block is stale; between the markers it should read:\n{begin}{expected}{end}"
    );
}

#[test]
fn run_prints_a_line_per_scene_a_summary_and_the_index_path() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let scenes = ["reference/scenes/disk-oblique-slip.toml", "reference/scenes/box-slide-to-rest.toml"];
    let o = xcheck(&["run", scenes[0], scenes[1], "--out", out.to_str().unwrap(), "--no-log"]);
    assert_eq!(o.status.code(), Some(0));
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    // Per scene its line and a line per engine, the contact line of the sliding box, the summary line and the
    // index path.
    let n = impact_xcheck::engine::built().len();
    assert_eq!(lines.len(), 2 * (1 + n) + 3, "{text}");
    assert!(lines[0].starts_with("disk-oblique-slip") && lines[0].contains("exact   1 impact"));
    for (k, e) in impact_xcheck::engine::built().iter().enumerate() {
        assert!(
            lines[1 + k].trim_start().starts_with(e.name()) && lines[1 + k].contains("known deviation: tangential")
        );
        assert!(lines[2 + n + k].trim_start().starts_with(e.name()) && lines[2 + n + k].contains("agrees"));
    }
    assert!(lines[1 + n].starts_with("box-slide-to-rest"));
    let contact = lines[2 + 2 * n];
    assert!(contact.contains("contact (exact / rapier2d") && contact.contains("friction work -2 / -2"), "{contact}");
    assert_eq!(lines[3 + 2 * n], "2 scenes: 1 agrees, 1 known deviation");
    assert!(lines[4 + 2 * n].starts_with("report: ") && lines[4 + 2 * n].contains("index.html"));
    assert!(lines.iter().all(|l| l.chars().count() <= 200) && !text.contains("-0.0000"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("disk-oblique-slip/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["engines"].as_array().unwrap().len(), n, "one entry per engine");
    let verdicts = summary["engines"][0]["verdicts"].as_array().unwrap();
    assert_eq!(verdicts.len(), Metric::ALL.len());
    let lh = verdicts.iter().find(|v| v["metric"] == "lambda_h_rel").unwrap();
    assert_eq!(
        (lh["status"].as_str(), lh["finding"].as_str()),
        (Some("known-deviation"), Some("restitution-pass-without-friction"))
    );
}

#[test]
fn a_record_of_a_scene_no_longer_in_the_suite_is_stale() {
    let dir = tempfile::tempdir().unwrap();
    let dev = dir.path().join("deviations.toml");
    let text = std::fs::read_to_string(root().join("reference/deviations.toml")).unwrap();
    let extra =
        "\n[deviations.rapier2d.gone-scene.lambda_n_rel]\nfinding = \"polygonal-dome\"\nmeasured = 0.02\nband = [0.019, 0.021]\n";
    std::fs::write(&dev, text + extra).unwrap();
    let out = xcheck(&["check", "--deviations", dev.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stdout(&out).contains("STALE gone-scene"));
}

/// Regression (issue 24): `check --junit reference/deviations.toml`, `check --markdown <a scene>`, `diff
/// --markdown <a summary read>` and `merge a.csv -o a.csv` each overwrote their own input, exit 0. Each is now
/// refused (exit 2, the flag and path named) and the input is left as it was; so is a device as an output.
#[test]
fn outputs_that_are_inputs_are_refused_and_nothing_is_overwritten() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let scene = edited_scene(dir.path(), "disk-oblique-stick", |t| t);
    let scene = scene.to_str().unwrap();
    std::fs::copy(root().join("reference/deviations.toml"), p("deviations.toml")).unwrap();
    let out = xcheck(&["run", scene, "--out", &p("out"), "--no-log", "--no-report"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary = p("out/disk-oblique-stick/summary.json");
    let cases: Vec<(Vec<String>, String)> = vec![
        (
            ["check", scene, "--deviations", &p("deviations.toml"), "--junit", &p("deviations.toml")]
                .map(String::from)
                .to_vec(),
            p("deviations.toml"),
        ),
        (["check", scene, "--markdown", scene].map(String::from).to_vec(), scene.to_string()),
        (["diff", &p("out"), &p("out"), "--markdown", &summary].map(String::from).to_vec(), summary.clone()),
    ];
    for (args, input) in cases {
        let before = std::fs::read(&input).unwrap();
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = xcheck(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        println!("{}: exit {:?}: {err}", args.join(" "), out.status.code());
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("is also an input of this run"), "{err}");
        assert_eq!(std::fs::read(&input).unwrap(), before, "{input} left as it was");
    }
    let out = xcheck(&["check", scene, "--markdown", "/dev/null"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--markdown /dev/null: is a special file"), "{err}");
}

/// The JUnit file of a check: (test cases, failures), and the failure messages.
fn junit_counts(path: &std::path::Path) -> (usize, usize, String) {
    let xml = std::fs::read_to_string(path).unwrap();
    roxmltree::Document::parse(&xml).expect("well-formed JUnit");
    (xml.matches("<testcase ").count(), xml.matches("<failure").count(), xml)
}

/// Regression (issue 29): a scene whose `[engine] engines` is empty, or `--engines box2d` on a scene that names
/// only rapier2d, printed "agrees ... No regression", exited 0 and wrote a JUnit file of 0 tests. An engine asked
/// for that the scene leaves out is `not compared`: a failure, with the reason, in every output.
#[test]
fn a_scene_compared_in_no_engine_fails_the_gate() {
    let dir = tempfile::tempdir().unwrap();
    let junit = dir.path().join("gate.xml");
    let none = edited_scene(dir.path(), "bouncing-disk", |t| format!("{t}\n[engine]\nengines = []\n"));
    let out = xcheck(&["check", none.to_str().unwrap(), "--junit", junit.to_str().unwrap()]);
    let text = stdout(&out);
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(!text.contains("No regression") && !text.contains("agrees"), "{text}");
    for e in impact_xcheck::engine::built() {
        assert!(text.contains(&format!("NOT COMPARED {e} bouncing-disk: not_compared")), "{e}: {text}");
    }
    assert!(text.contains("the scene's [engine] engines is empty"), "{text}");
    let (cases, failures, xml) = junit_counts(&junit);
    println!("{xml}");
    assert_eq!(
        (cases, failures),
        (impact_xcheck::engine::built().len(), impact_xcheck::engine::built().len()),
        "one failing case per engine asked for"
    );

    let only = edited_scene(dir.path(), "incline-slide", |t| format!("{t}\n[engine]\nengines = [\"rapier2d\"]\n"));
    for e in impact_xcheck::engine::built().iter().filter(|e| e.name() != "rapier2d") {
        let out = xcheck(&["check", only.to_str().unwrap(), "--engines", e.name(), "--junit", junit.to_str().unwrap()]);
        let text = stdout(&out);
        assert_eq!(out.status.code(), Some(1), "{text}");
        assert!(text.contains("names only rapier2d") && text.contains(&format!("NOT COMPARED {e}")), "{text}");
        assert_eq!(junit_counts(&junit).1, 1);
    }
    // A JUnit file of no verdict at all is never a pass.
    let gate = impact_xcheck::gate::Gate::default();
    let xml = impact_xcheck::present::junit::junit(&[], &gate);
    println!("{xml}");
    assert!(xml.contains("failures=\"1\"") && xml.contains("no metric was judged"), "{xml}");
}

/// Regression (issue 29): engines were judged only up to where the exact reference stopped, so a 12 s scene whose
/// exact side ended at its first bounce (`max_impacts = 1`), or at the accumulation of its bounces with
/// persistent contact off, passed with every metric agreeing, and the terminal said nothing of the early end.
/// Such a scene is `not compared`, saying how much was compared and why the reference ended; `--accept` records
/// nothing of it.
#[test]
fn a_scene_the_exact_side_did_not_cover_is_not_compared() {
    let dir = tempfile::tempdir().unwrap();
    let junit = dir.path().join("gate.xml");
    let cases = [
        ("[analytic]\nmax_impacts = 1\n", "compared 1.01 of 12 s", "raise analytic.max_impacts"),
        ("[analytic]\npersistent_contact = false\n", "compared 9.09 of 12 s", "set analytic.persistent_contact = true"),
    ];
    for (table, compared, advice) in cases {
        let scene = edited_scene(dir.path(), "bouncing-disk", |t| format!("{t}\n{table}"));
        let out = xcheck(&["check", scene.to_str().unwrap(), "--junit", junit.to_str().unwrap()]);
        let text = stdout(&out);
        assert_eq!(out.status.code(), Some(1), "{text}");
        let first = text.lines().next().unwrap();
        assert!(first.contains("exact newton / none: "), "the early end is on the scene's line: {first}");
        for e in impact_xcheck::engine::built() {
            assert!(text.contains(&format!("NOT COMPARED {e} bouncing-disk: not_compared: {compared}")), "{text}");
        }
        assert!(text.contains(advice), "{text}");
        assert!(!text.contains("persistent contact follows"), "a false word: {text}");
        let (_, failures, xml) = junit_counts(&junit);
        assert!(failures >= impact_xcheck::engine::built().len() && xml.contains(compared), "{xml}");
        // Nothing of the shortfall can be recorded.
        let records = dir.path().join("deviations.toml");
        let out = xcheck(&["check", scene.to_str().unwrap(), "--accept", "--deviations", records.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(1), "not compared is never accepted");
        let written = std::fs::read_to_string(&records).unwrap_or_default();
        assert!(!written.contains("not_compared"), "{written}");
        assert!(stdout(&out).contains("not accepted"), "{}", stdout(&out));
    }
}

/// Regression (issue 29): `diff` said "0 changed" when AFTER was run without an engine that BEFORE had.
#[test]
fn diff_names_the_engine_runs_that_appear_or_disappear() {
    let dir = tempfile::tempdir().unwrap();
    let (all, one) = (dir.path().join("all"), dir.path().join("one"));
    let scene = "reference/scenes/incline-slide.toml";
    for (out, engines) in [(&all, None), (&one, Some("rapier2d"))] {
        let mut args = vec!["run", scene, "--out", out.to_str().unwrap(), "--no-log", "--no-report"];
        args.extend(engines.map(|e| ["--engines", e]).into_iter().flatten());
        assert_eq!(xcheck(&args).status.code(), Some(0));
    }
    let text = stdout(&xcheck(&["diff", all.to_str().unwrap(), one.to_str().unwrap()]));
    let gone = impact_xcheck::engine::built().len() - 1;
    if gone > 0 {
        assert!(text.contains(&format!("{gone} engine run{} in one set only", if gone == 1 { "" } else { "s" })));
        for e in impact_xcheck::engine::built().iter().filter(|e| e.name() != "rapier2d") {
            assert!(text.contains(&format!("engine {e} on scene incline-slide only in")), "{text}");
        }
    }
    let same = stdout(&xcheck(&["diff", one.to_str().unwrap(), one.to_str().unwrap()]));
    assert!(!same.contains("one set only"), "{same}");
}

/// Regression (issue 29): a scene whose exact side has no impact (the block starts on its incline) showed
/// "1 impact" for each engine, where the engine's first contact is a touch (slower than the touch speed, compared
/// as persistent contact, never paired as an impact).
#[test]
fn an_engine_touch_is_not_called_an_impact() {
    let out = xcheck(&["check", "reference/scenes/incline-slide.toml"]);
    let text = stdout(&out);
    assert!(text.lines().next().unwrap().contains("exact   0 impacts"), "{text}");
    for e in impact_xcheck::engine::built() {
        let line = text.lines().find(|l| l.trim_start().starts_with(e.name())).unwrap();
        assert!(line.contains(" 0 impacts + 1 touch "), "{line}");
    }
}
