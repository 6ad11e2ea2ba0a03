//! The sweep: a grid run in parallel, sharded and merged back into the table one run gives; bad grids rejected.

use std::path::Path;
use std::process::Output;

use crate::common::xcheck;

use impact_xcheck::sweep::{read_csv, Row};

const GRID: &str = r#"
repeats = 1
engines = ["rapier2d", "box2d"]
[engine]
dt = [0.002, 0.001]
polygon_vertices = [16, 64]
[engine.rapier2d]
solver_iterations = [4]
precision = ["f64", "f32"]
ccd = [false]
[engine.box2d]
substeps = [4]
contact_hertz = [30.0]
[analytic]
closed_form = true
rk4_step = [0.001]
"#;

const SCENE: &str = "reference/scenes/paper-fitted-newton-frictionless.toml";

fn sweep(dir: &Path, extra: &[&str]) -> Output {
    let grid = dir.join("grid.toml");
    std::fs::write(&grid, GRID).unwrap();
    let mut args = vec!["sweep", SCENE, "--grid", grid.to_str().unwrap(), "--out", dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    xcheck(&args)
}

fn untimed(rows: &[Row]) -> Vec<Row> {
    rows.iter().map(Row::without_timing).collect()
}

#[test]
fn shards_merge_into_the_unsharded_table() {
    let whole = tempfile::tempdir().unwrap();
    assert!(sweep(whole.path(), &[]).status.success());
    let all = read_csv(&whole.path().join("sweep.csv")).unwrap();
    assert_eq!(all.len(), 2 + 2 * 2 * 2 + 2 * 2, "closed form + RK4 + 8 rapier2d settings + 4 box2d settings");
    for engine in ["rapier2d", "box2d"] {
        assert!(all.iter().any(|r| r.side.to_string() == engine), "{engine} rows");
    }
    for name in ["pareto_impact_time.svg", "dt_lambda_n.svg", "pareto_position.png"] {
        assert!(whole.path().join(name).metadata().unwrap().len() > 2000, "{name}");
    }
    // The closed form is the reference itself: no error. Every engine row has a positive cost.
    let exact = all.iter().find(|r| r.method.to_string() == "closed-form").unwrap();
    assert_eq!((exact.impact_time_err, exact.lambda_n_rel_err, exact.position_err), (0.0, 0.0, 0.0));
    assert!(all.iter().all(|r| r.wall_time_per_sim_s > 0.0));

    let parts = tempfile::tempdir().unwrap();
    for s in ["1/3", "2/3", "3/3"] {
        assert!(sweep(parts.path(), &["--shard", s]).status.success());
    }
    let shard_files: Vec<String> =
        (1..=3).map(|i| parts.path().join(format!("sweep.shard-{i}-of-3.csv")).display().to_string()).collect();
    let sizes: Vec<usize> = shard_files.iter().map(|f| read_csv(Path::new(f)).unwrap().len()).collect();
    println!("shard sizes {sizes:?}");
    assert_eq!(sizes.iter().sum::<usize>(), all.len());
    let merged_path = parts.path().join("merged.csv");
    let mut args = vec!["merge", "-o", merged_path.to_str().unwrap()];
    args.extend(shard_files.iter().map(String::as_str));
    assert!(xcheck(&args).status.success());
    let merged = read_csv(&merged_path).unwrap();
    // Same points, same errors; only the measured wall times differ from run to run.
    assert_eq!(untimed(&merged), untimed(&all));
    // A merge into one of its own shards is refused, and the shard kept (regression, issue 24).
    let before = std::fs::read(&shard_files[0]).unwrap();
    let mut args = vec!["merge", "-o", shard_files[0].as_str()];
    args.extend(shard_files.iter().map(String::as_str));
    let out = xcheck(&args);
    println!("{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read(&shard_files[0]).unwrap(), before);
}

/// `--engines` picks the engines of the grid that run (issue 23: the flag on every command that runs engines).
#[test]
fn engines_flag_picks_the_engines_swept() {
    let dir = tempfile::tempdir().unwrap();
    let out = sweep(dir.path(), &["--engines", "box2d"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = read_csv(&dir.path().join("sweep.csv")).unwrap();
    let sides: std::collections::BTreeSet<String> = rows.iter().map(|r| r.side.to_string()).collect();
    println!("{sides:?}: {} rows", rows.len());
    assert_eq!(rows.len(), 2 + 2 * 2, "closed form + RK4 + 4 box2d settings");
    assert!(!sides.contains("rapier2d") && sides.contains("box2d"), "{sides:?}");
}

#[test]
fn merging_tables_of_different_grids_is_refused() {
    let a = tempfile::tempdir().unwrap();
    assert!(sweep(a.path(), &["--shard", "1/2"]).status.success());
    let mut rows = read_csv(&a.path().join("sweep.shard-1-of-2.csv")).unwrap();
    rows[0].polygon_vertices += 1; // the same index with other settings
    let other = a.path().join("other.csv");
    std::fs::write(&other, impact_xcheck::sweep::to_csv(&rows).unwrap()).unwrap();
    let out = xcheck(&[
        "merge",
        "-o",
        a.path().join("m.csv").to_str().unwrap(),
        a.path().join("sweep.shard-1-of-2.csv").to_str().unwrap(),
        other.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("also in"), "the same grid point twice");
    // Half the shards: the merge says a shard is missing.
    let half = xcheck(&[
        "merge",
        "-o",
        a.path().join("m.csv").to_str().unwrap(),
        a.path().join("sweep.shard-1-of-2.csv").to_str().unwrap(),
    ]);
    assert_eq!(half.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&half.stderr).contains("a shard is missing"));
    // A shard of another scene.
    let mut rows = read_csv(&a.path().join("sweep.shard-1-of-2.csv")).unwrap();
    rows.iter_mut().for_each(|r| r.scene = "another-scene".into());
    std::fs::write(&other, impact_xcheck::sweep::to_csv(&rows).unwrap()).unwrap();
    let mixed = xcheck(&[
        "merge",
        "-o",
        a.path().join("m.csv").to_str().unwrap(),
        a.path().join("sweep.shard-1-of-2.csv").to_str().unwrap(),
        other.to_str().unwrap(),
    ]);
    assert_eq!(mixed.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&mixed.stderr).contains("shards of different sweeps"));
    // Regression (issue 24): each of these was merged, exit 0. A row outside the grid, a grid of another
    // 14-point set of settings, a shard measured with another --first-impacts, a grid claiming 1e12 points
    // (which took 20 GB), a table saved again with a byte-order mark.
    // Each edit is of the first shard's rows: every check named comes before the one for a point given twice.
    let shard = read_csv(&a.path().join("sweep.shard-1-of-2.csv")).unwrap();
    type Edit<'a> = (&'a str, &'a dyn Fn(&mut Row), &'a str);
    let edits: [Edit; 4] = [
        ("index outside", &|r| r.index += 1000, "an index below the grid's size"),
        ("another grid", &|r| r.grid_sha256 = "0123456789abcdef".into(), "shards of different sweeps"),
        ("first impacts", &|r| r.first_impacts = Some(1), "--first-impacts"),
        ("1e12 points", &|r| r.grid_points = 1_000_000_000_000, "shards of different sweeps"),
    ];
    let first = a.path().join("sweep.shard-1-of-2.csv");
    let merge_with_first = || {
        let m = a.path().join("m.csv");
        xcheck(&["merge", "-o", m.to_str().unwrap(), first.to_str().unwrap(), other.to_str().unwrap()])
    };
    for (what, edit, says) in edits {
        let mut rows = shard.clone();
        rows.iter_mut().for_each(edit);
        std::fs::write(&other, impact_xcheck::sweep::to_csv(&rows).unwrap()).unwrap();
        let out = merge_with_first();
        let err = String::from_utf8_lossy(&out.stderr);
        println!("{what}: {}", err.trim());
        assert_eq!(out.status.code(), Some(2), "{what}");
        assert!(err.contains(says), "{what}: {err}");
    }
    let text = std::fs::read_to_string(a.path().join("sweep.shard-1-of-2.csv")).unwrap();
    std::fs::write(&other, format!("\u{feff}{text}")).unwrap();
    let out = merge_with_first();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("byte-order mark"));
    assert!(!a.path().join("m.csv").exists(), "nothing written");
}

#[test]
fn bad_grids_and_shards_exit_2() {
    let d = tempfile::tempdir().unwrap();
    let bad = d.path().join("bad.toml");
    std::fs::write(&bad, "[engine]\ndt = [0.001, -1.0]\n").unwrap();
    let out = xcheck(&["sweep", SCENE, "--grid", bad.to_str().unwrap(), "--out", d.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("engine.dt"));
    std::fs::write(&bad, "[engine]\nstep = [0.001]\n").unwrap();
    assert_eq!(xcheck(&["sweep", SCENE, "--grid", bad.to_str().unwrap()]).status.code(), Some(2));
    assert_eq!(xcheck(&["sweep", SCENE, "--shard", "3/2"]).status.code(), Some(2));
    // Regression (issue 24): a shard with no point of the grid wrote an empty table that merge then refused.
    std::fs::write(
        &bad,
        "engines = [\"rapier2d\"]\n[engine]\ndt = [0.001]\npolygon_vertices = [64]\n[analytic]\nclosed_form = true\n",
    )
    .unwrap();
    let out = xcheck(&[
        "sweep",
        SCENE,
        "--grid",
        bad.to_str().unwrap(),
        "--shard",
        "13/13",
        "--out",
        d.path().to_str().unwrap(),
    ]);
    println!("{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--shard"));
    // Regression (issue 24): values a scene refuses were accepted in a grid, and a short grid file that
    // multiplies out to billions of points aborted on allocation. Each is refused at once, naming the field.
    let list = |n: usize, f: &dyn Fn(usize) -> String| (0..n).map(f).collect::<Vec<_>>().join(", ");
    let huge = format!(
        "engines = [\"rapier2d\"]\n[engine]\ndt = [{}]\npolygon_vertices = [{}]\n[engine.rapier2d]\n\
         solver_iterations = [{}]\n",
        list(400, &|i| format!("{:e}", 1e-3 + i as f64 * 1e-7)),
        list(400, &|i| (3 + i).to_string()),
        list(100, &|i| (1 + i).to_string())
    );
    for (grid, field) in [
        ("[engine]\ndt = [1e-5]\n[engine.rapier2d]\nsolver_iterations = [1000]\n", "solver iterations"),
        ("[engine]\ndt = [0.5]\n", "engine.dt"),
        (huge.as_str(), "points; expected at most"),
    ] {
        std::fs::write(&bad, grid).unwrap();
        let start = std::time::Instant::now();
        let out = xcheck(&["sweep", SCENE, "--grid", bad.to_str().unwrap(), "--out", d.path().to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        println!("{} ({:.2} s)", err.trim(), start.elapsed().as_secs_f64());
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(field), "{err}");
    }
    for flag in ["--target-time=nan", "--target-impulse=-5"] {
        assert_eq!(xcheck(&["sweep", SCENE, flag]).status.code(), Some(2), "{flag}");
    }
}

/// Regression (issue 29): a sweep grid had no bound on its total work (`repeats` multiplies it, and the built-in
/// grid was not checked against the scene at all). A grid whose runs would take more than the limits in all is
/// refused at once, naming the grid file (or the built-in grid), the total and the limit.
#[test]
fn a_grid_beyond_its_total_work_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let grid = d.path().join("heavy.toml");
    let out_dir = d.path().join("out");
    let run = |scene: &str, grid: Option<&Path>| {
        let mut args = vec!["sweep", scene, "--out", out_dir.to_str().unwrap()];
        if let Some(g) = grid {
            args.extend(["--grid", g.to_str().unwrap()]);
        }
        let start = std::time::Instant::now();
        let out = xcheck(&args);
        println!("refused in {:.2} s", start.elapsed().as_secs_f64());
        out
    };
    // 1001 runs of 16 settings at 10^4 steps each, three arc resolutions: 4.8e8 steps.
    std::fs::write(&grid, "repeats = 1000\n[engine]\ndt = [1e-4]\n").unwrap();
    let out = run(SCENE, Some(&grid));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    for part in [grid.to_str().unwrap(), "4.805e8 engine steps in all", "expected at most 1e8", "1001 times"] {
        assert!(err.contains(part), "{part}: {err}");
    }
    // RK4 points count too.
    std::fs::write(&grid, "repeats = 100\nengines = []\n[analytic]\nrk4_step = [1e-7]\n").unwrap();
    let err = String::from_utf8_lossy(&run(SCENE, Some(&grid)).stderr).to_string();
    assert!(err.contains("RK4 steps in all") && err.contains("expected at most 1e9"), "{err}");
    // The built-in grid against a 70 s scene: each point within the scene limit (2.8e5 steps at most), 1.04e8
    // steps in all.
    let long = d.path().join("long.toml");
    let text = std::fs::read_to_string(crate::common::root().join("reference/scenes/bouncing-disk.toml")).unwrap();
    std::fs::write(&long, text.replace("duration = 12.0", "duration = 70.0")).unwrap();
    let out = run(long.to_str().unwrap(), None);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("the built-in sweep grid") && err.contains("e8 engine steps in all"), "{err}");
    assert!(!out_dir.exists(), "nothing written");
}
