//! The HTML reports: well formed, every referenced figure present and non-trivial, figure data equal to the
//! summary it came from, findings that read right, long tables folded. (tests/it/browser.rs renders them.)

use std::path::Path;
use std::process::Command;

use crate::common::{distinct_colours, root};
use serde_json::Value;

/// Runs two reference scenes (one of them a paper scene) into a fresh folder.
fn run_reports() -> tempfile::TempDir {
    run_scenes(&["paper-fitted-newton-frictionless", "box-flat-landing"])
}

/// Runs reference scenes into a fresh folder.
fn run_scenes(names: &[&str]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let files: Vec<String> = names.iter().map(|n| format!("reference/scenes/{n}.toml")).collect();
    let out = Command::new(env!("CARGO_BIN_EXE_xcheck"))
        .current_dir(root())
        .arg("run")
        .args(&files)
        .args(["--quiet", "--no-log", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    println!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success());
    dir
}

fn json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Every `src` and `href` of a page, after checking it parses as XML.
fn references(page: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(page).unwrap();
    let doc = roxmltree::Document::parse_with_options(
        &text,
        roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() },
    )
    .unwrap_or_else(|e| panic!("{} is not well formed: {e}", page.display()));
    assert!(!text.contains("http://") && !text.contains("https://") && !text.contains("<script"), "offline page");
    doc.descendants().filter_map(|n| n.attribute("src").or(n.attribute("href"))).map(str::to_string).collect()
}

#[test]
fn pages_are_well_formed_and_every_figure_exists() {
    let dir = run_reports();
    let index = dir.path().join("index.html");
    let links = references(&index);
    println!("suite index links: {links:?}");
    // Each scene is linked from the scenes table (and from the findings table where it deviates).
    let mut pages: Vec<&String> = links.iter().filter(|l| l.ends_with("/index.html")).collect();
    pages.sort();
    pages.dedup();
    assert_eq!(pages.len(), 2);
    for scene in ["paper-fitted-newton-frictionless", "box-flat-landing"] {
        let page = dir.path().join(scene).join("index.html");
        let refs = references(&page);
        let figures: Vec<&String> = refs.iter().filter(|r| r.ends_with(".svg")).collect();
        println!("{scene}: {} figures", figures.len());
        assert!(figures.len() >= 7, "motion, gap, energy, impulses, errors");
        for r in refs.iter().filter(|r| !r.starts_with("..")) {
            let f = dir.path().join(scene).join(r);
            let size =
                std::fs::metadata(&f).unwrap_or_else(|_| panic!("{} is referenced but missing", f.display())).len();
            match f.extension().and_then(|e| e.to_str()) {
                Some("svg") => {
                    let svg = std::fs::read_to_string(&f).unwrap();
                    assert!(size > 4000 && (svg.contains("<polyline") || svg.contains("<rect")), "{r} is trivial");
                }
                Some("png") => assert!(distinct_colours(&f) > 8, "{r} is blank"),
                Some("json") => assert!(size > 100),
                _ => {}
            }
        }
    }
}

#[test]
fn figure_data_match_the_summary() {
    let dir = run_reports();
    let scene = dir.path().join("paper-fitted-newton-frictionless");
    let summary = json(&scene.join("summary.json"));
    // Normal impulses: every law's bar is that law's k-th impact; the engine's is its paired impact.
    let bars = json(&scene.join("impulse_normal.json"));
    let series = bars["bars"]["series"].as_array().unwrap();
    let laws = summary["laws"].as_array().unwrap();
    let engines = summary["engines"].as_array().unwrap();
    assert_eq!(series.len(), laws.len() + engines.len(), "a bar series per law and per engine");
    for (s, law) in series.iter().zip(laws) {
        for (k, v) in s["values"].as_array().unwrap().iter().enumerate() {
            match law["impacts"].get(k) {
                Some(i) => {
                    assert_eq!(v.as_f64().unwrap(), i["lambda_n"].as_f64().unwrap(), "{} impact {k}", s["label"])
                }
                None => assert!(v.is_null(), "NaN is written as null"),
            }
        }
    }
    for (k, entry) in engines.iter().enumerate() {
        let engine_bars = series[laws.len() + k]["values"].as_array().unwrap();
        assert_eq!(series[laws.len() + k]["label"], format!("engine ({})", entry["engine"].as_str().unwrap()));
        for p in entry["comparison"]["pairs"].as_array().unwrap() {
            let (a, e) = (p["analytic"].as_u64().unwrap() as usize, p["engine"].as_u64().unwrap() as usize);
            if a < engine_bars.len() {
                let want = entry["run"]["impacts"][e]["lambda_n"].as_f64().unwrap();
                assert_eq!(engine_bars[a].as_f64().unwrap(), want);
            }
        }
    }
    // The paper comparison: the exact column is the summary's compression impulse.
    let paper = json(&scene.join("paper_impulses.json"));
    let exact = paper["bars"]["series"].as_array().unwrap().iter().find(|s| s["label"] == "Lambda_NC exact").unwrap();
    for (k, v) in exact["values"].as_array().unwrap().iter().enumerate() {
        assert_eq!(v.as_f64().unwrap(), summary["analytic"]["impacts"][k]["lambda_nc"].as_f64().unwrap());
    }
    // The gap curve touches zero at each impact of the scene's law.
    let gap = json(&scene.join("gap.json"));
    for imp in summary["analytic"]["impacts"].as_array().unwrap() {
        let (t, line) = (imp["t"].as_f64().unwrap(), imp["obstacle_index"].as_u64().unwrap() as usize);
        let curve = gap["series"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|s| s["label"].as_str().unwrap().starts_with("exact"))
            .nth(line)
            .unwrap();
        let at = curve["paths"][0]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p[0].as_f64().unwrap() == t)
            .expect("impact time sampled");
        println!("gap at the impact t = {t}: {}", at[1]);
        assert!(at[1].as_f64().unwrap().abs() < 1e-9);
    }
}

/// The contact figures of the vibrating damper: one path per contact interval (never a run of one-point paths),
/// each side labelled by the run that produced it, and the per-cycle friction work equal to the comparison's.
#[test]
fn contact_figures_are_continuous_and_match_the_summary() {
    let dir = run_scenes(&["damper-wedge-vibrating", "bouncing-disk"]);
    let scene = dir.path().join("damper-wedge-vibrating");
    let summary = json(&scene.join("summary.json"));
    let force = json(&scene.join("contact-normal-force.json"));
    let series = force["series"].as_array().unwrap();
    let labels: Vec<&str> = series.iter().map(|s| s["label"].as_str().unwrap()).collect();
    println!("normal force series: {labels:?}");
    let engines: Vec<String> =
        summary["engines"].as_array().unwrap().iter().map(|e| e["engine"].as_str().unwrap().to_string()).collect();
    assert!(!engines.is_empty());
    for side in std::iter::once("exact").chain(engines.iter().map(String::as_str)) {
        for line in ["left-platform", "right-platform"] {
            let label = format!("{side}, {line}");
            assert_eq!(labels.iter().filter(|l| **l == label).count(), 1, "one series '{label}'");
        }
    }
    for s in series {
        let paths = s["paths"].as_array().unwrap();
        let lens: Vec<usize> = paths.iter().map(|p| p.as_array().unwrap().len()).collect();
        println!("{}: {} paths of {:?} points", s["label"], paths.len(), &lens[..lens.len().min(8)]);
        let points: usize = lens.iter().sum();
        assert!(points > 100 && paths.len() * 10 <= points, "{} is broken into short paths", s["label"]);
        let label = s["label"].as_str().unwrap();
        let mark = match label.split(',').next().unwrap() {
            "exact" => "line",
            "rapier2d" => "dashed",
            "box2d" => "dotted",
            other => panic!("series of {other}"),
        };
        assert_eq!(s["mark"], mark, "solid exact, dashed rapier2d, dotted box2d: {label}");
    }
    // Per cycle: the figure's sum over the contacts is each comparison's, sign turned into dissipation (index 0 the
    // exact reference's, 1 the engine's).
    let fig = json(&scene.join("contact-cycle-work.json"));
    let mut first_rapier = (0.0, 0.0);
    for (i, engine) in engines.iter().enumerate() {
        let contact = &summary["engines"][i]["comparison"]["contact"];
        let cycles = contact["cycle_friction_work"].as_array().unwrap();
        println!("{engine}: {} cycles", cycles.len());
        assert!(cycles.len() >= 14, "0.5 s at 30 Hz");
        for (label, k) in [("exact, all contacts".to_string(), 0), (format!("{engine}, all contacts"), 1)] {
            let s = fig["series"].as_array().unwrap().iter().find(|s| s["label"] == label.as_str()).unwrap();
            let pts = s["paths"][0].as_array().unwrap();
            assert_eq!(pts.len(), cycles.len());
            for (p, c) in pts.iter().zip(cycles) {
                let w: f64 = c["work"][k].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).sum();
                assert!((p[1].as_f64().unwrap() + w).abs() <= 1e-12 * w.abs().max(1e-12), "{label}: {p} vs {w}");
            }
        }
        // The mean over the last cycles that the gate uses is the mean of those cycles' work.
        let [a, e] = [0, 1].map(|k| contact["friction_work_per_cycle"][k].as_f64().unwrap());
        let n = contact["cycles"].as_u64().unwrap() as usize;
        let mean = |k: usize| {
            cycles[cycles.len() - n..]
                .iter()
                .map(|c| c["work"][k].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).sum::<f64>())
                .sum::<f64>()
                / n as f64
        };
        println!("{engine}: per cycle over the last {n}: exact {a} ({}), engine {e} ({})", mean(0), mean(1));
        assert!((mean(0) - a).abs() < 1e-9 && (mean(1) - e).abs() < 1e-9);
        if i == 0 {
            first_rapier = (a, e);
        }
    }
    let (a, e) = first_rapier;

    // The first finding is the per-cycle dissipation, with the word the numbers call for.
    let page = std::fs::read_to_string(scene.join("index.html")).unwrap();
    // The page's observations (after the verdict's list of recorded deviations).
    let page = page.split("<h2>Observations</h2>").nth(1).unwrap().to_string();
    let first = page.split("<li>").nth(1).unwrap().split("</li>").next().unwrap();
    println!("first finding: {first}");
    let word = if -e < -a { "less" } else { "more" };
    assert!(first.contains("[cycle_work_rel]") && first.contains("dissipates") && first.contains(word));
    let second = page.split("<li>").nth(2).unwrap();
    assert!(second.contains("[cycle_work_rel]") && second.contains("not settled"), "{second}");

    // A long impact table says how much of it is shown and folds the rest.
    let bouncing = std::fs::read_to_string(dir.path().join("bouncing-disk/index.html")).unwrap();
    let impacts = json(&dir.path().join("bouncing-disk/summary.json"))["analytic"]["impacts"].as_array().unwrap().len();
    println!("bouncing-disk: {impacts} exact impacts");
    assert!(impacts > 40);
    assert!(bouncing.contains(&format!("40 of {impacts} rows shown")));
    assert!(bouncing.contains(&format!("<details><summary>the other {} rows</summary>", impacts - 40)));
}

/// Regression (issue 29): `-0.0` in summary.json (every floor normal `[-0.0, 1.0]`, phase times) and in figure
/// data read as negative numbers that are not; and a frictionless rest was reported as "stick" (the phase mode,
/// `time_sticking`, a judged `sticking_time`), although frictionless contact neither sticks nor slides.
#[test]
fn outputs_have_no_negative_zero_and_frictionless_contact_is_not_stick() {
    let dir = run_scenes(&["bouncing-disk", "box-flat-landing"]);
    let mut files = 0;
    let mut stack = vec![dir.path().to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "json") {
                let text = std::fs::read_to_string(&p).unwrap();
                let bytes = text.as_bytes();
                let negative_zero = text.match_indices("-0.0").any(|(i, _)| {
                    let rest = &bytes[i + 4..];
                    let digits = rest.iter().take_while(|b| b.is_ascii_digit()).count();
                    // "-0.0", "-0.00" but not "-0.01" or "-0.0e-5"
                    !rest[digits..].first().is_some_and(|b| *b == b'e' || *b == b'E')
                        && rest[..digits].iter().all(|&b| b == b'0')
                        && (i == 0 || !bytes[i - 1].is_ascii_digit())
                });
                assert!(!negative_zero, "{}: a negative zero", p.display());
                files += 1;
            }
        }
    }
    println!("{files} JSON files without a negative zero");
    assert!(files > 10);
    let s = json(&dir.path().join("bouncing-disk/summary.json"));
    let sides = std::iter::once(&s["analytic"]["contact"])
        .chain(s["engines"].as_array().unwrap().iter().map(|e| &e["run"]["contact"]));
    for (k, c) in sides.enumerate() {
        let modes: Vec<&str> = c["phases"].as_array().unwrap().iter().map(|p| p["mode"].as_str().unwrap()).collect();
        let o = &c["obstacles"][0];
        println!(
            "side {k}: modes {modes:?}, time in contact {}, sticking {}",
            o["time_in_contact"], o["time_sticking"]
        );
        assert!(!modes.is_empty() && modes.iter().all(|m| *m == "frictionless"), "side {k}: {modes:?}");
        assert_eq!((o["time_sticking"].as_f64(), o["time_sliding"].as_f64()), (Some(0.0), Some(0.0)));
        assert!(o["time_in_contact"].as_f64().unwrap() > 2.0);
    }
    for e in s["engines"].as_array().unwrap() {
        let v = e["verdicts"].as_array().unwrap();
        let by = |m: &str| v.iter().find(|x| x["metric"] == m).unwrap_or_else(|| panic!("{m}"));
        println!(
            "{}: sticking_time {}, contact_time {}",
            e["engine"],
            by("sticking_time")["value"],
            by("contact_time")["value"]
        );
        assert_eq!(by("sticking_time")["value"].as_f64(), Some(0.0), "no stick without friction");
        assert!(by("contact_time")["value"].as_f64().unwrap() > 2.0, "the engines rest early: judged as contact time");
    }
}

/// A disk bouncing between two walls 0.2 m apart at 20 m/s for 60 s, with gravity along the walls and a floor
/// far below, beside lines it never comes near: 6 x 10^4 engine steps and thousands of impacts on every side.
fn long_bouncing_scene(dir: &Path) -> impact_xcheck::Scene {
    let mut text = String::from(
        r#"name = "long-bounce"
description = "A disk between two walls for a minute: many samples, many impacts."
duration = 60.0
gravity = [0.0, 0.0]
[body]
mass = 1.0
inertia = 0.125
position = [0.0, 0.0]
velocity = [20.0, 0.3]
shape = { kind = "circle", radius = 0.5 }
[[obstacles]]
name = "left"
kind = "line"
point = [-0.6, 0.0]
direction = [0.0, -1.0]
[[obstacles]]
name = "right"
kind = "line"
point = [0.6, 0.0]
direction = [0.0, 1.0]
"#,
    );
    text.push_str(&crate::common::far_lines(12, [0.0, 0.0], (80.0, 0.0), (0.4, 0.5)));
    text.push_str("[contact]\nlaw = \"newton\"\nfriction = \"none\"\nrestitution = 1.0\n");
    let path = dir.join("long-bounce.toml");
    std::fs::write(&path, &text).unwrap();
    impact_xcheck::Scene::load(&path).unwrap()
}

/// The smallest and largest finite y of every point of `series` (all its paths).
fn y_range(series: &Value) -> (f64, f64) {
    let points = series["paths"].as_array().unwrap().iter().flat_map(|p| p.as_array().unwrap());
    let ys = points.filter_map(|p| p[1].as_f64()).filter(|y| y.is_finite());
    ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)))
}

fn raw_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)))
}

/// Regression (issue 29): a long run wrote a 429 MB motion.json (an outline at every impact) and figure data of
/// every sample of every line. Every figure's data is now bounded, and thinning keeps every extreme.
#[test]
fn figure_data_of_a_long_run_are_bounded_and_keep_every_extreme() {
    use impact_xcheck::report::{MAX_GAP_LINES, MAX_OUTLINED, MAX_POINTS, MAX_ROWS};
    let dir = tempfile::tempdir().unwrap();
    let scene = long_bouncing_scene(dir.path());
    let r = impact_xcheck::run_scene(&scene, &impact_xcheck::RunOptions::default());
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let written = impact_xcheck::report::write_scene(&r, &out, None, None).unwrap();
    let impacts: Vec<usize> =
        std::iter::once(r.analytic.impacts.len()).chain(r.engines.iter().map(|e| e.run.impacts.len())).collect();
    let steps: Vec<usize> = r.engines.iter().map(|e| e.run.samples.len()).collect();
    println!("impacts (exact, engines): {impacts:?}; engine samples {steps:?}");
    assert!(impacts.iter().all(|&n| n > MAX_ROWS) && steps.iter().all(|&n| n > 10 * MAX_POINTS));

    // Every figure's data: a few MB at most, and no series of more than twice MAX_POINTS points but the motion
    // figure's (its outlines: 11 + MAX_OUTLINED per side, each of at most 257 points).
    for path in written.iter().filter(|p| p.extension().is_some_and(|e| e == "json")) {
        let size = std::fs::metadata(path).unwrap().len();
        let fig = json(path);
        let name = fig["name"].as_str().unwrap().to_string();
        let most = fig["series"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["paths"].as_array().unwrap().iter().map(|p| p.as_array().unwrap().len()).sum::<usize>());
        let most = most.max().unwrap_or(0);
        println!("{name}: {size} bytes, largest series {most} points");
        assert!(size < 5_000_000, "{name}: {size} bytes");
        let bound = if name == "motion" { 2 * MAX_POINTS + (11 + MAX_OUTLINED) * 257 } else { 2 * MAX_POINTS };
        assert!(most <= bound, "{name}: a series of {most} points");
    }

    // The extremes of the raw curves are the extremes of the data written.
    let gap = json(&out.join("gap.json"));
    let energy = json(&out.join("energy.json"));
    let series = |fig: &Value, label: &str| -> Value {
        fig["series"]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| s["label"] == label)
            .unwrap_or_else(|| panic!("{label}"))
            .clone()
    };
    for side in &r.engines {
        let (e, id) = (&side.run, side.engine.name());
        for (i, line) in ["left", "right"].iter().enumerate() {
            let s = series(&gap, &format!("{id}, {line}"));
            let raw = raw_range(e.samples.iter().map(|k| k.gap(i)));
            println!(
                "{id} gap to {line}: raw {raw:?} ({} points), drawn {:?} ({:?})",
                e.samples.len(),
                y_range(&s),
                s["raw_points"]
            );
            assert_eq!(y_range(&s), raw, "{id}, {line}: the deepest penetration and the widest gap are kept");
            assert_eq!(s["raw_points"].as_u64(), Some(e.samples.len() as u64));
        }
        let s = series(&energy, &format!("kinetic, {id}"));
        let raw = raw_range(e.samples.iter().map(|k| k.kinetic_energy));
        println!("{id} kinetic energy: raw {raw:?}, drawn {:?}", y_range(&s));
        assert_eq!(y_range(&s), raw);
    }
    // The exact curve is sampled at every impact: it touches the left wall (0) and, at the right wall's impacts,
    // is 0.2 m from it; both survive the thinning.
    let exact = series(&gap, "exact, left");
    let (lo, hi) = y_range(&exact);
    println!("exact gap to left: drawn [{lo:e}, {hi}] ({:?} raw points)", exact["raw_points"]);
    assert!(lo.abs() < 1e-9 && (hi - 0.2).abs() < 1e-9, "[{lo}, {hi}]");

    // The lines the body never comes near are left out of the gap figure and said to be: only the walls and a
    // line some side reports an impact on (Box2D reports one on a line 80 m away) are plotted.
    let labels: Vec<&str> = gap["series"].as_array().unwrap().iter().map(|s| s["label"].as_str().unwrap()).collect();
    let mut plotted: Vec<&str> = labels.iter().map(|l| l.split(", ").nth(1).unwrap()).collect();
    plotted.dedup();
    let hit = |line: &str| {
        r.analytic.impacts.iter().chain(r.engines.iter().flat_map(|e| &e.run.impacts)).any(|i| i.obstacle == line)
    };
    println!("gap figure: lines {plotted:?}");
    assert!(plotted.len() <= MAX_GAP_LINES && plotted[..2] == ["left", "right"], "{plotted:?}");
    assert!(plotted.iter().all(|l| ["left", "right"].contains(l) || hit(l)), "{plotted:?}");
    let left_out = format!("The other {} lines are left out", 14 - plotted.len());
    assert!(gap["caption"].as_str().unwrap().contains(&left_out), "{}", gap["caption"]);

    // Outlines at the first impacts only, and the data say so.
    let motion = json(&out.join("motion.json"));
    for s in motion["series"].as_array().unwrap().iter().filter(|s| s["style"] != "geometry") {
        let outlines = &s["outlines"];
        println!("{}: outlines {outlines}, {} paths", s["label"], s["paths"].as_array().unwrap().len());
        assert_eq!(outlines["outlined"].as_u64(), Some(MAX_OUTLINED as u64), "{}", s["label"]);
        assert_eq!(s["paths"].as_array().unwrap().len(), 1 + 11 + MAX_OUTLINED);
    }
    assert!(motion["caption"].as_str().unwrap().contains(&format!("after its first {MAX_OUTLINED}")));

    // The page lists the first MAX_ROWS impacts of each run and says how many more there are.
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    let more = format!("And {} more impacts", impacts[0] - MAX_ROWS);
    println!("page: {} bytes", page.len());
    assert!(page.contains(&more), "{more}");
    assert!(page.len() < 3_000_000);
}

/// Units whose values are ratios (drawn in percent in the index figure): relative to the reference's own value,
/// the body's size, the impact's approach speed, the scene's energy scale.
const RATIO_UNITS: [&str; 4] = ["relative", "body-size", "approach-speed", "energy-scale"];

/// Runs the whole reference suite into a fresh folder.
fn run_suite() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_xcheck"))
        .current_dir(root())
        .args(["run", "reference/scenes", "--quiet", "--no-log", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    println!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success());
    dir
}

/// The index figure's markers, recomputed from reference/deviations.toml and the verdicts in the run's summaries
/// (not from the figure code): for each finding the records that name it, for each engine the largest verdict
/// value of those records whose unit is a ratio. Every marker is one of these, every one of these is a marker,
/// each row's label names its finding and scene count, and the index page shows the figure under its verdict
/// line, before the findings table and the scenes.
#[test]
fn every_index_marker_is_a_findings_recorded_largest_effect() {
    let dir = run_suite();
    let text = std::fs::read_to_string(root().join("reference/deviations.toml")).unwrap();
    let deviations: toml::Table = toml::from_str(&text).unwrap();
    // (engine, scene, metric) -> finding
    let mut finding_of = std::collections::BTreeMap::new();
    for (engine, scenes) in deviations["deviations"].as_table().unwrap() {
        for (scene, metrics) in scenes.as_table().unwrap() {
            for (metric, record) in metrics.as_table().unwrap() {
                let f = record["finding"].as_str().unwrap().to_string();
                finding_of.insert((engine.clone(), scene.clone(), metric.clone()), f);
            }
        }
    }
    // finding -> (scenes, engine -> largest ratio value and where)
    type Largest = std::collections::BTreeMap<String, (f64, Vec<String>)>;
    let mut want: std::collections::BTreeMap<String, (std::collections::BTreeSet<String>, Largest)> =
        Default::default();
    for entry in std::fs::read_dir(dir.path()).unwrap() {
        let summary = entry.unwrap().path().join("summary.json");
        if !summary.exists() {
            continue;
        }
        for engine in json(&summary)["engines"].as_array().unwrap() {
            for v in engine["verdicts"].as_array().unwrap() {
                let (e, s, m) =
                    (v["engine"].as_str().unwrap(), v["scene"].as_str().unwrap(), v["metric"].as_str().unwrap());
                assert_ne!(v["status"], "new-deviation", "the reference suite has no unrecorded deviation");
                let Some(f) = finding_of.get(&(e.to_string(), s.to_string(), m.to_string())) else { continue };
                let (scenes, largest) = want.entry(f.clone()).or_default();
                scenes.insert(s.to_string());
                let value = v["value"].as_f64().unwrap();
                if RATIO_UNITS.contains(&v["unit"].as_str().unwrap()) && value > 0.0 {
                    let slot = largest.entry(e.to_string()).or_insert((0.0, Vec::new()));
                    if value > slot.0 {
                        *slot = (value, Vec::new());
                    }
                    if value == slot.0 {
                        slot.1.push(format!("{m} in {s}"));
                    }
                }
            }
        }
    }
    let fig = json(&dir.path().join("findings.json"));
    let dots = &fig["dots"];
    let rows = dots["rows"].as_array().unwrap();
    let series = dots["series"].as_array().unwrap();
    let keys: std::collections::BTreeSet<&str> = rows.iter().map(|r| r["key"].as_str().unwrap()).collect();
    assert_eq!(keys, want.keys().map(String::as_str).collect(), "a row per finding of the records");
    let mut markers = 0;
    let mut all = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let key = row["key"].as_str().unwrap();
        let (scenes, largest) = &want[key];
        let n = scenes.len();
        assert_eq!(row["label"], format!("{key} ({n} scene{})", if n == 1 { "" } else { "s" }));
        for s in series {
            let engine = s["label"].as_str().unwrap();
            let dot = &s["dots"][i];
            match largest.get(engine) {
                Some((value, at)) => {
                    println!("{key} ({n} scenes) {engine}: {:.2} % ({})", 100.0 * value, dot["at"]);
                    assert_eq!(dot["value"].as_f64(), Some(*value), "{key} {engine}");
                    assert!(at.iter().any(|a| dot["at"] == *a), "{key} {engine}: {} is not one of {at:?}", dot["at"]);
                    markers += 1;
                    all.push(*value);
                }
                None => assert!(dot.is_null(), "{key} {engine}: a marker with no ratio-valued record: {dot}"),
            }
        }
        // Rows from the largest effect down.
        let top = |r: usize| series.iter().filter_map(|s| s["dots"][r]["value"].as_f64()).fold(0.0, f64::max);
        assert!(i == 0 || top(i - 1) >= top(i), "rows in order of their largest effect");
    }
    println!(
        "{} rows, {markers} markers, from {:.2} % to {:.0} %",
        rows.len(),
        100.0 * all.iter().fold(f64::INFINITY, |a, b| a.min(*b)),
        100.0 * all.iter().fold(0.0f64, |a, b| a.max(*b))
    );
    assert!(markers >= rows.len());
    // Every marker drawn: one marker element per value in the SVG's series groups.
    let svg = std::fs::read_to_string(dir.path().join("findings.svg")).unwrap();
    for s in series {
        let label = s["label"].as_str().unwrap();
        let values = s["dots"].as_array().unwrap().iter().filter(|d| !d.is_null()).count();
        let group = svg.split(&format!("data-label=\"{label}\"")).nth(1).unwrap().split("</g>").next().unwrap();
        let drawn = match s["mark"].as_str().unwrap() {
            "crosses" => group.matches("<line").count() / 2,
            _ => group.matches("<polygon").count(),
        };
        println!("{label}: {values} markers, {drawn} drawn");
        assert_eq!(drawn, values, "{label}: every marker drawn");
    }
    assert!(distinct_colours(&dir.path().join("findings.png")) > 8);
    // The page: verdict line, figure, findings table, scenes.
    let page = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    let at = |s: &str| page.find(s).unwrap_or_else(|| panic!("index.html has no {s}"));
    assert!(at("class=\"verdict") < at("<img src=\"findings.svg\""));
    assert!(at("<img src=\"findings.svg\"") < at("<table class=\"findings\">"));
    assert!(at("<table class=\"findings\">") < at("<h2>Scenes</h2>"));
    assert!(page.contains("<a href=\"findings.png\">PNG</a>") && page.contains("<a href=\"findings.json\">data</a>"));
}

/// The README's copy of the index figure (reports/findings.json and .png, committed) is what the suite writes:
/// the same data, value for value. After a change to the engines, the records or the figure, regenerate it with
/// `cargo run --release` (the whole suite into reports/).
#[test]
fn the_committed_index_figure_is_the_suites() {
    let dir = run_suite();
    let committed = json(&root().join("reports/findings.json"));
    let written = json(&dir.path().join("findings.json"));
    let rows = |v: &Value| v["dots"]["rows"].as_array().map_or(0, Vec::len);
    println!("committed: {} rows; the suite writes {} rows", rows(&committed), rows(&written));
    assert!(
        committed == written,
        "reports/findings.json differs from what the suite writes: run `cargo run --release` and commit \
         reports/findings.json and reports/findings.png"
    );
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    assert!(readme.contains("](reports/findings.png)"), "the README shows the figure");
    assert!(distinct_colours(&root().join("reports/findings.png")) > 8, "reports/findings.png is drawn");
}

/// Regression: the index figure is written beside the suite's index.html, so a run whose deviations file is
/// `OUT/findings.json` overwrote that input with the figure's data. It is refused (exit 2), the file untouched.
#[test]
fn the_index_figure_never_overwrites_an_input() {
    let dir = tempfile::tempdir().unwrap();
    let records = dir.path().join("findings.json");
    let text = std::fs::read_to_string(root().join("reference/deviations.toml")).unwrap();
    std::fs::write(&records, &text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_xcheck"))
        .current_dir(root())
        .args(["run", "reference/scenes/bouncing-disk.toml", "--quiet", "--no-log", "--out"])
        .arg(dir.path())
        .arg("--deviations")
        .arg(&records)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("exit {:?}: {stderr}", out.status.code());
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr.contains("findings.json is also an input of this run"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&records).unwrap(), text, "the input is untouched");
}

/// Each reference scene's page opens on its key figure: right under the verdict lines, before the metric tables
/// and the other figures, the figure that shows the deciding verdict's metric (recomputed here from summary.json
/// with `gate::verdict::largest`), its caption naming that metric; the figure is not shown twice.
#[test]
fn every_scene_page_opens_on_the_figure_of_its_deciding_metric() {
    let dir = run_suite();
    let mut checked = 0;
    for e in std::fs::read_dir(dir.path()).unwrap().flatten().filter(|e| e.path().is_dir()) {
        let scene = e.path();
        let summary = json(&scene.join("summary.json"));
        let mut verdicts: Vec<impact_xcheck::gate::Verdict> = Vec::new();
        for side in summary["engines"].as_array().into_iter().chain(summary["not_run"].as_array()).flatten() {
            for v in side["verdicts"].as_array().into_iter().flatten() {
                verdicts.push(serde_json::from_value(v.clone()).unwrap());
            }
        }
        let page = std::fs::read_to_string(scene.join("index.html")).unwrap();
        let Some(deciding) = impact_xcheck::gate::largest(&verdicts) else { continue };
        let names = impact_xcheck::report::figures_showing(deciding.metric, deciding.engine);
        let expected = names.iter().find(|n| scene.join(format!("{n}.svg")).exists());
        let key = page.find("<div class=\"key\">");
        println!(
            "{}: deciding {} {} ({}), key figure {expected:?}",
            scene.file_name().unwrap().to_string_lossy(),
            deciding.engine,
            deciding.metric,
            deciding.status
        );
        let Some(name) = expected else {
            assert!(key.is_none(), "no figure shows {}: no key figure", deciding.metric);
            continue;
        };
        let at = key.expect("a key figure");
        let img = format!("<img src=\"{name}.svg\"");
        assert_eq!(page[at..].find(&img).map(|k| k + at), page.find(&img), "the key figure is {name}, shown once");
        assert!(page[at..].find(&img).unwrap() < 200, "{name} is the key div's figure");
        assert!(at > page.find("class=\"verdicts\"").unwrap(), "under the verdict lines");
        for later in ["<h3>", "<h2>Figures</h2>", "<h2>Observations</h2>"] {
            assert!(page.find(later).is_none_or(|k| k > at), "the key figure comes before {later}");
        }
        assert!(page[at..].contains(deciding.metric.quantity()), "its caption names the metric");
        checked += 1;
    }
    assert!(checked >= 15, "the reference scenes have key figures ({checked})");
}
