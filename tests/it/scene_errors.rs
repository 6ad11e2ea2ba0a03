//! Malformed scenes: each error names the file, the field and what was expected; the CLI exits 2 and writes
//! nothing.

use std::path::Path;
use std::process::Command;

use impact_xcheck::Scene;

use crate::common::{root, xcheck};

const VALID: &str = r#"
name = "valid"
duration = 1.0
gravity = [0.0, -9.81]
[body]
mass = 10.0
inertia = 30.0
position = [5.0, 8.0]
angle = 0.0
velocity = [-4.0, 12.0]
angular_velocity = 0.0
shape = { kind = "parabola", p1 = 2.0, p2 = 2.0, half_width = 1.0 }
[[obstacles]]
name = "left platform"
kind = "line"
point = [0.0, 5.1942]
direction = [1.0, 2.5]
[contact]
law = "newton"
friction = "sliding"
restitution = 1.0
mu = 0.5
"#;

/// (what is wrong, text transformation, field the error must name, words the expectation must contain)
fn cases() -> Vec<(&'static str, String, &'static str, &'static str)> {
    let r = |from: &str, to: &str| VALID.replacen(from, to, 1);
    vec![
        ("missing field", r("mass = 10.0\n", ""), "body.mass", "required"),
        ("wrong type", r("mass = 10.0", "mass = \"ten\""), "body.mass", "f64"),
        ("negative mass", r("mass = 10.0", "mass = -1.0"), "body.mass", "[1e-9, 1e9] kg"),
        ("zero inertia", r("inertia = 30.0", "inertia = 0.0"), "body.inertia", "[1e-23, 1e23] kg m^2"),
        (
            "non-convex polygon",
            r(
                r#"{ kind = "parabola", p1 = 2.0, p2 = 2.0, half_width = 1.0 }"#,
                r#"{ kind = "polygon", points = [[0.0, 0.0], [2.0, 1.0], [0.0, 2.0], [0.5, 1.0]] }"#,
            ),
            "body.shape.points",
            "convex",
        ),
        ("unknown law", r(r#"law = "newton""#, r#"law = "hertz""#), "contact.law", "newton"),
        ("body starting in penetration", r("position = [5.0, 8.0]", "position = [2.0, 8.0]"), "body.position", "clear"),
        ("unknown field", r("angle = 0.0", "angel = 0.0"), "body.angel", "angel"),
        ("unknown shape kind", r(r#"kind = "parabola""#, r#"kind = "ellipse""#), "body.shape.kind", "ellipse"),
        ("printed paper sign of p1", r("p1 = 2.0", "p1 = -2.0"), "body.shape.p1", "dome"),
        ("restitution above 1", r("restitution = 1.0", "restitution = 1.5"), "contact.restitution", "[0, 1]"),
        ("friction without mu", r("mu = 0.5\n", ""), "contact.mu", "required"),
        (
            "zero line direction",
            r("direction = [1.0, 2.5]", "direction = [0.0, 0.0]"),
            "obstacles[0].direction",
            "not both zero",
        ),
        ("wrong array length", r("gravity = [0.0, -9.81]", "gravity = [0.0, -9.81, 1.0]"), "gravity", "2"),
        ("negative duration", r("duration = 1.0", "duration = -1.0"), "duration", "(0, 10000] s"),
        (
            "no obstacles",
            "obstacles = []\n".to_string()
                + &VALID.replace(&VALID[VALID.find("[[obstacles]]").unwrap()..VALID.find("[contact]").unwrap()], ""),
            "obstacles",
            "at least 1 entries",
        ),
        ("rk4 without a step", VALID.to_string() + "[analytic]\nflight = \"rk4\"\n", "analytic.rk4_step", "required"),
        ("bad TOML", r("mass = 10.0", "mass = = 10.0"), "(syntax)", "TOML"),
        ("negative log rate", VALID.to_string() + "[log]\nrate_hz = -5.0\n", "log.rate_hz", "(0, 1e7] Hz"),
        // Physically inconsistent scenes (issue 24): refused with the reason.
        ("dome below its centre of mass", r("p2 = 2.0", "p2 = -0.5"), "body.shape.p2", "apex"),
        (
            "polygon away from its centre of mass",
            r(
                r#"{ kind = "parabola", p1 = 2.0, p2 = 2.0, half_width = 1.0 }"#,
                r#"{ kind = "polygon", points = [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]] }"#,
            ),
            "body.shape.points",
            "centre of mass",
        ),
        ("fewer than 10 engine steps", VALID.to_string() + "[engine]\ndt = 0.5\n", "engine.dt", "at least 10"),
        (
            "too many obstacles",
            VALID.replace(
                "[contact]",
                &((0..100)
                    .map(|i| {
                        format!(
                            "[[obstacles]]\nname = \"far {i}\"\nkind = \"line\"\npoint = [0.0, {}]\n\
                             direction = [1.0, 0.0]\n",
                            -10.0 - i as f64
                        )
                    })
                    .collect::<String>()
                    + "[contact]"),
            ),
            "obstacles",
            "number of obstacles",
        ),
        (
            "an escape sequence in an obstacle name",
            r("name = \"left platform\"", "name = \"left\\u001b[31m platform\""),
            "obstacles[0].name",
            "control characters",
        ),
        (
            "a 1e-15-thin sliver",
            r(
                r#"{ kind = "parabola", p1 = 2.0, p2 = 2.0, half_width = 1.0 }"#,
                r#"{ kind = "polygon", points = [[-1.0, 0.0], [1.0, 0.0], [1.0, 1e-15], [-1.0, 1e-15]] }"#,
            ),
            "body.shape.points",
            "thick",
        ),
        ("an absurd angle", r("angle = 0.0", "angle = 1e300"), "body.angle", "[-1000, 1000] rad"),
        (
            "a damping ratio beyond any soft contact",
            VALID.to_string() + "[engine.rapier2d]\nstatic_contact_damping_ratio = 1e9\n",
            "engine.rapier2d.static_contact_damping_ratio",
            "[0, 1000]",
        ),
        (
            "a Box2D contact stiffer than any step resolves",
            VALID.to_string() + "[engine.box2d]\ncontact_hertz = 1e9\n",
            "engine.box2d.contact_hertz",
            "Hz",
        ),
        // A platform given twice: one contact counted twice (the exact side spent minutes on it).
        (
            "coincident obstacles",
            r(
                "[contact]",
                "[[obstacles]]\nname = \"left copy\"\nkind = \"line\"\npoint = [2.0, 10.1942]\n\
                 direction = [-2.0, -5.0]\n[contact]",
            ),
            "obstacles[1].point",
            "coincide",
        ),
        // Imprecise errors (issue 24): a huge direction was called zero; a number beyond f64 said only that it
        // overflowed; a bad point of a polygon was reported at the shape.
        ("a duration beyond f64", r("duration = 1.0", "duration = 1e400"), "duration", "f64"),
        (
            "a polygon point of the wrong type",
            r(
                r#"{ kind = "parabola", p1 = 2.0, p2 = 2.0, half_width = 1.0 }"#,
                r#"{ kind = "polygon", points = [[-1.0, -1.0], [1.0, "a"], [1.0, 1.0], [-1.0, 1.0]] }"#,
            ),
            "body.shape.points[1][1]",
            "f64",
        ),
    ]
}

#[test]
fn each_malformed_scene_names_file_field_and_expectation() {
    assert!(Scene::parse(VALID, Path::new("valid.toml")).is_ok());
    let cases = cases();
    assert!(cases.len() >= 10);
    for (what, text, field, expected) in cases {
        let err = Scene::parse(&text, Path::new("bad/scene.toml")).expect_err(what);
        println!("{what:32} -> {err}");
        assert_eq!(err.file, Path::new("bad/scene.toml"), "{what}");
        assert_eq!(err.field, field, "{what}: {err}");
        let msg = err.to_string();
        assert!(msg.contains("bad/scene.toml") && msg.contains(field), "{what}: {msg}");
        assert!(
            (err.expected.clone() + &err.found).contains(expected),
            "{what}: expected the message to mention {expected:?}: {msg}"
        );
    }
}

/// Regression (issue 24): a direction of 1e300 was squared into infinity and refused as zero; it is the same
/// line as [1, 2.5].
#[test]
fn a_huge_line_direction_is_a_direction() {
    let scaled = VALID.replacen("direction = [1.0, 2.5]", "direction = [1e300, 2.5e300]", 1);
    let a = Scene::parse(&scaled, Path::new("huge.toml")).unwrap();
    let b = Scene::parse(VALID, Path::new("valid.toml")).unwrap();
    println!("tangent {:?} vs {:?}", a.obstacles[0].tangent, b.obstacles[0].tangent);
    assert!((a.obstacles[0].tangent - b.obstacles[0].tangent).norm() < 1e-15);
}

#[test]
fn the_cli_exits_2_and_writes_nothing_on_a_bad_scene() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.toml");
    let bad = dir.path().join("bad.toml");
    std::fs::write(&good, VALID).unwrap();
    std::fs::write(&bad, VALID.replace("mass = 10.0", "mass = -1.0").replace("\"valid\"", "\"bad\"")).unwrap();
    let out = dir.path().join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_xcheck"))
        .args(["run", good.to_str().unwrap(), bad.to_str().unwrap(), "--analytic-only", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    println!("exit {:?}, stderr: {stderr}", run.status.code());
    assert_eq!(run.status.code(), Some(2));
    assert!(stderr.contains("bad.toml") && stderr.contains("body.mass"));
    assert!(!out.exists(), "nothing is written when any scene is bad");
}

/// A bad flag is found before the first scene is written, whatever the order of the work.
#[test]
fn the_cli_exits_2_and_writes_nothing_on_a_bad_flag() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.toml"), dir.path().join("b.toml"));
    std::fs::write(&a, VALID.replace("\"valid\"", "\"a\"")).unwrap();
    std::fs::write(&b, VALID.replace("\"valid\"", "\"b\"")).unwrap();
    let out = dir.path().join("out");
    for flags in [&["--log-rate", "0"][..], &["--log-rate=-5"], &["--log-rate", "1e12"]] {
        let run = Command::new(env!("CARGO_BIN_EXE_xcheck"))
            .args(["run", a.to_str().unwrap(), b.to_str().unwrap(), "--out"])
            .arg(&out)
            .args(flags)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        println!("{flags:?}: exit {:?}, stderr: {stderr}", run.status.code());
        assert_eq!(run.status.code(), Some(2), "{flags:?}");
        assert!(stderr.contains("--log-rate"), "the error names the flag");
        assert!(!out.exists(), "{flags:?}: nothing written");
    }
}

#[test]
fn the_cli_runs_a_scene_and_prints_what_it_wrote() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.toml");
    std::fs::write(&good, VALID).unwrap();
    let out = dir.path().join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_xcheck"))
        .args(["run", good.to_str().unwrap(), "--analytic-only", "--verbose", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    println!("{stdout}");
    assert!(run.status.success());
    let summary = out.join("valid/summary.json");
    assert!(stdout.contains(summary.to_str().unwrap()));
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(json["scene"], "valid");
    let impacts = json["analytic"]["impacts"].as_array().unwrap();
    assert!(!impacts.is_empty());
    for key in [
        "t",
        "obstacle",
        "point",
        "g_na",
        "g_ha",
        "lambda_nc",
        "lambda_hc",
        "lambda_ne",
        "lambda_he",
        "g_ne",
        "g_he",
        "delta_energy",
        "regime",
        "notes",
    ] {
        assert!(impacts[0].get(key).is_some(), "impact key {key}");
    }
    assert!(impacts[0]["g_na"].as_f64().unwrap() < 0.0, "g_na < 0 when approaching");
    assert!(json["analytic"]["termination"]["reason"].is_string());
    assert!(json["analytic"]["final_state"]["position"].is_array());
    // The report is there, and no temporary file is left behind.
    let names: Vec<String> = std::fs::read_dir(out.join("valid"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.contains(&"summary.json".to_string()) && names.contains(&"index.html".to_string()), "{names:?}");
    assert!(names.iter().all(|n| !n.starts_with('.') && !n.contains("tmp")), "{names:?}");
}

#[test]
fn the_scene_sets_the_logging_rate_and_the_cli_overrides_it() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("rate.toml");
    std::fs::write(&scene, VALID.to_string() + "[log]\nrate_hz = 100.0\n").unwrap();
    let count = |extra: &[&str]| {
        let out = dir.path().join("out");
        let mut args = vec!["run", scene.to_str().unwrap(), "--no-report", "--quiet", "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        assert!(Command::new(env!("CARGO_BIN_EXE_xcheck")).args(&args).status().unwrap().success());
        let log = out.join("valid/run.mcap");
        let text =
            Command::new(env!("CARGO_BIN_EXE_xcheck")).args(["inspect", log.to_str().unwrap()]).output().unwrap();
        let text = String::from_utf8_lossy(&text.stdout).into_owned();
        let line = text.lines().find(|l| l.contains("/analytic/state")).expect("a state channel").to_string();
        println!("{extra:?}: {line}");
        line.split_whitespace().nth(4).unwrap().parse::<usize>().unwrap()
    };
    assert_eq!(count(&[]), 101, "1 s at the scene's 100 Hz");
    assert_eq!(count(&["--log-rate", "20"]), 21, "the CLI flag overrides the scene");
}

#[test]
fn help_is_available_on_every_command() {
    for args in [
        vec!["--help"],
        vec!["run", "--help"],
        vec!["check", "--help"],
        vec!["sweep", "--help"],
        vec!["merge", "--help"],
        vec!["stress", "--help"],
        vec!["inspect", "--help"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_xcheck")).args(&args).output().unwrap();
        assert!(out.status.success(), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stdout).contains("Usage"));
    }
}

#[test]
fn scales_outside_the_limits_are_rejected_with_the_range() {
    let dir = tempfile::tempdir().unwrap();
    for (edit, field) in [
        (VALID.replacen("mass = 10.0", "mass = 1e-30", 1), "body.mass"),
        (VALID.replacen("duration = ", "duration = 1e9 #", 1), "duration"),
        (VALID.replacen("[body]", "[engine]\ndt = 1e-300\n\n[body]", 1), "engine.dt"),
        (
            VALID.replacen("[body]", "[engine.rapier2d]\nsolver_iterations = 1000000000000\n\n[body]", 1),
            "engine.rapier2d.solver_iterations",
        ),
        (VALID.replacen("[body]", "[analytic]\nrk4_step = 1e-300\nflight = \"rk4\"\n\n[body]", 1), "analytic.rk4_step"),
    ] {
        let f = dir.path().join("limits.toml");
        std::fs::write(&f, &edit).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_xcheck"))
            .args(["run", f.to_str().unwrap(), "--analytic-only", "--out"])
            .arg(dir.path().join("out"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        println!("{field}: {stderr}");
        assert_eq!(out.status.code(), Some(2), "{field}");
        assert!(
            stderr.contains("limits.toml") && stderr.contains(field) && stderr.contains("at most")
                || stderr.contains("a value in [")
                || stderr.contains("a value in ("),
            "{stderr}"
        );
        assert!(!dir.path().join("out").exists(), "nothing written");
    }
}

/// Regression (issue 24): a FIFO named `*.toml` in a scene folder blocked the run forever, and an endless
/// device as a gate file read until memory ran out. Both are refused at once (exit 2, the file named).
#[test]
fn special_files_as_inputs_are_refused_without_blocking() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(root().join("reference/scenes/disk-oblique-stick.toml"), dir.path().join("a.toml")).unwrap();
    let fifo = dir.path().join("z.toml");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let start = std::time::Instant::now();
    let out = xcheck(&["check", dir.path().to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    println!("{err} ({:.2} s)", start.elapsed().as_secs_f64());
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("z.toml") && err.contains("not a regular file"), "{err}");
    let out = xcheck(&["check", "reference/scenes/disk-oblique-stick.toml", "--deviations", "/dev/zero"]);
    let err = String::from_utf8_lossy(&out.stderr);
    println!("{err}");
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("/dev/zero") && err.contains("not a regular file"), "{err}");
}

/// Issue 29: validation was quadratic in the number of errors (each placed by scanning the file from its start:
/// 80,000 unknown tables in a 709 KB file took 85 s). Files of many errors of each kind are validated here, and
/// the first hundred of each kind are shown with a line counting the rest. No timing is asserted: a quadratic
/// pass would take minutes and time out CI, which is this test's guard (it takes about a second here).
#[test]
fn a_file_of_many_errors_is_validated_in_one_pass_and_shown_bounded() {
    let base = std::fs::read_to_string(root().join("reference/scenes/bouncing-disk.toml")).unwrap();
    let obstacle = |i: usize, extra: &str| {
        format!(
            "[[obstacles]]\nname = \"o{i}\"\nkind = \"line\"\npoint = [0.0, {}]\ndirection = [1.0, 0.0]\n{extra}\n",
            -1.0 - i as f64
        )
    };
    let cases: Vec<(&str, String, usize, &str)> = vec![
        (
            "unknown tables",
            base.clone() + &(0..80_000).map(|i| format!("[t{i}]\n")).collect::<String>(),
            80_000,
            "unknown fields at the top level",
        ),
        (
            "unknown keys",
            base.replacen(
                "[body]\n",
                &format!("[body]\n{}", (0..50_000).map(|i| format!("k{i} = 1\n")).collect::<String>()),
                1,
            ),
            50_000,
            "unknown fields in `body`",
        ),
        (
            "range errors",
            base.clone() + &(0..5_000).map(|i| obstacle(i, "motion = { frequency = -1.0 }")).collect::<String>(),
            5_000,
            "errors of field `obstacles[].motion.frequency`",
        ),
        (
            "obstacles with unknown keys",
            base.clone() + &(0..5_000).map(|i| obstacle(i, "colour = 1")).collect::<String>(),
            5_000,
            "unknown fields in `obstacles[]`",
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (what, text, n, kind) in cases {
        let start = std::time::Instant::now();
        let errors = Scene::check(&text, Path::new("many.toml")).expect_err(what);
        println!(
            "{what}: {} KB, {} errors found, {} kept, omitted {:?} ({:.2} s)",
            text.len() / 1000,
            errors.total(),
            errors.len(),
            errors.omitted,
            start.elapsed().as_secs_f64()
        );
        assert_eq!(errors.total(), n, "{what}");
        assert_eq!(errors.len(), impact_xcheck::scene::MAX_SHOWN_PER_KIND, "{what}");
        assert_eq!(errors.omitted.len(), 1, "{what}");
        assert_eq!((errors.omitted[0].kind.as_str(), errors.omitted[0].count), (kind, n - 100), "{what}");
        // The first of the file, in its order, each at its line.
        let lines: Vec<usize> = errors.iter().map(|e| e.location.expect("a line").0).collect();
        assert!(lines.windows(2).all(|w| w[0] <= w[1]), "{what}: in the order of the file");
        // Through the command: the hundred, a line for the rest, the summary line.
        let file = dir.path().join("many.toml");
        std::fs::write(&file, &text).unwrap();
        let out = xcheck(&["validate", file.to_str().unwrap()]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(2));
        assert_eq!(stdout.lines().count(), 102, "{what}");
        assert!(stdout.contains(&format!("{} more {kind} (not shown", n - 100)), "{what}");
        assert!(stdout.contains(&format!("1 scene file: 1 with {n} errors (100 shown)")), "{what}");
    }
}

/// Issue 29: `motion.phase = 1e300` froze the line's position but not its velocity; `zeno_speed` and
/// `stick_speed` had no upper bound (a zeno_speed of 1e3 declared an accumulation at the first bounce). Each is
/// refused with its range; phases a turn apart are one motion.
#[test]
fn phases_thresholds_and_tolerances_have_upper_bounds() {
    let floor = std::fs::read_to_string(root().join("reference/scenes/bouncing-disk.toml")).unwrap();
    let vibrating = |phase: &str| {
        floor.replacen(
            "direction = [1.0, 0.0]\n",
            &format!("direction = [1.0, 0.0]\nmotion = {{ axis = [0.0, 1.0], amplitude = 0.01, frequency = 3.0, phase = {phase} }}\n"),
            1,
        )
    };
    let cases = [
        (vibrating("1e300"), "obstacles[0].motion.phase", "[-6.283185307179586, 6.283185307179586] rad"),
        (vibrating("90.0"), "obstacles[0].motion.phase", "in degrees"),
        (floor.clone() + "[analytic]\nzeno_speed = 1e3\n", "analytic.zeno_speed", "(0, 0.01] m/s"),
        (floor.clone() + "[engine]\nstick_speed = 1.0\n", "engine.stick_speed", "(0, 0.01] m/s"),
        (floor.clone() + "[analytic]\ncontact_atol = 1e3\n", "analytic.contact_atol", "(0, 100]"),
        (floor.clone() + "[analytic]\ncontact_rtol = 0.5\n", "analytic.contact_rtol", "[1e-14, 0.01]"),
        (floor.clone() + "[analytic]\nsample_interval = 1e9\n", "analytic.sample_interval", "(0, 10000] s"),
        (floor.clone() + "[engine]\ndt = 1e9\n", "engine.dt", "(0, 1000] s"),
        (floor.clone() + "[log]\nrate_hz = 1e300\n", "log.rate_hz", "(0, 1e7] Hz"),
        (floor.replacen("position = [0.0, 5.5]", "position = [0.0, 5e6]", 1), "body.position[1]", "[-1e6, 1e6] m"),
    ];
    for (text, field, expected) in cases {
        let errors = Scene::check(&text, Path::new("bounds.toml")).expect_err(field);
        println!("{}", errors[0]);
        assert_eq!(errors[0].field, field);
        assert!(errors[0].expected.contains(expected), "{}", errors[0]);
    }
    // A phase and the same phase a turn later: one motion, the same impacts.
    let impacts = |phase: f64| {
        let scene = Scene::parse(&vibrating(&phase.to_string()), Path::new("phase.toml")).unwrap();
        let run = impact_xcheck::analytic::simulate(&scene);
        run.impacts.iter().map(|i| i.t).collect::<Vec<f64>>()
    };
    let (a, b) = (impacts(-1.0), impacts(std::f64::consts::TAU - 1.0));
    println!("phase -1: {} impacts, phase 2 pi - 1: {} impacts", a.len(), b.len());
    assert!(a.len() > 3);
    assert_eq!(a.len(), b.len());
    assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-9), "{a:?} vs {b:?}");
}

/// Issue 29: the default `contact_atol` (1e-12) refused every body larger than 100 m, although sizes up to
/// 10^4 m are allowed; it now grows with the body above 100 m and stays 1e-12 below (the reference suite's
/// numbers do not move: `xcheck check` is unchanged).
#[test]
fn the_default_contact_tolerance_scales_with_a_large_body() {
    let base = std::fs::read_to_string(root().join("reference/scenes/bouncing-disk.toml")).unwrap();
    for (radius, atol) in [(0.5, 1e-12), (100.0, 1e-12), (1e3, 1e-11), (1e4, 1e-10)] {
        let text = base
            .replacen("radius = 0.5", &format!("radius = {radius:?}"), 1)
            .replacen("inertia = 0.125", &format!("inertia = {:?}", 0.5 * radius * radius), 1)
            .replacen("position = [0.0, 5.5]", &format!("position = [0.0, {:?}]", radius + 5.0), 1);
        let scene = Scene::parse(&text, Path::new("large.toml")).unwrap_or_else(|e| panic!("radius {radius}: {e}"));
        let got = scene.analytic.contact_tolerance.atol;
        println!("radius {radius} m: contact_atol {got:e}");
        assert!((got - atol).abs() <= 1e-9 * atol, "radius {radius}: {got:e}");
    }
}

/// Issue 29: a scene with CRLF line ends and a multi-line description was refused (TOML keeps the CR in the
/// string). Every reference scene written with CRLF validates and runs exactly as it does with LF.
#[test]
fn every_reference_scene_with_crlf_line_ends_validates_and_runs_the_same() {
    let mut files: Vec<_> =
        std::fs::read_dir(root().join("reference/scenes")).unwrap().flatten().map(|e| e.path()).collect();
    files.sort();
    let summary = |text: &str, file: &Path| {
        let scene = Scene::parse(text, file).unwrap_or_else(|e| panic!("{e}"));
        let result = impact_xcheck::run_scene(&scene, &impact_xcheck::RunOptions::default());
        let mut v: serde_json::Value =
            serde_json::from_str(&impact_xcheck::summary::Summary::new(&result, None).to_json()).unwrap();
        // The file's bytes differ, so does their hash; nothing else may.
        v.as_object_mut().unwrap().remove("scene_sha256");
        (scene.description.clone(), v)
    };
    for file in &files {
        let lf = std::fs::read_to_string(file).unwrap();
        // The description over several lines, in a multi-line string.
        let multi = match lf.lines().find(|l| l.starts_with("description = \"")) {
            Some(line) => {
                lf.replacen(line, &format!("description = \"\"\"\n{}\nsecond line\"\"\"", &line[15..line.len() - 1]), 1)
            }
            None => lf.clone(),
        };
        let crlf = multi.replace('\n', "\r\n");
        let (d_lf, s_lf) = summary(&multi, file);
        let (d_crlf, s_crlf) = summary(&crlf, file);
        println!(
            "{}: {} impacts exact, description {:?}",
            file.display(),
            s_lf["analytic"]["impacts"].as_array().map_or(0, Vec::len),
            d_crlf
        );
        assert_eq!(d_lf, d_crlf, "{}", file.display());
        assert!(!d_crlf.contains('\r') && d_crlf.ends_with("\nsecond line"), "{d_crlf:?}");
        assert!(s_lf == s_crlf, "{}: the CRLF scene runs differently", file.display());
    }
    // Through the command too.
    let dir = tempfile::tempdir().unwrap();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap().replace('\n', "\r\n");
        std::fs::write(dir.path().join(file.file_name().unwrap()), text).unwrap();
    }
    let out = xcheck(&["validate", dir.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains(&format!("{} scene files: all valid", files.len())));
}

/// Issue 29: `--engines rapier2d,rapier2d` ran the engine twice (its metrics counted double). Every command that
/// takes `--engines` refuses a list that names an engine twice, before anything runs or is written.
#[test]
fn an_engine_named_twice_is_refused_by_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let scene = "reference/scenes/bouncing-disk.toml";
    for args in [
        vec!["run", scene, "--engines", "rapier2d,rapier2d", "--out", o],
        vec!["check", scene, "--engines", "rapier2d,box2d,rapier2d"],
        vec!["sweep", scene, "--engines", "box2d,box2d", "--out", o],
        vec!["stress", "--cases", "1", "--engines", "rapier2d,rapier2d", "--out", o],
    ] {
        let r = xcheck(&args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("--engines: expected each engine at most once") && err.contains("twice"), "{err}");
        assert!(!out.exists(), "{args:?}: nothing written");
    }
}

/// Issue 29, item 3: a body of many vertices among many lines for long at a fine step took both engines minutes
/// (a 64-gon among 100 lines over 3.5 x 10^5 steps, about 180 s here). The engines' line tests of the run,
/// `duration / dt * obstacles * vertices^(3/4)`, and the exact side's, `duration * obstacles * vertices`, are
/// bounded; a disk among as many lines at the step limit, and the same polygon for a shorter run, stay valid.
#[test]
fn many_vertices_among_many_lines_for_long_are_refused_with_the_product() {
    use impact_xcheck::scene::limits::MAX_CONTACT_WORK;
    let polygon: Vec<String> = (0..64)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 64.0;
            format!("[{}, {}]", 0.5 * a.cos(), 0.5 * a.sin())
        })
        .collect();
    let scene = |shape: &str, duration: f64| {
        format!(
            "name = \"many\"\nduration = {duration}\ngravity = [0.0, -9.81]\n\n[body]\nmass = 1.0\ninertia = 0.125\n\
             position = [0.0, 1.5]\nangle = 0.0\nvelocity = [0.0, 0.0]\nangular_velocity = 0.0\nshape = {shape}\n\n\
             [contact]\nlaw = \"newton\"\nfriction = \"none\"\nrestitution = 0.5\n\n\
             [[obstacles]]\nname = \"floor\"\nkind = \"line\"\npoint = [0.0, 0.0]\ndirection = [1.0, 0.0]\n{}",
            crate::common::far_lines(99, [0.0, 5.0], (60.0, 1.0), (0.013, std::f64::consts::TAU / 99.0))
        )
    };
    let gon = format!("{{ kind = \"polygon\", points = [{}] }}", polygon.join(", "));
    let disk = "{ kind = \"circle\", radius = 0.5 }";
    let parse = |text: &str| impact_xcheck::Scene::parse(text, std::path::Path::new("many.toml"));
    // 100 lines x 64^(3/4) per step: at most MAX_CONTACT_WORK / that steps (of 0.1 ms here).
    let fine = |d: f64| scene(&gon, d).replace("[contact]", "[engine]\ndt = 1e-4\n\n[contact]");
    let longest = MAX_CONTACT_WORK / (100.0 * 64f64.powf(0.75)) * 1e-4;
    let refused = parse(&fine(longest * 1.5)).unwrap_err().to_string();
    println!("{refused}");
    assert!(
        refused.contains("many.toml")
            && refused.contains("engine.dt")
            && refused.contains("obstacles * body vertices^(3/4)")
    );
    assert!(parse(&fine(longest * 0.9)).is_ok(), "a shorter run of the same polygon is valid");
    assert!(parse(&scene(disk, 340.0)).is_ok(), "a disk among as many lines up to the step limit is valid");
    // The exact side's searches: every vertex against every line over the duration, whatever dt.
    use impact_xcheck::scene::limits::MAX_EXACT_WORK;
    let exact_longest = MAX_EXACT_WORK / (100.0 * 64.0);
    let coarse = |d: f64| scene(&gon, d).replace("[contact]", "[engine]\ndt = 0.01\n\n[contact]");
    let refused = parse(&coarse(exact_longest * 1.2)).unwrap_err().to_string();
    println!("{refused}");
    assert!(refused.contains("duration * obstacles * body vertices"), "{refused}");
    // The product as a number, not its last bits of rounding.
    // (74.9 * 100 * 64 is 479360.00000000006 in f64.)
    let rounded = parse(&coarse(74.9)).unwrap_err().to_string();
    assert!(rounded.contains("found 479360") && !rounded.contains("479360.0"), "{rounded}");
    assert!(parse(&coarse(exact_longest * 0.9)).is_ok());
}
