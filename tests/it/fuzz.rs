//! Hostile scene files: mutations of the reference scenes (fields deleted, values made extreme or of the wrong
//! type, lines duplicated, bytes flipped, extra fields with extreme values) through validation in-process, and
//! those accepted through both sides in the `xcheck` binary under a time and memory bound. Asserted: no panic,
//! exit 0 or 2 only, nothing written outside the output folder, every summary.json valid JSON.
//!
//! Seeded and reproducible. `XCHECK_FUZZ_CASES` (default 3000) sets the number of mutated scenes and
//! `XCHECK_FUZZ_RUNS` (default 150) how many accepted ones run end to end; README quotes a longer campaign.

/// Damaged logs through `inspect` under an address-space limit.
mod logs;
/// Outputs that are inputs, links, devices or FIFOs, refused by every command that writes.
mod outputs;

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

/// Fields a scene may have, with the table they belong to: inserted with extreme values (one, `engine`
/// `static_contact_natural_frequency`, in the former layout that still loads).
const FIELDS: [(&str, &str); 14] = [
    ("analytic", "zeno_speed"),
    ("analytic", "rk4_step"),
    ("analytic", "max_impacts"),
    ("analytic", "sample_interval"),
    ("analytic", "contact_rtol"),
    ("engine", "dt"),
    ("engine.rapier2d", "solver_iterations"),
    ("engine", "polygon_vertices"),
    ("engine", "max_impact_steps"),
    ("engine", "stick_speed"),
    ("engine", "static_contact_natural_frequency"),
    ("log", "rate_hz"),
    ("analytic", "flight"),
    ("engine.rapier2d", "precision"),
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
            // A signal (an abort on a failed allocation under the limit) has no exit code: say which it was.
            #[cfg(unix)]
            if let Some(signal) = std::os::unix::process::ExitStatusExt::signal(&status) {
                err.push_str(&format!("\nkilled by signal {signal}"));
            }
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

/// Issue 29, item 1: a gate never passes on nothing. Engine lists in the scene and on the command line (none,
/// empty, one, both, one the other leaves out) and exact sides cut short (`max_impacts = 1`, persistent contact
/// off) through `check`, seeded: exit 0 only when every engine asked for ran and the exact reference covered
/// the scene; otherwise exit 1 with the `not_compared` case failing in JUnit; never a JUnit file without a test
/// case. `XCHECK_FUZZ_GATES` (default 24) sets the number of cases.
#[test]
fn a_gate_never_passes_on_nothing() {
    use impact_xcheck::sides::{run_scene, RunOptions};
    let root = crate::common::root();
    let dir = tempfile::tempdir().unwrap();
    let scenes = [("incline-slide", None), ("bouncing-disk", Some(3.0)), ("disk-oblique-stick", None)];
    let lists: [Option<&[&str]>; 5] =
        [None, Some(&[]), Some(&["rapier2d"]), Some(&["box2d"]), Some(&["rapier2d", "box2d"])];
    let flags: [Option<&str>; 4] = [None, Some("rapier2d"), Some("box2d"), Some("rapier2d,box2d")];
    let tables = ["", "[analytic]\nmax_impacts = 1\n", "[analytic]\npersistent_contact = false\n"];
    let built: Vec<&str> = impact_xcheck::engine::built().iter().map(|e| e.name()).collect();
    let mut rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[29; 32]);
    let cases = env_count("XCHECK_FUZZ_GATES", 24);
    let (mut passed, mut uncovered) = (0, 0);
    for case in 0..cases {
        let mut pick = |n: usize| rng.next_u32() as usize % n;
        let (name, duration) = scenes[pick(scenes.len())];
        let list = lists[pick(lists.len())];
        let flag = flags[pick(flags.len())].filter(|f| f.split(',').all(|e| built.contains(&e)));
        let table = tables[pick(tables.len())];
        let mut text = std::fs::read_to_string(root.join(format!("reference/scenes/{name}.toml"))).unwrap();
        if let Some(d) = duration {
            text = text
                .lines()
                .map(|l| if l.starts_with("duration") { format!("duration = {d}") } else { l.into() })
                .collect::<Vec<_>>()
                .join("\n")
                + "\n";
        }
        if let Some(l) = list {
            let quoted: Vec<String> = l.iter().map(|e| format!("\"{e}\"")).collect();
            text += &format!("\n[engine]\nengines = [{}]\n", quoted.join(", "));
        }
        text += &format!("\n{table}");
        let path = dir.path().join(format!("case-{case}.toml"));
        std::fs::write(&path, &text).unwrap();
        // What the gate must see: the engines asked for that the scene leaves out, and the reference's reach.
        let scene = impact_xcheck::Scene::load(&path).unwrap();
        let asked: Vec<&str> = flag.map_or(built.clone(), |f| f.split(',').collect());
        let left_out = asked.iter().filter(|e| list.is_some_and(|l| !l.contains(e))).count();
        let r = run_scene(&scene, &RunOptions::analytic_only());
        let short = r.reference.termination.time() < scene.duration * (1.0 - 1e-12);
        let junit = dir.path().join(format!("case-{case}.xml"));
        let mut args = vec!["check", path.to_str().unwrap(), "--junit", junit.to_str().unwrap()];
        args.extend(flag.map(|f| ["--engines", f]).into_iter().flatten());
        let (code, err) = xcheck_bounded(&root, &args);
        let xml = std::fs::read_to_string(&junit).unwrap_or_default();
        println!("case {case}: {name} engines {list:?} --engines {flag:?} {table:?}: left out {left_out}, short {short}, exit {code:?}");
        assert!(matches!(code, Some(0) | Some(1)), "case {case}: exit {code:?}: {err}");
        assert!(xml.contains("<testcase "), "case {case}: a JUnit file without a test case: {xml}");
        if left_out > 0 || short {
            uncovered += 1;
            assert_eq!(code, Some(1), "case {case}: passed on a scene not (wholly) compared");
            assert!(xml.contains("name=\"not_compared\" time=\"0\">\n      <failure"), "case {case}: {xml}");
        }
        passed += usize::from(code == Some(0));
    }
    println!("{cases} cases: {uncovered} not wholly compared (all failed), {passed} passed");
    assert!(uncovered > 0 && uncovered < cases as usize, "the seed covers both kinds");
}

/// Issue 29's surfaces, seeded: files of many errors of several kinds (every error counted, at most a hundred of
/// each kind kept, in the order of the file); values around and beyond the new ranges (phase, zeno_speed,
/// stick_speed, the tolerances, steps and rates: refused exactly outside, with the range's words, never inside);
/// scenes with some or all lines ended CRLF (read as with LF); deviation records with bands of any length and
/// value (accepted exactly when two finite numbers around the measured value); agreement overrides of misspelt
/// scenes (refused exactly when no scene of the suite has the name, in-process and through `check`).
/// `XCHECK_FUZZ_SURFACES` (default 400) sets the cases of each part.
#[test]
fn many_errors_ranges_crlf_bands_and_overrides_are_judged_exactly() {
    use impact_xcheck::gate::{Agreement, Deviations};
    use impact_xcheck::scene::limits::field_range;
    use impact_xcheck::scene::MAX_SHOWN_PER_KIND;
    use impact_xcheck::Scene;
    let root = crate::common::root();
    let read = |p: &str| std::fs::read_to_string(root.join(p)).unwrap();
    let cases = env_count("XCHECK_FUZZ_SURFACES", 400);
    let runner = |seed: u8, n: u32| {
        let config = Config { cases: n, failure_persistence: None, ..Config::default() };
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]))
    };
    let disk = read("reference/scenes/bouncing-disk.toml");

    // Many errors of four kinds at once.
    let strategy = (0..3000usize, 0..3000usize, 0..300usize, 0..300usize);
    runner(41, cases / 10)
        .run(&strategy, |(tables, keys, ranges, colours)| {
            let mut text = disk.replacen("[body]\n", &format!("[body]\n{}", (0..keys).map(|i| format!("k{i} = 1\n")).collect::<String>()), 1);
            for i in 0..ranges + colours {
                let extra = if i < ranges { "motion = { frequency = -1.0 }" } else { "colour = 1" };
                text += &format!("[[obstacles]]\nname = \"o{i}\"\nkind = \"line\"\npoint = [0.0, {}]\ndirection = [1.0, 0.0]\n{extra}\n", -1.0 - i as f64);
            }
            text += &(0..tables).map(|i| format!("[t{i}]\n")).collect::<String>();
            let total = tables + keys + ranges + colours;
            match Scene::check(&text, Path::new("many.toml")) {
                Ok(_) => prop_assert_eq!(total, 0),
                Err(e) => {
                    prop_assert_eq!(e.total(), total);
                    let shown: usize = [tables, keys, ranges, colours].iter().map(|n| (*n).min(MAX_SHOWN_PER_KIND)).sum();
                    prop_assert_eq!(e.len(), shown);
                    prop_assert!(e.omitted.iter().all(|o| o.count > 0));
                    let places: Vec<(usize, usize)> = e.iter().map(|x| x.location.unwrap()).collect();
                    prop_assert!(places.windows(2).all(|w| w[0] <= w[1]), "in the order of the file");
                }
            }
            Ok(())
        })
        .unwrap();
    println!("many errors: {} files of up to 6600 errors, each counted", cases / 10);

    // Values around and beyond the new ranges: (field as errors name it, scene, text to replace, its format).
    let wedge = read("reference/scenes/damper-wedge-vibrating.toml");
    let paper = read("reference/scenes/paper-newton-frictionless.toml");
    let fields: Vec<(&str, &str, &str)> = vec![
        ("obstacles[1].motion.phase", &wedge, "phase = 0.0"),
        ("analytic.zeno_speed", &disk, ""),
        ("analytic.contact_atol", &disk, ""),
        ("analytic.contact_rtol", &disk, ""),
        ("analytic.sample_interval", &disk, ""),
        ("engine.stick_speed", &disk, ""),
        ("engine.dt", &disk, ""),
        ("log.rate_hz", &disk, ""),
        ("body.inertia", &disk, "inertia = 0.125"),
        ("body.shape.p1", &paper, "p1 = 2.0"),
        ("body.shape.p2", &paper, "p2 = 2.0"),
    ];
    // A bound (0: the lowest, 1: the highest) moved by k steps of 1e-9 of itself, or any magnitude.
    let value = prop_oneof![
        (0usize..2, -2i32..3).prop_map(|(end, k)| (Some(end), k as f64)),
        (-30.0f64..30.0, any::<bool>()).prop_map(|(e, neg)| (None, if neg { -10f64.powf(e) } else { 10f64.powf(e) })),
    ];
    let strategy = (0..fields.len(), value);
    let (refused, inside) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    runner(43, cases)
        .run(&strategy, |(f, (end, k))| {
            let (field, base, at) = fields[f];
            let range = field_range(field).unwrap();
            let v = match end {
                Some(0) => {
                    if range.min == 0.0 {
                        k.abs() * 1e-300
                    } else {
                        range.min * (1.0 + k * 1e-9 * range.min.signum())
                    }
                }
                Some(_) => range.max * (1.0 + k * 1e-9 * range.max.signum()),
                None => k,
            };
            let key = field.rsplit('.').next().unwrap();
            let text = if at.is_empty() {
                let table = field.split('.').next().unwrap();
                format!("{base}\n[{table}]\n{key} = {v:?}\n")
            } else {
                base.replacen(at, &format!("{key} = {v:?}"), 1)
            };
            let errors = match Scene::check(&text, Path::new("range.toml")) {
                Ok(_) => Vec::new(),
                Err(e) => e.errors,
            };
            let by_range = errors.iter().any(|e| e.field == field && e.expected == range.expected());
            prop_assert_eq!(
                by_range,
                !range.contains(v),
                "{} = {:?}: {:?}",
                field,
                v,
                errors.first().map(|e| e.to_string())
            );
            if by_range {
                refused.set(refused.get() + 1)
            } else {
                inside.set(inside.get() + 1)
            }
            Ok(())
        })
        .unwrap();
    println!("ranges: {cases} values, {} refused by their range, {} inside it", refused.get(), inside.get());

    // CRLF on some or all lines, with a multi-line description: read as the LF scene.
    let mut scenes: Vec<String> = std::fs::read_dir(root.join("reference/scenes"))
        .unwrap()
        .flatten()
        .map(|e| std::fs::read_to_string(e.path()).unwrap())
        .collect();
    scenes.sort();
    let strategy = (0..scenes.len(), proptest::collection::vec(any::<bool>(), 64), any::<bool>());
    runner(47, cases / 4)
        .run(&strategy, |(s, crs, multi)| {
            let mut lf = scenes[s].clone();
            if multi {
                let line = lf.lines().find(|l| l.starts_with("description = \"")).unwrap().to_string();
                lf = lf.replacen(&line, &format!("description = \"\"\"\n{}\n\"\"\"", &line[15..line.len() - 1]), 1);
            }
            let mixed: String = lf
                .split_inclusive('\n')
                .enumerate()
                .map(|(i, l)| if crs[i % crs.len()] { l.replace('\n', "\r\n") } else { l.to_string() })
                .collect();
            let shown = |t: &str| {
                let mut sc = Scene::parse(t, Path::new("crlf.toml")).unwrap_or_else(|e| panic!("{e}"));
                sc.source_text.clear();
                format!("{sc:?}")
            };
            prop_assert_eq!(shown(&lf), shown(&mixed));
            Ok(())
        })
        .unwrap();
    println!("crlf: {} scenes with mixed line ends, each read as with LF", cases / 4);

    // Deviation records with bands of every length and value.
    let deviations = read("reference/deviations.toml");
    let records: Vec<usize> = deviations.match_indices("band = [").map(|(i, _)| i).collect();
    let number = prop_oneof![
        Just("-1.0"),
        Just("0.0"),
        Just("0.5m"),
        Just("m"),
        Just("2m"),
        Just("1e300"),
        Just("nan"),
        Just("inf"),
        Just("-inf")
    ];
    let strategy = (0..records.len(), proptest::collection::vec(number, 0..6));
    let file = Path::new("deviations.toml");
    let (accepted, refused) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    runner(53, cases)
        .run(&strategy, |(r, numbers)| {
            let at = records[r];
            let end = at + deviations[at..].find('\n').unwrap();
            let before = &deviations[..at];
            let measured: f64 = before[before.rfind("measured = ").unwrap() + 11..].lines().next().unwrap().parse().unwrap();
            let header = &before[before.rfind("[deviations.").unwrap() + 1..];
            let record = &header[..header.find(']').unwrap()];
            let values: Vec<String> = numbers.iter().map(|n| match *n {
                "0.5m" => format!("{:?}", 0.5 * measured),
                "m" => format!("{measured:?}"),
                "2m" => format!("{:?}", 2.0 * measured),
                n => n.to_string(),
            }).collect();
            let text = format!("{before}band = [{}]{}", values.join(", "), &deviations[end..]);
            let nums: Vec<f64> = values.iter().map(|v| v.parse().unwrap()).collect();
            let valid = matches!(nums[..], [lo, hi] if lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo <= measured && measured <= hi);
            match Deviations::parse(&text, file) {
                Ok(d) => {
                    prop_assert!(valid, "[{}] accepted for measured {}", values.join(", "), measured);
                    prop_assert_eq!(d.records.len(), records.len());
                    accepted.set(accepted.get() + 1);
                }
                Err(e) => {
                    prop_assert!(!valid, "[{}] refused: {}", values.join(", "), e);
                    let msg = e.to_string();
                    prop_assert!(msg.contains("deviations.toml") && msg.contains(record), "{}", msg);
                    refused.set(refused.get() + 1);
                }
            }
            Ok(())
        })
        .unwrap();
    println!(
        "bands: {cases} records, {} accepted, {} refused naming the file and the record",
        accepted.get(),
        refused.get()
    );

    // Overrides of misspelt scenes: refused exactly when the suite has no scene of the name.
    let agreement = read("reference/agreement.toml");
    let names: std::collections::BTreeSet<String> =
        scenes.iter().map(|t| t.parse::<toml::Table>().unwrap()["name"].as_str().unwrap().to_string()).collect();
    let listed: Vec<String> = names.iter().cloned().collect();
    let strategy = (0..listed.len(), 0..4usize, any::<usize>());
    let work = tempfile::tempdir().unwrap();
    let suite = work.path().join("suite");
    std::fs::create_dir_all(suite.join("scenes")).unwrap();
    for e in std::fs::read_dir(root.join("reference/scenes")).unwrap().flatten() {
        std::fs::copy(e.path(), suite.join("scenes").join(e.file_name())).unwrap();
    }
    let through_binary = std::cell::RefCell::new(Vec::<(String, bool)>::new());
    let refused = std::cell::Cell::new(0);
    runner(59, cases / 4)
        .run(&strategy, |(s, edit, at)| {
            let mut name: Vec<char> = listed[s].chars().collect();
            let i = at % name.len();
            match edit {
                0 => {}
                1 => {
                    name.remove(i);
                }
                2 => name.insert(i, 'x'),
                _ => {
                    let j = (i + 1) % name.len();
                    name.swap(i, j)
                }
            }
            let name: String = name.into_iter().collect();
            if agreement.contains(&format!("[scenes.{name}]")) || name.is_empty() {
                return Ok(());
            }
            let text =
                format!("{agreement}\n[scenes.\"{name}\"]\nimpact_time = {{ bound = 2.0, reason = \"a test\" }}\n");
            let file = suite.join("agreement.toml");
            let a = Agreement::parse(&text, &file).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let known = names.contains(&name);
            match a.check_scenes(&names, "the suite") {
                Ok(()) => prop_assert!(known, "{} accepted", name),
                Err(e) => {
                    prop_assert!(!known, "{} refused: {}", name, e);
                    prop_assert!(e.to_string().contains(&format!("[scenes.{name}]")), "{}", e);
                    refused.set(refused.get() + 1);
                }
            }
            if through_binary.borrow().len() < 6 && (known || through_binary.borrow().iter().all(|(_, k)| !k)) {
                through_binary.borrow_mut().push((text, known));
            }
            Ok(())
        })
        .unwrap();
    for (text, known) in through_binary.into_inner() {
        std::fs::write(suite.join("agreement.toml"), &text).unwrap();
        let (code, err) =
            xcheck_bounded(&suite, &["check", "scenes/disk-oblique-stick.toml", "--agreement", "agreement.toml"]);
        println!("override of a scene {}: exit {code:?}", if known { "of the suite" } else { "not in the suite" });
        assert_eq!(code == Some(2), !known, "{err}");
    }
    println!("overrides: {} misspelt names refused", refused.get());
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
