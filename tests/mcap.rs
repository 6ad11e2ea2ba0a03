//! The run log (MCAP): read back by an independent reader (Python `mcap`), validated against the official
//! Foxglove schemas (npm `@foxglove/schemas` with `ajv`), cut short, written twice, written where it cannot be.
//!
//! Needs the test set-up: `bash tests/setup.sh` (pip `mcap`; npm packages into target/npm, or the folder in
//! `XCHECK_NPM_DIR`). Without it the tests that need it fail and say so.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::time::Instant;

use serde_json::{json, Value};

use impact_xcheck::output::summary::Summary;
use impact_xcheck::record::{self, schema, ChannelGroup, Channels, Compression, LogOptions, RecordError};
use impact_xcheck::{run_scene, RunOptions, RunResult, Scene};

const FRICTIONLESS: &str = "reference/scenes/paper-fitted-newton-frictionless.toml";
/// Poisson law with friction: the like-for-like reference differs from the scene's own law.
const POISSON: &str = "reference/scenes/paper-fitted-poisson-sliding.toml";

fn manifest(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn run(rel: &str) -> RunResult {
    let scene = Scene::load(&manifest(rel)).expect("reference scene loads");
    run_scene(&scene, &RunOptions::default())
}

/// The frictionless paper scene, both sides, run once for all tests.
fn frictionless() -> &'static RunResult {
    static R: OnceLock<RunResult> = OnceLock::new();
    R.get_or_init(|| run(FRICTIONLESS))
}

fn python_mcap() {
    let ok = Command::new("python3").args(["-c", "import mcap.reader"]).status().is_ok_and(|s| s.success());
    assert!(
        ok,
        "python3 cannot import the `mcap` package: run the test set-up `bash tests/setup.sh` (pip install mcap)"
    );
}

fn npm_dir() -> PathBuf {
    let dir = std::env::var_os("XCHECK_NPM_DIR").map(PathBuf::from).unwrap_or_else(|| manifest("target/npm"));
    for pkg in ["@foxglove/schemas", "ajv"] {
        assert!(
            dir.join("node_modules").join(pkg).is_dir(),
            "npm package {pkg} is not installed in {}: run the test set-up `bash tests/setup.sh`",
            dir.display()
        );
    }
    dir
}

/// Runs the Python reader; returns (exit code, stdout, stderr).
fn python_reader(file: &Path, extra: &[&Path]) -> (i32, String, String) {
    python_mcap();
    let mut cmd = Command::new("python3");
    cmd.arg(manifest("tests/mcap_reader.py")).arg(file);
    for (flag, p) in ["--expected", "--summary"].iter().zip(extra) {
        cmd.arg(flag).arg(p);
    }
    let out = cmd.output().expect("python3 runs");
    let s = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (out.status.code().unwrap_or(-1), s(&out.stdout), s(&out.stderr))
}

fn write(result: &RunResult, dir: &Path, name: &str, options: &LogOptions) -> (PathBuf, record::WriteStats) {
    let path = dir.join(name);
    let t = Instant::now();
    let stats = record::write_run(result, &path, options).expect("log written");
    println!("{}: {stats:?} in {:.1} ms", path.display(), t.elapsed().as_secs_f64() * 1e3);
    (path, stats)
}

/// Samples kept from an engine run of `steps` steps of `dt` at `rate`: every `stride`-th step and the start.
fn engine_samples(steps: usize, dt: f64, rate: f64) -> usize {
    let stride = 1.0 / (dt * rate);
    assert!((stride - stride.round()).abs() < 1e-9 && stride >= 1.0, "test assumes an integer stride");
    steps / stride.round() as usize + 1
}

/// Expected messages per topic, from the summary (not from the writer).
fn expected_topics(s: &Summary, rate: f64) -> BTreeMap<String, usize> {
    let mut t = BTreeMap::new();
    let analytic_n = (s.analytic.termination.time() * rate + 1e-6).floor() as usize + 1;
    let mut sides = vec![("analytic", analytic_n, s.analytic.impacts.len())];
    let mut log = s.analytic.impacts.len() + 1;
    if let Some(e) = &s.engine {
        let n = engine_samples(e.steps, e.dt, rate);
        sides.push(("engine", n, e.impacts.len()));
        log += e.impacts.len() + 1 + e.warnings.len();
        t.insert("/diff".to_string(), n);
    }
    for (side, n, impacts) in sides {
        for (topic, count) in [("body", 1), ("tf", n), ("contacts", impacts), ("state", n), ("impacts", impacts)] {
            t.insert(format!("/{side}/{topic}"), count);
        }
    }
    t.insert("/scene/lines".into(), 1);
    t.insert("/log".into(), log);
    t
}

fn schema_of(topic: &str) -> &'static str {
    use schema::names::*;
    match topic.rsplit('/').next().unwrap() {
        "lines" | "body" | "contacts" => SCENE_UPDATE,
        "tf" => FRAME_TRANSFORMS,
        "log" => LOG,
        "state" => BODY_STATE,
        "diff" => DIFFERENCE,
        "impacts" => IMPACT,
        other => panic!("unknown topic kind {other}"),
    }
}

fn expected_json(r: &RunResult, rate: f64) -> Value {
    let s = Summary::from_run(r);
    let mut topics = expected_topics(&s, rate);
    topics.retain(|_, n| *n > 0); // a channel without messages is not seen by a message reader
    let schemas: BTreeMap<&String, &str> = topics.keys().map(|t| (t, schema_of(t))).collect();
    let end = s.engine.as_ref().map_or(0.0, |e| e.steps as f64 * e.dt).max(s.analytic.termination.time());
    json!({
        "topics": topics,
        "schemas": schemas,
        "time_range": [0, (end * 1e9).round() as u64],
        "metadata": {
            "name": record::METADATA_NAME,
            "values": {
                "scene": s.scene,
                "scene_sha256": s.scene_sha256,
                "harness_version": s.harness_version,
                "rapier_version": s.rapier_version,
                "log.rate_hz": rate.to_string(),
            }
        },
        "attachment": {
            "name": r.scene.source.file_name().unwrap().to_string_lossy(),
            "media_type": "application/toml",
            "sha256": s.scene_sha256,
        }
    })
}

/// Writes the log, the summary and the expected counts; runs the Python reader on them.
fn check_with_python(r: &RunResult, options: &LogOptions) {
    let dir = tempfile::tempdir().unwrap();
    let (path, stats) = write(r, dir.path(), "run.mcap", options);
    let expected = dir.path().join("expected.json");
    let summary = dir.path().join("summary.json");
    let exp = expected_json(r, options.rate_hz);
    std::fs::write(&expected, serde_json::to_string_pretty(&exp).unwrap()).unwrap();
    std::fs::write(&summary, Summary::from_run(r).to_json()).unwrap();
    let (code, out, err) = python_reader(&path, &[&expected, &summary]);
    println!("{out}{err}");
    assert_eq!(code, 0, "the Python reader rejected the log: {err}");
    let total: u64 = exp["topics"].as_object().unwrap().values().map(|v| v.as_u64().unwrap()).sum();
    assert_eq!(stats.messages as u64, total);
    assert_eq!(stats.channels, expected_topics(&Summary::from_run(r), options.rate_hz).len());
    assert_eq!(stats.bytes, std::fs::metadata(&path).unwrap().len());
}

#[test]
fn python_reader_counts_match_the_summary() {
    let r = frictionless();
    let e = r.engine.as_ref().unwrap();
    println!(
        "{}: analytic {} impacts, engine {} impacts, {} steps, {} warnings",
        r.scene.name,
        r.analytic.impacts.len(),
        e.impacts.len(),
        e.steps,
        e.warnings.len()
    );
    assert!(!r.analytic.impacts.is_empty() && !e.impacts.is_empty());
    check_with_python(r, &LogOptions::default());
}

#[test]
fn python_reader_at_another_rate_and_with_a_reference_side() {
    // 100 Hz: 101 samples a side over 1 s.
    check_with_python(frictionless(), &LogOptions { rate_hz: 100.0, ..LogOptions::default() });
    // The Poisson scene: the reference (Newton + Coulomb) is its own side, and /diff compares the engine with it.
    let r = run(POISSON);
    assert_ne!(r.reference.law, r.analytic.law);
    let dir = tempfile::tempdir().unwrap();
    let (path, _) = write(&r, dir.path(), "poisson.mcap", &LogOptions::default());
    let text = record::inspect(&path).unwrap();
    let count = |topic: &str| {
        text.lines()
            .find(|l| l.split_whitespace().nth(1) == Some(topic))
            .map(|l| l.split_whitespace().nth(4).unwrap().parse::<usize>().unwrap())
    };
    assert_eq!(count("/reference/impacts"), Some(r.reference.impacts.len()));
    assert_eq!(count("/reference/state"), Some(1001));
    assert_eq!(count("/diff"), Some(1001));
    let (code, out, err) = python_reader(&path, &[]);
    println!("{out}{err}");
    assert_eq!(code, 0);
}

#[test]
fn every_compression_reads_back() {
    // Uncompressed (the default), lz4 and zstd chunks: the same messages, read by the Python reader.
    let r = frictionless();
    for compression in [Compression::None, Compression::Lz4, Compression::Zstd] {
        let options = LogOptions { compression, ..LogOptions::default() };
        check_with_python(r, &options);
        let dir = tempfile::tempdir().unwrap();
        let (path, _) = write(r, dir.path(), "run.mcap", &options);
        let text = record::inspect(&path).unwrap();
        let chunks = text.lines().find(|l| l.starts_with("chunks:")).unwrap().to_string();
        println!("{compression:?}: {chunks}");
        let kind = match compression {
            Compression::None => "none",
            Compression::Lz4 => "lz4",
            Compression::Zstd => "zstd",
        };
        assert!(chunks.contains(kind), "{chunks}");
    }
}

#[test]
fn analytic_only_logs_the_analytic_side() {
    let scene = Scene::load(&manifest(FRICTIONLESS)).unwrap();
    let r = run_scene(&scene, &RunOptions { analytic_only: true, ..RunOptions::default() });
    check_with_python(&r, &LogOptions::default());
}

#[test]
fn channel_groups_not_asked_for_are_not_written() {
    let r = frictionless();
    let dir = tempfile::tempdir().unwrap();
    let mut sizes = Vec::new();
    for (name, channels) in [
        ("all", Channels::ALL),
        ("events", Channels::only(&[ChannelGroup::Events])),
        ("scene", Channels::only(&[ChannelGroup::Scene])),
        ("plots", Channels::only(&[ChannelGroup::Plots])),
        ("none", Channels::NONE),
    ] {
        let (path, stats) =
            write(r, dir.path(), &format!("{name}.mcap"), &LogOptions { channels, ..LogOptions::default() });
        let bytes = std::fs::read(&path).unwrap();
        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        let topics: Vec<String> = summary.channels.values().map(|c| c.topic.clone()).collect();
        let groups = |t: &String| match schema_of(t) {
            schema::names::SCENE_UPDATE | schema::names::FRAME_TRANSFORMS => ChannelGroup::Scene,
            schema::names::LOG | schema::names::IMPACT => ChannelGroup::Events,
            _ => ChannelGroup::Plots,
        };
        for t in &topics {
            let g = groups(t);
            let on = match g {
                ChannelGroup::Scene => channels.scene,
                ChannelGroup::Plots => channels.plots,
                ChannelGroup::Events => channels.events,
            };
            assert!(on, "{name}: channel {t} of group {g:?} was written");
        }
        // Metadata and attachment are always there.
        assert_eq!(summary.metadata_indexes.len(), 1);
        assert_eq!(summary.attachment_indexes.len(), 1);
        println!("{name}: {} channels, {} messages, {} bytes", topics.len(), stats.messages, stats.bytes);
        sizes.push((name, stats));
    }
    let all = sizes[0].1;
    for (name, s) in &sizes[1..] {
        assert!(s.bytes < all.bytes && s.messages < all.messages, "{name}: {s:?} vs all {all:?}");
    }
    let parts: usize = sizes[1..4].iter().map(|(_, s)| s.messages).sum();
    assert_eq!(parts, all.messages, "the groups partition the messages");
    assert_eq!(sizes[4].1.messages, 0);
}

#[test]
fn a_file_cut_short_or_corrupted_is_detected() {
    let r = frictionless();
    let dir = tempfile::tempdir().unwrap();
    let (path, stats) = write(r, dir.path(), "run.mcap", &LogOptions::default());
    let bytes = std::fs::read(&path).unwrap();
    // Whole: both readers accept it.
    assert_eq!(python_reader(&path, &[]).0, 0);
    record::inspect(&path).expect("inspect reads the whole file");

    let cut = dir.path().join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let (code, _, err) = python_reader(&cut, &[]);
    println!("cut to {} of {} bytes: python exit {code}: {}", bytes.len() / 2, stats.bytes, err.trim());
    assert_eq!(code, 2, "the Python reader must report a file cut short as unreadable");
    let e = record::inspect(&cut).expect_err("inspect must reject a file cut short");
    println!("inspect: {e}");
    assert!(matches!(e, RecordError::Invalid { .. }) && e.to_string().contains("cut.mcap"));
    assert!(e.to_string().contains("cut short"));

    // One flipped byte in the middle of the data: a CRC fails (or the chunk no longer decompresses).
    let bad = dir.path().join("flipped.mcap");
    let mut flipped = bytes.clone();
    flipped[bytes.len() / 3] ^= 0x40;
    std::fs::write(&bad, &flipped).unwrap();
    let (code, _, err) = python_reader(&bad, &[]);
    println!("flipped byte: python exit {code}: {}", err.trim());
    assert_eq!(code, 2);
    let e = record::inspect(&bad).expect_err("inspect must reject a corrupted file");
    println!("inspect: {e}");
}

#[test]
fn the_same_input_gives_the_same_bytes() {
    let r = frictionless();
    let dir = tempfile::tempdir().unwrap();
    for compression in [Compression::None, Compression::Lz4, Compression::Zstd] {
        let options = LogOptions { compression, ..LogOptions::default() };
        let (a, _) = write(r, dir.path(), "a.mcap", &options);
        let (b, _) = write(r, dir.path(), "b.mcap", &options);
        let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
        assert!(a == b, "{compression:?}: two writes differ ({} and {} bytes)", a.len(), b.len());
        let (mem, _) = record::write_to(r, std::io::Cursor::new(Vec::new()), &options).unwrap();
        assert!(mem.into_inner() == a, "{compression:?}: writing to memory gives other bytes than to a file");
        println!("{compression:?}: identical, {} bytes", a.len());
    }
}

/// Dumps every message with the schema the file carries for it.
fn dump_messages(path: &Path) -> Value {
    let bytes = std::fs::read(path).unwrap();
    let mut schemas = serde_json::Map::new();
    let mut messages = Vec::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let s = m.channel.schema.as_ref().expect("every channel has a schema");
        assert_eq!(s.encoding, "jsonschema");
        assert_eq!(m.channel.message_encoding, "json");
        if !schemas.contains_key(&s.name) {
            let v: Value = serde_json::from_slice(&s.data).unwrap();
            let problems = schema::foxglove_readable(&v);
            assert!(problems.is_empty(), "{}: Foxglove cannot read this schema: {problems:?}", s.name);
            schemas.insert(s.name.clone(), v);
        }
        let data: Value = serde_json::from_slice(&m.data).unwrap();
        messages.push(json!({ "topic": m.channel.topic, "schema": s.name, "data": data }));
    }
    json!({ "schemas": schemas, "messages": messages })
}

#[test]
fn every_message_validates_against_the_official_foxglove_schemas() {
    let npm = npm_dir();
    let dir = tempfile::tempdir().unwrap();
    let (path, _) = write(frictionless(), dir.path(), "run.mcap", &LogOptions::default());
    let dump = dump_messages(&path);
    let names: Vec<&String> = dump["schemas"].as_object().unwrap().keys().collect();
    println!("schemas in the file: {names:?}");
    // The frictionless scene has no persistent contact, so no `xcheck.Contact` (see the contact test below).
    for name in schema::ALL.iter().filter(|n| **n != schema::names::CONTACT) {
        assert!(dump["schemas"].get(*name).is_some(), "schema {name} is not in the log");
    }
    let dump_path = dir.path().join("dump.json");
    std::fs::write(&dump_path, serde_json::to_string(&dump).unwrap()).unwrap();
    let out = Command::new("node")
        .arg(manifest("tests/foxglove_schemas.js"))
        .arg(&dump_path)
        .arg(&npm)
        .output()
        .expect("node runs (install Node.js, then bash tests/setup.sh)");
    let (so, se) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    println!("{so}{se}");
    assert!(out.status.success(), "schema validation failed:\n{se}");
}

#[test]
fn the_validator_catches_a_wrong_message() {
    // The check above must be able to fail: a transform without `w`, and a log line with a string level.
    let npm = npm_dir();
    let dir = tempfile::tempdir().unwrap();
    let (path, _) = write(frictionless(), dir.path(), "run.mcap", &LogOptions::default());
    let mut dump = dump_messages(&path);
    for m in dump["messages"].as_array_mut().unwrap() {
        if m["schema"] == schema::names::FRAME_TRANSFORMS {
            m["data"]["transforms"][0]["rotation"].as_object_mut().unwrap().remove("w");
        }
        if m["schema"] == schema::names::LOG {
            m["data"]["level"] = json!("INFO");
        }
    }
    let dump_path = dir.path().join("dump.json");
    std::fs::write(&dump_path, serde_json::to_string(&dump).unwrap()).unwrap();
    let out =
        Command::new("node").arg(manifest("tests/foxglove_schemas.js")).arg(&dump_path).arg(&npm).output().unwrap();
    let se = String::from_utf8_lossy(&out.stderr);
    println!("{}", se.lines().take(4).collect::<Vec<_>>().join("\n"));
    assert!(!out.status.success());
    assert!(se.contains("/analytic/tf (foxglove.FrameTransforms) fails the official schema"), "{se}");
    assert!(se.contains("/log (foxglove.Log) fails the official schema"), "{se}");
}

#[test]
fn impact_messages_carry_every_summary_impact_key() {
    let r = frictionless();
    let s = Summary::from_run(r);
    let schema: Value = serde_json::from_str(schema::schema_json(schema::names::IMPACT).unwrap()).unwrap();
    let props = schema["properties"].as_object().unwrap();
    let engine = serde_json::to_value(&s.engine.as_ref().unwrap().impacts[0]).unwrap();
    let analytic = serde_json::to_value(&s.analytic.impacts[0]).unwrap();
    for record in [analytic, engine] {
        for key in record.as_object().unwrap().keys() {
            assert!(props.contains_key(key), "the summary's impact key `{key}` is not in xcheck.Impact");
        }
    }
}

#[test]
fn writing_is_atomic() {
    let r = frictionless();
    let dir = tempfile::tempdir().unwrap();
    let listing = |d: &Path| {
        let mut v: Vec<String> =
            std::fs::read_dir(d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
        v.sort();
        v
    };

    // The folder is a file.
    let file = dir.path().join("not-a-folder");
    std::fs::write(&file, "x").unwrap();
    let target = file.join("run.mcap");
    let e = record::write_run(r, &target, &LogOptions::default()).expect_err("cannot write under a file");
    println!("folder is a file: {e}");
    assert!(e.to_string().contains("not-a-folder/run.mcap"), "the error names the path: {e}");
    assert_eq!(listing(dir.path()), ["not-a-folder"]);
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");

    // The destination is a folder: the rename fails, and the temporary file is removed.
    let occupied = dir.path().join("occupied.mcap");
    std::fs::create_dir(&occupied).unwrap();
    std::fs::write(occupied.join("keep"), "k").unwrap();
    let e = record::write_run(r, &occupied, &LogOptions::default()).expect_err("cannot rename over a folder");
    println!("destination is a folder: {e}");
    assert!(e.to_string().contains("occupied.mcap"));
    assert_eq!(listing(dir.path()), ["not-a-folder", "occupied.mcap"], "no temporary file left");

    // A failed write leaves an existing log as it was; a successful one replaces it whole.
    let existing = dir.path().join("run.mcap");
    std::fs::write(&existing, "old").unwrap();
    let e = record::write_run(r, &existing, &LogOptions { rate_hz: 0.0, ..LogOptions::default() }).unwrap_err();
    println!("bad rate: {e}");
    assert!(e.to_string().contains("run.mcap") && e.to_string().contains("rate"));
    assert_eq!(std::fs::read_to_string(&existing).unwrap(), "old");
    record::write_run(r, &existing, &LogOptions::default()).unwrap();
    assert!(std::fs::read(&existing).unwrap().starts_with(b"\x89MCAP0\r\n"));
    assert_eq!(listing(dir.path()), ["not-a-folder", "occupied.mcap", "run.mcap"]);

    // A read-only folder (only meaningful when not root: root writes anyway).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let ro = dir.path().join("ro");
        std::fs::create_dir(&ro).unwrap();
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
        let probe = std::fs::File::create(ro.join("probe")).is_ok();
        let _ = std::fs::remove_file(ro.join("probe"));
        if probe {
            println!("read-only folder: skipped, this user can write there anyway (root)");
        } else {
            let e = record::write_run(r, &ro.join("run.mcap"), &LogOptions::default()).unwrap_err();
            println!("read-only folder: {e}");
            assert!(listing(&ro).is_empty());
        }
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
}

#[test]
fn inspect_lists_channels_schemas_counts_and_time_range() {
    let r = frictionless();
    let dir = tempfile::tempdir().unwrap();
    let (path, _) = write(r, dir.path(), "run.mcap", &LogOptions::default());
    let text = record::inspect(&path).unwrap();
    println!("{text}");
    let s = Summary::from_run(r);
    for (topic, n) in expected_topics(&s, 1000.0) {
        let line = text.lines().find(|l| l.split_whitespace().nth(1) == Some(topic.as_str()));
        let line = line.unwrap_or_else(|| panic!("{topic} not listed"));
        let cols: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(cols[2], schema_of(&topic), "{line}");
        assert_eq!(cols[4].parse::<usize>().unwrap(), n, "{line}");
    }
    assert!(text.contains("time 0.000000000 s .. 1.000000000 s"));
    assert!(text.contains(&format!("scene_sha256 = {}", s.scene_sha256)));
    assert!(text.contains("paper-fitted-newton-frictionless.toml  application/toml"));
    for name in schema::ALL.iter().filter(|n| **n != schema::names::CONTACT) {
        assert!(text.contains(name));
    }
}

#[test]
fn persistent_contact_is_logged_and_validates() {
    // The wedged damper: both sides in persistent contact, one platform moving; contact samples on
    // /<side>/contact (one per obstacle and sample, as in the summary), transitions on /log, the moving platform
    // redrawn on /scene/lines.
    let npm = npm_dir();
    let r = run("reference/scenes/damper-wedge-vibrating.toml");
    let dir = tempfile::tempdir().unwrap();
    let (path, _) = write(&r, dir.path(), "run.mcap", &LogOptions::default());
    let dump = dump_messages(&path);
    let count = |topic: &str| dump["messages"].as_array().unwrap().iter().filter(|m| m["topic"] == topic).count();
    let (a, e) = (count("/analytic/contact"), count("/engine/contact"));
    println!("contact messages: analytic {a}, engine {e}; scene/lines {}", count("/scene/lines"));
    assert_eq!(a, r.analytic.contact.samples.len());
    assert_eq!(e, r.engine.as_ref().unwrap().contact.samples.len());
    assert!(count("/scene/lines") > 100, "the moving platform is redrawn");
    let logs = dump["messages"].as_array().unwrap().iter().filter(|m| m["topic"] == "/log");
    let transitions = logs.filter(|m| m["data"]["message"].as_str().unwrap_or("").contains("stick-to-slip")).count();
    assert!(transitions > 0);
    let dump_path = dir.path().join("dump.json");
    std::fs::write(&dump_path, serde_json::to_string(&dump).unwrap()).unwrap();
    let out =
        Command::new("node").arg(manifest("tests/foxglove_schemas.js")).arg(&dump_path).arg(&npm).output().unwrap();
    println!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success());
}

/// Topics, schemas (by topic) and frames of a log.
fn contents(path: &Path) -> (BTreeMap<String, Value>, Vec<String>) {
    let bytes = std::fs::read(path).unwrap();
    let mut topics = BTreeMap::new();
    let mut frames = vec!["world".to_string()];
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let s = m.channel.schema.as_ref().unwrap();
        topics.entry(m.channel.topic.clone()).or_insert_with(|| serde_json::from_slice::<Value>(&s.data).unwrap());
        if s.name == schema::names::FRAME_TRANSFORMS {
            let v: Value = serde_json::from_slice(&m.data).unwrap();
            let child = v["transforms"][0]["child_frame_id"].as_str().unwrap().to_string();
            if !frames.contains(&child) {
                frames.push(child);
            }
        }
    }
    (topics, frames)
}

#[test]
fn the_layout_refers_to_what_the_logs_hold() {
    let layout: Value =
        serde_json::from_str(&std::fs::read_to_string(manifest("reference/foxglove-layout.json")).unwrap()).unwrap();
    // The union of a log with two sides and one with the reference side too.
    let dir = tempfile::tempdir().unwrap();
    let (a, _) = write(frictionless(), dir.path(), "a.mcap", &LogOptions::default());
    let (b, _) = write(&run(POISSON), dir.path(), "b.mcap", &LogOptions::default());
    let (mut topics, mut frames) = contents(&a);
    let (more, more_frames) = contents(&b);
    topics.extend(more);
    frames.extend(more_frames);
    let has_field = |topic: &str, path: &str| {
        let mut s = &topics[topic];
        for part in path.split('.') {
            let name = part.split('[').next().unwrap();
            s = &s["properties"][name];
            if part.contains('[') {
                s = &s["items"];
            }
            if s.is_null() {
                return false;
            }
        }
        true
    };

    let panels = layout["configById"].as_object().unwrap();
    let mut checked = 0;
    for (id, config) in panels {
        let kind = id.split('!').next().unwrap();
        match kind {
            "3D" => {
                let follow = config["followTf"].as_str().unwrap();
                assert!(frames.iter().any(|f| f == follow), "{id}: frame {follow} is not in the logs ({frames:?})");
                for topic in config["topics"].as_object().unwrap().keys() {
                    assert!(topics.contains_key(topic), "{id}: topic {topic} is not in the logs");
                    assert_eq!(topics[topic]["title"], schema::names::SCENE_UPDATE, "{id}: {topic}");
                    checked += 1;
                }
            }
            "Plot" => {
                for p in config["paths"].as_array().unwrap() {
                    let value = p["value"].as_str().unwrap();
                    let (topic, field) = value.split_once('.').unwrap();
                    assert!(topics.contains_key(topic), "{id}: topic of {value} is not in the logs");
                    assert!(has_field(topic, field), "{id}: {value}: no such field in {}", topics[topic]["title"]);
                    checked += 1;
                }
            }
            "RosOut" => {
                let topic = config["topicToRender"].as_str().unwrap();
                assert_eq!(topics[topic]["title"], schema::names::LOG, "{id}");
                checked += 1;
            }
            other => panic!("{id}: unexpected panel type {other}"),
        }
    }
    // Every panel of the layout tree is configured, and every configured panel is placed.
    fn leaves(node: &Value, out: &mut Vec<String>) {
        match node {
            Value::String(s) => out.push(s.clone()),
            _ => ["first", "second"].iter().for_each(|k| leaves(&node[*k], out)),
        }
    }
    let mut placed = Vec::new();
    leaves(&layout["layout"], &mut placed);
    placed.sort();
    let mut configured: Vec<String> = panels.keys().cloned().collect();
    configured.sort();
    assert_eq!(placed, configured);
    println!("layout: {} panels, {checked} topics and paths found in the logs", panels.len());
}

/// A file that fails once `limit` bytes have been written to it.
struct FailingAfter {
    inner: std::io::Cursor<Vec<u8>>,
    limit: u64,
}

impl std::io::Write for FailingAfter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.inner.position() + buf.len() as u64 > self.limit {
            return Err(std::io::Error::other("disk full (test)"));
        }
        self.inner.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl std::io::Seek for FailingAfter {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        self.inner.seek(pos)
    }
}

#[test]
fn write_errors_are_reported_wherever_they_happen() {
    // Early (header, channels), in the middle (while messages stream), and in `finish()` (summary section).
    let r = frictionless();
    let (whole, _) = record::write_to(r, std::io::Cursor::new(Vec::new()), &LogOptions::default()).unwrap();
    let size = whole.into_inner().len() as u64;
    for limit in [10, 5_000, size / 2, size - 100] {
        let w = FailingAfter { inner: std::io::Cursor::new(Vec::new()), limit };
        let e = record::write_to(r, w, &LogOptions::default()).err().expect("the error is reported");
        println!("failing after {limit} of {size} bytes: {e}");
        assert!(e.to_string().contains("I/O error") || format!("{e:?}").contains("disk full"), "{e:?}");
    }
}
