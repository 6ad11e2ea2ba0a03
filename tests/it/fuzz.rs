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
