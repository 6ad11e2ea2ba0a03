//! `xcheck init`: the folder a team commits, outside this checkout, and its GitHub Actions workflow run command
//! by command as the runner would (read with an independent YAML parser, tests/workflow_steps.py): the check job
//! before and after the team records its deviations, the sweep's matrix shard by shard, and the merge.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::common::root;

/// Runs `xcheck` in `dir` and prints the command, its exit code and its output.
fn xcheck_in(dir: &Path, args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_xcheck")).current_dir(dir).args(args).output().unwrap();
    print_output(&format!("xcheck {}", args.join(" ")), &out);
    out
}

fn print_output(command: &str, out: &Output) {
    println!(
        "$ {command}\nexit {:?}\n{}{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs a workflow step's `run` text in bash in `dir`, with this build's `xcheck` first on PATH, as a runner
/// would after the install step; `${{ matrix.shard }}` replaced by `shard`.
fn run_step(dir: &Path, run: &str, shard: Option<u64>, summary: &Path) -> Output {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_xcheck"));
    let path = format!("{}:{}", bin.parent().unwrap().display(), std::env::var("PATH").unwrap_or_default());
    let script = match shard {
        Some(s) => run.replace("${{ matrix.shard }}", &s.to_string()),
        None => run.to_string(),
    };
    assert!(!script.contains("${{"), "an expression the test does not stand in for: {script}");
    let out = Command::new("bash")
        .args(["-euo", "pipefail", "-c", &script])
        .current_dir(dir)
        .env("PATH", path)
        .env("GITHUB_STEP_SUMMARY", summary)
        .output()
        .unwrap();
    print_output(&script, &out);
    out
}

/// The workflow as PyYAML reads it.
fn workflow(dir: &Path) -> serde_json::Value {
    let out = Command::new("python3")
        .arg(root().join("tests/workflow_steps.py"))
        .arg(dir.join(".github/workflows/xcheck.yml"))
        .output()
        .expect("python3 (bash tests/setup.sh installs PyYAML)");
    assert!(out.status.success(), "the workflow is not YAML PyYAML reads: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Runs every step of `job` (the install step aside: this build stands in for it); returns the exit code of
/// each `run` step by its text, and checks that what each upload step names is there.
fn run_job(dir: &Path, job: &serde_json::Value, shard: Option<u64>, summary: &Path) -> Vec<(String, i32)> {
    let mut codes = Vec::new();
    for step in job["steps"].as_array().unwrap() {
        if let Some(run) = step["run"].as_str() {
            if run.starts_with("cargo install") {
                assert!(run.contains(&format!("impact-xcheck@{}", env!("CARGO_PKG_VERSION"))), "{run}");
                continue;
            }
            let out = run_step(dir, run, shard, summary);
            codes.push((run.to_string(), out.status.code().unwrap_or(-1)));
            if out.status.code() != Some(0) {
                // A failing step ends the job, as on the runner (uploads marked `if: always()` still run).
                break;
            }
        } else if step["uses"].as_str().unwrap().starts_with("actions/upload-artifact") {
            let path = step["with"]["path"].as_str().unwrap();
            let path = shard.map_or(path.to_string(), |s| path.replace("${{ matrix.shard }}", &s.to_string()));
            assert!(dir.join(&path).exists(), "the upload step's {path} was not written");
        }
    }
    codes
}

#[test]
fn init_writes_a_folder_whose_workflow_runs_and_never_overwrites() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("team");
    let out = xcheck_in(tmp.path(), &["init", "team"]);
    assert_eq!(out.status.code(), Some(0));
    let listed = String::from_utf8_lossy(&out.stdout);
    let files = [
        "scenes/first-drop.toml",
        "scenes/scene.schema.json",
        "deviations.toml",
        "sweep.toml",
        ".github/workflows/xcheck.yml",
    ];
    for f in files {
        assert!(dir.join(f).is_file() && listed.contains(f), "{f} not written or not listed");
    }
    // Never overwrites: a second init is refused and changes nothing.
    std::fs::write(dir.join("deviations.toml"), "# my records\n").unwrap();
    let before: Vec<Vec<u8>> = files.iter().map(|f| std::fs::read(dir.join(f)).unwrap()).collect();
    let again = xcheck_in(tmp.path(), &["init", "team"]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("refusing to overwrite"));
    let after: Vec<Vec<u8>> = files.iter().map(|f| std::fs::read(dir.join(f)).unwrap()).collect();
    assert_eq!(before, after, "a refused init wrote something");
    std::fs::write(dir.join("deviations.toml"), impact_xcheck::gate::STARTER).unwrap();

    let wf = workflow(&dir);
    let jobs = wf["jobs"].as_array().unwrap();
    let names: Vec<&str> = jobs.iter().map(|j| j["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["check", "sweep", "merge"]);
    assert_eq!(wf["on"], serde_json::json!(["pull_request", "push"]));
    assert_eq!(jobs[2]["needs"], serde_json::json!(["sweep"]));
    let summary = dir.join("step-summary.md");

    // The check job before any record: the starting scene's engines deviate (a finding, not a test failure),
    // so the job fails, with each deviation a failing JUnit case and a summary page written.
    let codes = run_job(&dir, &jobs[0], None, &summary);
    println!("check job, no records: {codes:?}");
    assert_eq!(codes.iter().map(|(_, c)| *c).collect::<Vec<_>>(), [0, 1], "validate passes, check fails");
    let junit = std::fs::read_to_string(dir.join("xcheck-junit.xml")).unwrap();
    let doc = roxmltree::Document::parse(&junit).unwrap();
    let failures: usize = doc.descendants().filter(|n| n.has_tag_name("failure")).count();
    assert!(failures > 0, "a new deviation is a failing case");
    assert!(std::fs::read_to_string(&summary).unwrap().contains("first-drop"));

    // What init tells the team to do: record the understood deviations, then write their finding.
    let accept = xcheck_in(&dir, &["check", "scenes", "--deviations", "deviations.toml", "--accept"]);
    assert_eq!(accept.status.code(), Some(1), "records without a finding still fail");
    let records = std::fs::read_to_string(dir.join("deviations.toml")).unwrap();
    assert!(records.starts_with(impact_xcheck::gate::STARTER), "the header comment is kept");
    let written = records.replace("finding = \"\"", "finding = \"starting-scene\"")
        + "\n[findings.starting-scene]\ntext = \"Measured on the starting scene; understood for this test.\"\n";
    std::fs::write(dir.join("deviations.toml"), written).unwrap();
    let codes = run_job(&dir, &jobs[0], None, &summary);
    println!("check job, deviations recorded: {codes:?}");
    assert!(codes.iter().all(|(_, c)| *c == 0), "{codes:?}");
    let junit = std::fs::read_to_string(dir.join("xcheck-junit.xml")).unwrap();
    let doc = roxmltree::Document::parse(&junit).unwrap();
    let cases = doc.descendants().filter(|n| n.has_tag_name("testcase")).count();
    assert!(cases > 0 && doc.descendants().all(|n| !n.has_tag_name("failure")), "{junit}");

    // The sweep's matrix, shard by shard, then the merge of what the shards uploaded.
    let shards: Vec<u64> = jobs[1]["shards"].as_array().unwrap().iter().map(|s| s.as_u64().unwrap()).collect();
    assert_eq!(shards.len(), impact_xcheck::suite::SWEEP_SHARDS);
    for &s in &shards {
        let codes = run_job(&dir, &jobs[1], Some(s), &summary);
        assert!(codes.iter().all(|(_, c)| *c == 0), "shard {s}: {codes:?}");
    }
    let codes = run_job(&dir, &jobs[2], None, &summary);
    assert!(codes.iter().all(|(_, c)| *c == 0), "merge: {codes:?}");
    let merged = impact_xcheck::sweep::read_csv(&dir.join("sweep/sweep.csv")).unwrap();
    println!("merged sweep: {} rows", merged.len());
    // The grid: 4 time steps x (rapier2d 2 iteration counts + Box2D 2 substep counts) engine points.
    assert!(merged.len() >= 16, "{} rows", merged.len());
}
