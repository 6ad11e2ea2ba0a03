//! Hostile scene files: mutations of the reference scenes (fields deleted, values made extreme or of the wrong
//! type, lines duplicated, bytes flipped, extra fields with extreme values) through validation in-process, and
//! those accepted through both sides in the `xcheck` binary under a time and memory bound. Asserted: no panic,
//! exit 0 or 2 only, nothing written outside the output folder, every summary.json valid JSON.
//!
//! Seeded and reproducible. `XCHECK_FUZZ_CASES` (default 3000) sets the number of mutated scenes and
//! `XCHECK_FUZZ_RUNS` (default 150) how many accepted ones run end to end; README quotes a longer campaign.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

const EXTREMES: [&str; 16] = [
    "0",
    "-1",
    "1e300",
    "-1e300",
    "1e-300",
    "5e-324",
    "nan",
    "inf",
    "-inf",
    "1e12",
    "3.0",
    "1e9",
    "-0.0",
    "\"text\"",
    "[1.0, 2.0, 3.0]",
    "{}",
];

/// Fields a scene may have, with the table they belong to: inserted with extreme values.
const FIELDS: [(&str, &str); 14] = [
    ("analytic", "zeno_speed"),
    ("analytic", "rk4_step"),
    ("analytic", "max_impacts"),
    ("analytic", "sample_interval"),
    ("analytic", "contact_rtol"),
    ("engine", "dt"),
    ("engine", "solver_iterations"),
    ("engine", "polygon_vertices"),
    ("engine", "max_impact_steps"),
    ("engine", "stick_speed"),
    ("engine", "static_contact_natural_frequency"),
    ("log", "rate_hz"),
    ("analytic", "flight"),
    ("engine", "precision"),
];

#[derive(Clone, Debug)]
enum Mutation {
    DeleteLine(usize),
    DuplicateLine(usize),
    ReplaceValue(usize, usize),
    FlipByte(usize, u8),
    AddField(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::DeleteLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), 0..EXTREMES.len()).prop_map(|(l, v)| Mutation::ReplaceValue(l, v)),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::FlipByte(i, b)),
        (0..FIELDS.len(), 0..EXTREMES.len()).prop_map(|(f, v)| Mutation::AddField(f, v)),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let n = lines.len().max(1);
    match *m {
        Mutation::DeleteLine(i) => {
            lines.remove(i % n);
        }
        Mutation::DuplicateLine(i) => {
            let l = lines[i % n].clone();
            lines.insert(i % n, l);
        }
        Mutation::ReplaceValue(i, v) => {
            // The value of the i-th `key = value` line (mod their count).
            let assignments: Vec<usize> = (0..lines.len()).filter(|&k| lines[k].contains(" = ")).collect();
            if let Some(&k) = assignments.get(i % assignments.len().max(1)) {
                let key = lines[k].split(" = ").next().unwrap().to_string();
                lines[k] = format!("{key} = {}", EXTREMES[v]);
            }
        }
        Mutation::FlipByte(i, b) => {
            let mut bytes = lines.join("\n").into_bytes();
            let k = i % bytes.len().max(1);
            bytes[k] = b;
            return String::from_utf8_lossy(&bytes).into_owned();
        }
        Mutation::AddField(f, v) => {
            let (table, key) = FIELDS[f];
            let header = format!("[{table}]");
            match lines.iter().position(|l| l.trim() == header) {
                Some(k) => lines.insert(k + 1, format!("{key} = {}", EXTREMES[v])),
                None => lines.push(format!("{header}\n{key} = {}", EXTREMES[v])),
            }
        }
    }
    lines.join("\n") + "\n"
}

fn env_count(name: &str, default: u32) -> u32 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// Files and folders under `dir`, relative to it.
fn tree(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            if p.is_dir() {
                stack.push(p);
            }
        }
    }
    out
}

/// Runs `xcheck run` on `scene` into `out`, with at most `limit` of wall time and 4 GiB of address space.
fn run_bounded(scene: &Path, out: &Path, limit: Duration) -> (Option<i32>, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_xcheck"));
    cmd.args(["run", scene.to_str().unwrap(), "--out", out.to_str().unwrap(), "--no-report", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    bounded(cmd, limit)
}

#[test]
fn mutated_scenes_never_panic_hang_or_write_outside_the_output_folder() {
    let root = crate::common::root();
    let mut bases: Vec<(String, String)> = std::fs::read_dir(root.join("reference/scenes"))
        .unwrap()
        .flatten()
        .map(|e| (e.file_name().to_string_lossy().into_owned(), std::fs::read_to_string(e.path()).unwrap()))
        .collect();
    bases.sort();
    let cases = env_count("XCHECK_FUZZ_CASES", 3000);
    let runs = env_count("XCHECK_FUZZ_RUNS", 150) as usize;
    let config = Config { cases, failure_persistence: None, ..Config::default() };
    let mut runner = TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]));
    let strategy = (0..bases.len(), proptest::collection::vec(mutation(), 1..4));
    let work = tempfile::tempdir().unwrap();
    let accepted = std::cell::RefCell::new(Vec::<String>::new());
    let rejected = std::cell::Cell::new(0usize);
    // Validation in-process: Err or Ok, never a panic.
    runner
        .run(&strategy, |(b, ms)| {
            let text = ms.iter().fold(bases[b].1.clone(), |t, m| apply(&t, m));
            let parsed = std::panic::catch_unwind(|| impact_xcheck::Scene::parse(&text, Path::new("mutated.toml")));
            let parsed = parsed.map_err(|_| TestCaseError::fail(format!("validation panicked on:\n{text}")))?;
            match parsed {
                Ok(_) => accepted.borrow_mut().push(text),
                Err(e) => {
                    prop_assert!(e.to_string().contains("mutated.toml"), "error names the file: {e}");
                    rejected.set(rejected.get() + 1);
                }
            }
            Ok(())
        })
        .unwrap();
    let accepted = accepted.into_inner();
    println!("{cases} mutated scenes: {} rejected, {} accepted", rejected.get(), accepted.len());
    // Accepted scenes end to end (the distinct ones, evenly spread), each in a folder of its own.
    let mut distinct = accepted.clone();
    distinct.sort();
    distinct.dedup();
    let step = (distinct.len() / runs.max(1)).max(1);
    let mut codes = std::collections::BTreeMap::new();
    let mut slowest = Duration::ZERO;
    for (k, text) in distinct.iter().step_by(step).take(runs).enumerate() {
        let case = work.path().join(format!("case{k}"));
        std::fs::create_dir_all(&case).unwrap();
        let scene = case.join("scene.toml");
        std::fs::write(&scene, text).unwrap();
        let out = case.join("out");
        let start = Instant::now();
        let (code, err) = run_bounded(&scene, &out, Duration::from_secs(60));
        slowest = slowest.max(start.elapsed());
        assert!(matches!(code, Some(0) | Some(2)), "exit {code:?} on:\n{text}\n{err}");
        *codes.entry(code.unwrap()).or_insert(0) += 1;
        for p in tree(&case) {
            assert!(p == Path::new("scene.toml") || p.starts_with("out"), "wrote {} outside --out", p.display());
        }
        for p in tree(&out).iter().filter(|p| p.ends_with("summary.json")) {
            let s = std::fs::read_to_string(out.join(p)).unwrap();
            serde_json::from_str::<serde_json::Value>(&s).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        }
    }
    println!(
        "ran {} accepted scenes end to end: exit codes {codes:?}, slowest {slowest:?}",
        codes.values().sum::<usize>()
    );
    assert!(rejected.get() > 0 && !accepted.is_empty(), "the mutations reach both outcomes");
}

/// A byte-level mutation of a file that is not a scene: bytes flipped, a run set to `0xff` (lengths and sizes
/// of u64::MAX), a range zeroed (CRCs "not computed"), or the file cut short.
#[derive(Clone, Debug)]
enum Damage {
    Flip(usize, u8),
    Saturate(usize),
    Zero(usize, usize),
    Cut(usize),
}

fn damage() -> impl Strategy<Value = Damage> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Damage::Flip(i, b)),
        any::<usize>().prop_map(Damage::Saturate),
        (any::<usize>(), 1..64usize).prop_map(|(i, n)| Damage::Zero(i, n)),
        any::<usize>().prop_map(Damage::Cut),
    ]
}

fn damaged(bytes: &[u8], ds: &[Damage]) -> Vec<u8> {
    let mut b = bytes.to_vec();
    for d in ds {
        let n = b.len().max(1);
        match *d {
            Damage::Flip(i, x) if !b.is_empty() => b[i % n] ^= x.max(1),
            Damage::Saturate(i) => {
                let at = i % n;
                let end = (at + 8).min(b.len());
                b[at..end].fill(0xff);
            }
            Damage::Zero(i, k) => {
                let at = i % n;
                let end = (at + k).min(b.len());
                b[at..end].fill(0);
            }
            Damage::Cut(i) => b.truncate(i % n),
            _ => {}
        }
    }
    b
}

/// Runs the binary with `args` in `cwd` under [`run_bounded`]'s bounds; returns the exit code.
fn xcheck_bounded(cwd: &Path, args: &[&str]) -> (Option<i32>, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_xcheck"));
    cmd.current_dir(cwd).args(args).stdout(Stdio::null()).stderr(Stdio::piped());
    bounded(cmd, Duration::from_secs(60))
}

fn bounded(mut cmd: Command, limit: Duration) -> (Option<i32>, String) {
    #[cfg(unix)]
    {
        use std::os::unix::process::CommandExt;
        // SAFETY: only setrlimit between fork and exec.
        unsafe {
            cmd.pre_exec(|| {
                let lim = libc::rlimit { rlim_cur: 4 << 30, rlim_max: 4 << 30 };
                libc::setrlimit(libc::RLIMIT_AS, &lim);
                Ok(())
            });
        }
    }
    let mut child = cmd.spawn().unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            use std::io::Read;
            child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
            return (status.code(), err);
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return (None, format!("no exit within {limit:?} (hang)"));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Every file under `dir` with its bytes: what must not change (the inputs).
fn snapshot(dir: &Path) -> std::collections::BTreeMap<PathBuf, Vec<u8>> {
    tree(dir)
        .into_iter()
        .filter(|p| dir.join(p).is_file())
        .map(|p| (p.clone(), std::fs::read(dir.join(&p)).unwrap()))
        .collect()
}

/// Issue 24, item 6: the other surfaces other people's files reach. Gate files, summaries (for `diff`), sweep
/// shards (for `merge`) and logs (for `inspect`), damaged byte by byte and line by line, in-process (Err or Ok,
/// never a panic, the file named) and through the binary (exit 0, 1 or 2 only, within 60 s and 4 GiB); random
/// command lines of extreme flag values; and special files and symbolic links in every input position. No
/// input is ever changed. Seeded; `XCHECK_FUZZ_SURFACES` (default 400) sets the in-process mutants per
/// surface, a tenth of them (at least 10) also run through the binary.
#[test]
fn gate_files_summaries_shards_logs_flags_and_special_files_never_crash() {
    use impact_xcheck::gate::{Agreement, Deviations};
    use impact_xcheck::summary::SummaryVerdicts;
    let root = crate::common::root();
    let work = tempfile::tempdir().unwrap();
    let w = work.path();
    // The real files each surface reads: the gate files, and a run's summary and log and a sweep's shard.
    let scene = w.join("disk.toml");
    std::fs::copy(root.join("reference/scenes/bouncing-disk.toml"), &scene).unwrap();
    std::fs::copy(root.join("reference/agreement.toml"), w.join("agreement.toml")).unwrap();
    std::fs::copy(root.join("reference/deviations.toml"), w.join("deviations.toml")).unwrap();
    let (code, err) = xcheck_bounded(
        w,
        &[
            "run",
            "disk.toml",
            "--out",
            "base",
            "--no-report",
            "--quiet",
            "--agreement",
            "agreement.toml",
            "--deviations",
            "deviations.toml",
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    std::fs::write(w.join("grid.toml"), "repeats = 1\nengines = [\"rapier2d\"]\n[engine]\ndt = [0.002]\npolygon_vertices = [16]\n[engine.rapier2d]\nsolver_iterations = [4]\nprecision = [\"f64\"]\nccd = [false]\n[analytic]\nclosed_form = true\n").unwrap();
    let (code, err) =
        xcheck_bounded(w, &["sweep", "disk.toml", "--grid", "grid.toml", "--out", "sweep", "--shard", "1/1"]);
    assert_eq!(code, Some(0), "{err}");
    let inputs_before = snapshot(w);
    let surfaces: [(&str, PathBuf); 5] = [
        ("agreement", w.join("agreement.toml")),
        ("deviations", w.join("deviations.toml")),
        ("summary", w.join("base/bouncing-disk/summary.json")),
        ("shard", w.join("sweep/sweep.shard-1-of-1.csv")),
        ("log", w.join("base/bouncing-disk/run.mcap")),
    ];
    let cases = env_count("XCHECK_FUZZ_SURFACES", 400);
    let through_binary = (cases / 10).max(10) as usize;
    let mutants = w.join("mutants");
    std::fs::create_dir_all(&mutants).unwrap();
    for (k, (surface, original)) in surfaces.iter().enumerate() {
        let bytes = std::fs::read(original).unwrap();
        let config = Config { cases, failure_persistence: None, ..Config::default() };
        let mut runner =
            TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[11 + k as u8; 32]));
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let strategy = (proptest::collection::vec(damage(), 1..4), proptest::collection::vec(mutation(), 0..3));
        let (errors, oks, n) = (std::cell::Cell::new(0), std::cell::Cell::new(0), std::cell::Cell::new(0usize));
        let mut kept: Vec<PathBuf> = Vec::new();
        let kept_cell = std::cell::RefCell::new(&mut kept);
        runner
            .run(&strategy, |(ds, ms)| {
                // Text surfaces get line mutations too; the log only bytes.
                let base = if *surface == "log" {
                    bytes.clone()
                } else {
                    ms.iter().fold(text.clone(), |t, m| apply(&t, m)).into_bytes()
                };
                let b = damaged(&base, &ds);
                let i = n.get();
                n.set(i + 1);
                let file = mutants.join(format!("{surface}-{i}.{}", original.extension().unwrap().to_string_lossy()));
                std::fs::write(&file, &b).unwrap();
                let s = String::from_utf8_lossy(&b).into_owned();
                let outcome = std::panic::catch_unwind(|| -> Result<(), String> {
                    match *surface {
                        "agreement" => Agreement::parse(&s, &file).map(|_| ()).map_err(|e| e.to_string()),
                        "deviations" => Deviations::parse(&s, &file).map(|_| ()).map_err(|e| e.to_string()),
                        "summary" => SummaryVerdicts::parse(&s).map(|_| ()),
                        "shard" => impact_xcheck::sweep::read_csv(&file)
                            .and_then(|rows| impact_xcheck::sweep::merge(vec![(file.clone(), rows)]))
                            .map(|_| ()),
                        _ => impact_xcheck::record::inspect(&file).map(|_| ()).map_err(|e| e.to_string()),
                    }
                });
                let outcome =
                    outcome.map_err(|_| TestCaseError::fail(format!("{surface}: panicked on {}", file.display())))?;
                match outcome {
                    Ok(()) => oks.set(oks.get() + 1),
                    Err(e) => {
                        errors.set(errors.get() + 1);
                        if *surface != "summary" {
                            prop_assert!(
                                e.contains(&file.display().to_string()),
                                "{surface}: the error names the file: {e}"
                            );
                        }
                    }
                }
                if kept_cell.borrow().len() < through_binary && i % 10 == 0 {
                    kept_cell.borrow_mut().push(file);
                } else {
                    std::fs::remove_file(&file).unwrap();
                }
                Ok(())
            })
            .unwrap();
        println!("{surface}: {cases} mutants, {} refused, {} read", errors.get(), oks.get());
        // Through the binary: the command that reads the surface.
        let mut codes = std::collections::BTreeMap::new();
        for file in &kept {
            let f = file.to_str().unwrap();
            let out = w.join("out-binary");
            let args: Vec<&str> = match *surface {
                "agreement" => vec!["check", "disk.toml", "--agreement", f, "--deviations", "deviations.toml"],
                "deviations" => vec!["check", "disk.toml", "--agreement", "agreement.toml", "--deviations", f],
                "summary" => vec!["diff", "base", f],
                "shard" => vec!["merge", "-o", out.to_str().unwrap(), f],
                _ => vec!["inspect", f],
            };
            let (code, err) = xcheck_bounded(w, &args);
            assert!(matches!(code, Some(0..=2)), "{surface}: exit {code:?} on {f}: {err}");
            *codes.entry(code.unwrap()).or_insert(0) += 1;
        }
        println!("{surface}: {} through the binary, exit codes {codes:?}", kept.len());
    }
    // Command lines of extreme and malformed flag values: exit 0, 1 or 2, never a panic (101) or a signal.
    let words = [
        "run",
        "check",
        "diff",
        "sweep",
        "merge",
        "inspect",
        "disk.toml",
        "base",
        "--out",
        "o",
        "--engines",
        "box2d",
        "nope",
        "--log-rate",
        "nan",
        "-1",
        "1e300",
        "--threads",
        "0",
        "--target-time",
        "inf",
        "--shard",
        "0/0",
        "9/2",
        "--junit",
        "disk.toml",
        "--markdown",
        "/dev/null",
        "--band-margin",
        "1",
        "--accept",
        "--analytic-only",
        "--first-impacts",
        "18446744073709551616",
        "--grid",
        "grid.toml",
        "--compression",
        "zip",
        "",
        "-",
    ];
    let mut rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[23; 32]);
    let mut codes = std::collections::BTreeMap::new();
    for _ in 0..through_binary * 3 {
        let mut pick = |n: usize| rng.next_u32() as usize % n;
        let len = 1 + pick(6);
        let args: Vec<&str> = (0..len).map(|_| words[pick(words.len())]).collect();
        // `--accept` rewrites the gate file it is given: keep it on the copies in `w`.
        let (code, err) = xcheck_bounded(w, &args);
        assert!(matches!(code, Some(0..=2)), "exit {code:?} on {args:?}: {err}");
        *codes.entry(code.unwrap()).or_insert(0) += 1;
    }
    println!("{} command lines: exit codes {codes:?}", through_binary * 3);
    // Special files and links in each input position: refused at once (exit 2), nothing blocks.
    let fifo = w.join("fifo.toml");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    std::os::unix::fs::symlink("/dev/zero", w.join("zero.toml")).unwrap();
    std::fs::create_dir_all(w.join("folder.toml")).unwrap();
    for special in ["fifo.toml", "zero.toml", "folder.toml", "/dev/zero"] {
        for args in [
            vec!["run", special, "--out", "o", "--analytic-only"],
            vec!["check", "disk.toml", "--deviations", special],
            vec!["check", "disk.toml", "--agreement", special],
            vec!["diff", "base", special],
            vec!["merge", "-o", "m.csv", special],
            vec!["inspect", special],
            vec!["sweep", "disk.toml", "--grid", special],
        ] {
            let start = Instant::now();
            let (code, err) = xcheck_bounded(w, &args);
            assert!(matches!(code, Some(1..=2)), "exit {code:?} on {args:?}: {err}");
            assert!(start.elapsed() < Duration::from_secs(30), "{args:?} took {:?}", start.elapsed());
        }
    }
    // No input changed, whatever the command lines asked (`--junit disk.toml` is refused as an input).
    let after = snapshot(w);
    for (p, bytes) in &inputs_before {
        assert_eq!(after.get(p), Some(bytes), "{} changed", p.display());
    }
}

/// One seeded scene at an engine's limits (issue 29: Box2D's assertions ended the whole process with SIGILL):
/// huge lengths (a long run along a long line), far positions, fast vibrating lines, a tiny step against a fast
/// body, or many lines through the body's neighbourhood; the kind is `k % 5`.
fn engine_limit_scene(k: usize, rng: &mut TestRng) -> String {
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let (mut duration, mut dt, mut position, mut velocity) = (1.0, 1e-3, [0.0, 1.0], [0.0, 0.0]);
    let (mut lines, mut motion) = (1usize, String::new());
    let tilt = u(-0.6, 0.6);
    match k % 5 {
        0 => (duration, velocity) = (u(20.0, 60.0), [u(-50.0, 50.0), u(-5.0, 5.0)]),
        1 => {
            let far = 10f64.powf(u(3.0, 6.0)) * if u(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
            position = if u(0.0, 1.0) < 0.5 { [far, 1.0] } else { [0.0, far.abs()] };
            velocity = [u(-20.0, 20.0), 0.0];
        }
        2 => {
            motion = format!(
                "motion = {{ axis = [0.0, 1.0], amplitude = {:?}, frequency = {:?}, phase = 0.0 }}\n",
                10f64.powf(u(-3.0, 0.0)),
                10f64.powf(u(1.0, 4.0))
            );
            velocity = [u(-3.0, 3.0), u(-5.0, 0.0)];
        }
        3 => (duration, dt, velocity) = (0.02, 10f64.powf(u(-5.0, -4.0)), [u(-1e4, 1e4), -10f64.powf(u(2.0, 4.0))]),
        _ => lines = 20 + (u(0.0, 80.0) as usize),
    }
    let mut text = format!(
        "name = \"engine-limit-{k}\"\nduration = {duration:?}\ngravity = [0.0, -9.81]\n[body]\nmass = 1.0\n\
         inertia = 0.01416666666666667\nposition = [{:?}, {:?}]\nangle = {:?}\nvelocity = [{:?}, {:?}]\n\
         shape = {{ kind = {} }}\n",
        position[0],
        position[1],
        u(-1.0, 1.0),
        velocity[0],
        velocity[1],
        if k.is_multiple_of(2) { "\"box\", half_extents = [0.2, 0.05]" } else { "\"circle\", radius = 0.2" }
    );
    for i in 0..lines {
        // The first line under the body; the others around it, in every direction, clear of it.
        let (point, direction) = if i == 0 {
            ([position[0], position[1] - 1.0], [1.0, tilt])
        } else {
            // At a distance from the centre beyond the body's reach (0.21 m), normal in any direction.
            let (a, d) = (u(0.0, std::f64::consts::TAU), u(0.3, 3.0));
            ([position[0] + d * a.cos(), position[1] + d * a.sin()], [-a.sin(), a.cos()])
        };
        let m = if i == 0 { motion.as_str() } else { "" };
        text.push_str(&format!(
            "[[obstacles]]\nname = \"line{i}\"\nkind = \"line\"\npoint = [{:?}, {:?}]\ndirection = [{:?}, {:?}]\n{m}",
            point[0], point[1], direction[0], direction[1]
        ));
    }
    text.push_str(&format!(
        "[contact]\nlaw = \"newton\"\nfriction = \"coulomb\"\nrestitution = 0.5\nmu = 0.3\n[engine]\ndt = {dt:?}\n"
    ));
    text
}

/// Issue 29: scenes at the engines' limits through `xcheck check` with both engines: every accepted scene exits 0
/// or 1 (judged; an engine that cannot step it is `engine failed`), never a signal (Box2D's SIGILL), within a
/// bound. `XCHECK_FUZZ_ENGINE_LIMITS` (default 10) sets how many; scenes the validator refuses (beyond the
/// scene's own limits) are counted and not run.
#[test]
fn engine_limit_scenes_never_kill_the_process() {
    let cases = env_count("XCHECK_FUZZ_ENGINE_LIMITS", 10) as usize;
    let root = crate::common::root();
    let work = tempfile::tempdir().unwrap();
    let mut rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[29; 32]);
    let (mut codes, mut refused) = (std::collections::BTreeMap::new(), 0usize);
    let mut slowest = Duration::ZERO;
    for k in 0..cases {
        let text = engine_limit_scene(k, &mut rng);
        if let Err(e) = impact_xcheck::Scene::parse(&text, Path::new("limit.toml")) {
            println!("case {k}: refused by validation: {e}");
            refused += 1;
            continue;
        }
        let scene = work.path().join(format!("engine-limit-{k}.toml"));
        std::fs::write(&scene, &text).unwrap();
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_xcheck"));
        cmd.current_dir(&root)
            .args(["check", scene.to_str().unwrap(), "--engines", "rapier2d,box2d"])
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        let start = Instant::now();
        let (code, err) = bounded(cmd, Duration::from_secs(60));
        slowest = slowest.max(start.elapsed());
        assert!(
            matches!(code, Some(0) | Some(1)),
            "case {k}: exit {code:?} (None: a signal or a hang) on:\n{text}\n{err}"
        );
        *codes.entry(code.unwrap()).or_insert(0) += 1;
    }
    println!("{cases} engine-limit scenes: {refused} refused by validation, exit codes {codes:?}, slowest {slowest:?}");
    assert!(codes.values().sum::<usize>() > cases / 2, "most scenes are valid and run");
}
