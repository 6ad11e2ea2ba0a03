//! The run log (MCAP): read back by an independent reader (Python `mcap` with `mcap-protobuf-support`), its
//! Foxglove messages checked against the official definitions (`foxglove-schemas-protobuf`), cut short, written
//! twice, written where it cannot be.
//!
//! Needs the test set-up: `bash tests/setup.sh` (pip `mcap`, `mcap-protobuf-support`,
//! `foxglove-schemas-protobuf`). Without it the tests that need it fail and say so.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::time::Instant;

use serde_json::{json, Value};

use impact_xcheck::record::messages::{self as schema, names};
use impact_xcheck::record::{self, ChannelGroup, Channels, Compression, LogOptions, RecordError, CARRIED_IMPACTS};
use impact_xcheck::summary::Summary;
use impact_xcheck::{run_scene, RunOptions, RunResult, Scene};
use prost::Message as _;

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
    let import = "import mcap.reader, mcap_protobuf.decoder, foxglove_schemas_protobuf";
    let ok = Command::new("python3").args(["-c", import]).status().is_ok_and(|s| s.success());
    assert!(
        ok,
        "python3 cannot import `mcap`, `mcap_protobuf` and `foxglove_schemas_protobuf`: run the test set-up \
         `bash tests/setup.sh` (pip install mcap mcap-protobuf-support foxglove-schemas-protobuf)"
    );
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

/// Instants with contact samples: one `/SIDE/contact` message each.
fn contact_times(h: &impact_xcheck::trace::ContactHistory) -> usize {
    let mut n = 0;
    let mut last = f64::NAN;
    for s in &h.samples {
        if s.t != last {
            n += 1;
            last = s.t;
        }
    }
    n
}

/// Expected messages per topic, from the summary (not from the writer), and the contact samples of the run.
fn expected_topics(r: &RunResult, rate: f64) -> BTreeMap<String, usize> {
    let s = &Summary::new(r, None);
    let mut t = BTreeMap::new();
    let analytic_n = (s.analytic.termination.time() * rate + 1e-6).floor() as usize + 1;
    let sides = vec![("analytic", analytic_n, s.analytic.impacts.len(), contact_times(&r.analytic.contact))];
    let mut log = s.analytic.impacts.len() + 1;
    let mut sides: Vec<(String, usize, usize, usize)> =
        sides.into_iter().map(|(n, a, b, c)| (n.to_string(), a, b, c)).collect();
    for (e, side) in s.engines.iter().zip(&r.engines) {
        let n = engine_samples(e.run.steps, e.settings.dt, rate);
        let name = e.engine.name().to_string();
        sides.push((name.clone(), n, e.run.impacts.len(), contact_times(&side.run.contact)));
        log += e.run.impacts.len() + 1 + e.run.notes.len();
        t.insert(format!("/{name}/diff"), n);
    }
    for (side, n, impacts, contact) in sides {
        let topics =
            [("body", 1), ("tf", n), ("contacts", impacts), ("state", n), ("impacts", impacts), ("contact", contact)];
        for (topic, count) in topics {
            t.insert(format!("/{side}/{topic}"), count);
        }
    }
    t.insert("/scene/lines".into(), 1);
    t.insert("/log".into(), log);
    t
}

fn schema_of(topic: &str) -> &'static str {
    use names::*;
    match topic.rsplit('/').next().unwrap() {
        "lines" | "body" | "contacts" => SCENE_UPDATE,
        "tf" => FRAME_TRANSFORMS,
        "log" => LOG,
        "state" => BODY_STATE,
        "diff" => DIFFERENCE,
        "impacts" => IMPACT,
        "contact" => CONTACT,
        other => panic!("unknown topic kind {other}"),
    }
}

/// The expected counts, schemas, metadata and attachment of `r`'s log at `rate`, with the lines it carries values
/// of: every line of the scene (each reference scene's lines are all near its body).
fn expected_json(r: &RunResult, rate: f64) -> Value {
    let lines: Vec<&str> = r.scene.obstacles.iter().map(|l| l.name.as_str()).collect();
    expected_with_lines(r, rate, &lines)
}

fn expected_with_lines(r: &RunResult, rate: f64, lines: &[&str]) -> Value {
    let s = Summary::new(r, None);
    let mut topics = expected_topics(r, rate);
    topics.retain(|_, n| *n > 0); // a channel without messages is not seen by a message reader
    let schemas: BTreeMap<&String, &str> = topics.keys().map(|t| (t, schema_of(t))).collect();
    let end = s
        .engines
        .iter()
        .map(|e| e.run.steps as f64 * e.settings.dt)
        .fold(0.0, f64::max)
        .max(s.analytic.termination.time());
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
                "rapier2d.version": r.engine(impact_xcheck::model::EngineId::Rapier2d).map(|_| impact_xcheck::engine::rapier::VERSION),
                "log.rate_hz": rate.to_string(),
                "log.lines": lines.join(", "),
            }
        },
        "lines": lines,
        "attachment": {
            "name": r.scene.source.file_name().unwrap().to_string_lossy(),
            "media_type": "application/toml",
            "sha256": s.scene_sha256,
        }
    })
}

/// Writes the log, the summary and the expected counts; runs the Python reader on them.
fn check_with_python(r: &RunResult, options: &LogOptions) {
    check_lines_with_python(r, options, expected_json(r, options.rate_hz));
}

/// [`check_with_python`] against the expectation `exp`.
fn check_lines_with_python(r: &RunResult, options: &LogOptions, exp: Value) {
    let dir = tempfile::tempdir().unwrap();
    let (path, stats) = write(r, dir.path(), "run.mcap", options);
    let expected = dir.path().join("expected.json");
    let summary = dir.path().join("summary.json");
    std::fs::write(&expected, serde_json::to_string_pretty(&exp).unwrap()).unwrap();
    std::fs::write(&summary, Summary::new(r, None).to_json()).unwrap();
    let (code, out, err) = python_reader(&path, &[&expected, &summary]);
    println!("{out}{err}");
    assert_eq!(code, 0, "the Python reader rejected the log: {err}");
    let total: u64 = exp["topics"].as_object().unwrap().values().map(|v| v.as_u64().unwrap()).sum();
    assert_eq!(stats.messages as u64, total);
    assert_eq!(stats.channels, expected_topics(r, options.rate_hz).len());
    assert_eq!(stats.bytes, std::fs::metadata(&path).unwrap().len());
}

#[test]
fn python_reader_counts_match_the_summary() {
    let r = frictionless();
    let e = &r.engines[0].run;
    println!(
        "{}: analytic {} impacts, engine {} impacts, {} steps, {} warnings",
        r.scene.name,
        r.analytic.impacts.len(),
        e.impacts.len(),
        e.steps,
        e.notes.len()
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
    assert_eq!(count("/rapier2d/diff"), Some(1001));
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
    let r = run_scene(&scene, &RunOptions::analytic_only());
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
            names::SCENE_UPDATE | names::FRAME_TRANSFORMS => ChannelGroup::Scene,
            names::LOG | names::IMPACT => ChannelGroup::Events,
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

/// Regression (issue 24): a file whose CRCs are all stored as 0 (MCAP's "not computed") was reported as "CRCs
/// checked, all match"; and a chunk index claiming an absurd uncompressed size made the reader allocate it.
#[test]
fn crcs_stored_as_zero_are_reported_not_computed_and_absurd_chunks_refused() {
    let r = frictionless();
    let dir = tempfile::tempdir().unwrap();
    let (path, _) = write(r, dir.path(), "run.mcap", &LogOptions::default());
    let whole = record::inspect(&path).unwrap();
    assert!(whole.contains("CRCs checked, all match") && !whole.contains("not computed"), "{whole}");
    let mut bytes = std::fs::read(&path).unwrap();
    let n = bytes.len();
    let u64_at = |b: &[u8], at: usize| u64::from_le_bytes(b[at..at + 8].try_into().unwrap()) as usize;
    // Footer: opcode, length, summary start, summary offset start, summary CRC; then the magic (8 bytes).
    let summary_start = u64_at(&bytes, n - 8 - 4 - 8 - 8);
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let mut zero = |at: usize| bytes[at..at + 4].fill(0);
    zero(n - 8 - 4); // summary section
    zero(summary_start - 4); // data section (the data end record just before the summary)
    for c in &summary.chunk_indexes {
        zero(c.chunk_start_offset as usize + 1 + 8 + 8 + 8 + 8); // the chunk's uncompressed CRC
    }
    for a in &summary.attachment_indexes {
        zero((a.offset + a.length) as usize - 4);
    }
    let unchecked = dir.path().join("no-crcs.mcap");
    std::fs::write(&unchecked, &bytes).unwrap();
    let text = record::inspect(&unchecked).unwrap();
    println!("{}", text.lines().find(|l| l.contains("CRC")).unwrap_or(""));
    assert!(text.contains("no CRC checked: the writer computed none") && !text.contains("all match"), "{text}");
    // A chunk whose index (and record) claim 2^64-1 uncompressed bytes.
    let c = &summary.chunk_indexes[0];
    let mut absurd = bytes.clone(); // CRCs not computed: the bound must hold without them
    let at = c.chunk_start_offset as usize + 1 + 8 + 8 + 8;
    absurd[at..at + 8].fill(0xff);
    // The chunk index's own copy: find its uncompressed size (the value of the chunk) in the summary section.
    let size = c.uncompressed_size.to_le_bytes();
    let index_at = (summary_start..n - 8).find(|&i| absurd[i..i + 8] == size).expect("the chunk index's size");
    absurd[index_at..index_at + 8].fill(0xff);
    let bad = dir.path().join("absurd.mcap");
    std::fs::write(&bad, &absurd).unwrap();
    let e = record::inspect(&bad).expect_err("an absurd chunk is damage");
    println!("absurd chunk: {e}");
    assert!(e.to_string().contains("uncompressed bytes") && e.to_string().contains("damaged"), "{e}");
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

/// The message descriptor `name` (`package.Message`) of a schema the log writes.
fn descriptor(name: &str) -> foxglove::prost_types::DescriptorProto {
    let s = schema::schema(name).unwrap_or_else(|| panic!("no schema {name}"));
    let set = foxglove::prost_types::FileDescriptorSet::decode(s.data.as_ref()).unwrap();
    let (package, message) = name.rsplit_once('.').unwrap();
    set.file
        .into_iter()
        .filter(|f| f.package.as_deref() == Some(package))
        .flat_map(|f| f.message_type)
        .find(|m| m.name.as_deref() == Some(message))
        .unwrap_or_else(|| panic!("{name} is not in its own schema"))
}

#[test]
fn every_foxglove_message_is_the_official_one() {
    // The Python reader compares each `foxglove.*` schema in the file with the official definition and parses
    // every message with the official class, which must give back the same bytes.
    let dir = tempfile::tempdir().unwrap();
    let (path, _) = write(frictionless(), dir.path(), "run.mcap", &LogOptions::default());
    let (code, out, err) = python_reader(&path, &[]);
    println!("{out}{err}");
    assert_eq!(code, 0, "{err}");
    for name in [names::SCENE_UPDATE, names::FRAME_TRANSFORMS, names::LOG] {
        assert!(out.contains(&format!("{name}: ")) && out.contains("match the official definition"), "{name}: {out}");
    }
    // The frictionless scene has no persistent contact, so no `xcheck.Contact` (see the contact test below).
    let text = record::inspect(&path).unwrap();
    for name in schema::ALL.iter().filter(|n| **n != names::CONTACT) {
        assert!(text.contains(name), "schema {name} is not in the log");
    }
}

#[test]
fn the_official_check_catches_a_wrong_message() {
    // The check above must be able to fail: a "foxglove.FrameTransforms" schema with a field renamed, and a log
    // line carrying a field the official Log does not have.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("wrong.mcap");
    let mut w = mcap::Writer::new(std::io::BufWriter::new(std::fs::File::create(&path).unwrap())).unwrap();
    let official = schema::schema(names::FRAME_TRANSFORMS).unwrap();
    let mut set = foxglove::prost_types::FileDescriptorSet::decode(official.data.as_ref()).unwrap();
    let field = set
        .file
        .iter_mut()
        .flat_map(|f| f.message_type.iter_mut())
        .filter(|m| m.name.as_deref() == Some("FrameTransform"))
        .flat_map(|m| m.field.iter_mut())
        .find(|f| f.name.as_deref() == Some("child_frame_id"))
        .expect("FrameTransform.child_frame_id");
    field.name = Some("child".into());
    let tf = w.add_schema(names::FRAME_TRANSFORMS, "protobuf", &set.encode_to_vec()).unwrap();
    let log = schema::schema(names::LOG).unwrap();
    let log_schema = w.add_schema(&log.name, &log.encoding, &log.data).unwrap();
    let tf_channel = w.add_channel(tf, "/analytic/tf", "protobuf", &BTreeMap::new()).unwrap();
    let log_channel = w.add_channel(log_schema, "/log", "protobuf", &BTreeMap::new()).unwrap();
    let header =
        |channel_id, sequence| mcap::records::MessageHeader { channel_id, sequence, log_time: 0, publish_time: 0 };
    let transform = foxglove::messages::FrameTransform {
        parent_frame_id: "world".into(),
        child_frame_id: "analytic/body".into(),
        ..Default::default()
    };
    let bytes = foxglove::messages::FrameTransforms { transforms: vec![transform] }.encode_to_vec();
    w.write_to_known_channel(&header(tf_channel, 1), &bytes).unwrap();
    let mut line = schema::log_line(0, schema::LOG_INFO, "hello".into(), "analytic").encode_to_vec();
    line.extend_from_slice(&[0x98, 0x06, 0x01]); // field 99, varint 1: not in foxglove.Log
    w.write_to_known_channel(&header(log_channel, 1), &line).unwrap();
    w.finish().unwrap();
    drop(w);
    let (code, out, err) = python_reader(&path, &[]);
    println!("{out}{}", err.lines().take(8).collect::<Vec<_>>().join("\n"));
    assert_eq!(code, 1);
    assert!(err.contains("foxglove.FrameTransforms.transforms: fields"), "{err}");
    assert!(err.contains("/log (foxglove.Log): the official class does not give back the same bytes"), "{err}");
}

#[test]
fn impact_messages_carry_every_summary_impact_key() {
    let r = frictionless();
    let s = Summary::new(r, None);
    let impact = descriptor(names::IMPACT);
    let props: Vec<&str> = impact.field.iter().filter_map(|f| f.name.as_deref()).collect();
    let engine = serde_json::to_value(&s.engines[0].run.impacts[0]).unwrap();
    let analytic = serde_json::to_value(&s.analytic.impacts[0]).unwrap();
    for record in [analytic, engine] {
        for key in record.as_object().unwrap().keys() {
            assert!(props.contains(&key.as_str()), "the summary's impact key `{key}` is not in xcheck.Impact");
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
    let s = Summary::new(r, None);
    for (topic, n) in expected_topics(r, 1000.0) {
        let line = text.lines().find(|l| l.split_whitespace().nth(1) == Some(topic.as_str()));
        let line = line.unwrap_or_else(|| panic!("{topic} not listed"));
        let cols: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(cols[2], schema_of(&topic), "{line}");
        assert_eq!(cols[4].parse::<usize>().unwrap(), n, "{line}");
    }
    assert!(text.contains("time 0.000000000 s .. 1.000000000 s"));
    // The CRCs were checked and matched, and the report says so.
    let crcs = text.lines().find(|l| l.starts_with("CRCs checked, all match:")).expect("a CRC line");
    let chunks = text.lines().find_map(|l| l.strip_prefix("time ")).and_then(|l| l.split(", ").nth(4)).unwrap();
    let n = chunks.split_whitespace().next().unwrap();
    assert!(crcs.contains(&format!("{n} of {n} chunks")) && crcs.contains("1 of 1 attachments"), "{crcs}");
    assert!(!crcs.contains("not stored"), "{crcs}");
    assert!(text.contains(&format!("scene_sha256 = {}", s.scene_sha256)));
    assert!(text.contains("paper-fitted-newton-frictionless.toml  application/toml"));
    for name in schema::ALL.iter().filter(|n| **n != names::CONTACT) {
        assert!(text.contains(name));
    }
}

#[test]
fn each_impact_marker_message_carries_the_latest_impacts_up_to_it() {
    // A viewer that jumps to an instant shows only the latest message of a topic: the k-th /SIDE/contacts
    // message holds the markers of the latest impacts up to k (at most CARRIED_IMPACTS, so that the log stays
    // linear in the impact count), at their own points, and only the newest one its numbers. The bouncing disk's
    // exact side has more impacts than the cap.
    let r = run("reference/scenes/bouncing-disk.toml");
    assert!(r.analytic.impacts.len() > CARRIED_IMPACTS, "{} exact impacts", r.analytic.impacts.len());
    let dir = tempfile::tempdir().unwrap();
    let (path, _) = write(&r, dir.path(), "run.mcap", &LogOptions::default());
    let bytes = std::fs::read(&path).unwrap();
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let Some(side) = m.channel.topic.strip_suffix("/contacts").map(|s| s.trim_start_matches('/').to_string())
        else {
            continue;
        };
        let impacts = match r.engines.iter().find(|e| e.engine.name() == side) {
            Some(e) => &e.run.impacts,
            None => &r.analytic.impacts,
        };
        let update = foxglove::messages::SceneUpdate::decode(m.data.as_ref()).unwrap();
        let k = seen.entry(side.clone()).or_default();
        let first = (*k + 1).saturating_sub(CARRIED_IMPACTS);
        assert_eq!(update.entities.len(), *k + 1 - first, "/{side}/contacts message {k}");
        for (e, i) in update.entities.iter().zip(first..) {
            assert_eq!(e.id, format!("{side}/impact/{i}"));
            let p = e.spheres[0].pose.as_ref().unwrap().position.as_ref().unwrap();
            assert!((p.x - impacts[i].point[0]).abs() < 1e-6 && (p.y - impacts[i].point[1]).abs() < 1e-6);
            assert_eq!(e.metadata.is_empty(), i < *k, "entity {i}: metadata only on the newest");
        }
        *k += 1;
    }
    println!("/SIDE/contacts messages: {seen:?} (each at most {CARRIED_IMPACTS} markers)");
    assert_eq!(seen.get("analytic"), Some(&r.analytic.impacts.len()));
    for e in &r.engines {
        assert_eq!(seen.get(e.engine.name()), Some(&e.run.impacts.len()), "{}", e.engine);
    }
}

#[test]
fn persistent_contact_is_logged_and_validates() {
    // The wedged damper: both sides in persistent contact, one platform moving; contact samples on
    // /<side>/contact (one per sample time, every obstacle in it), transitions on /log, the moving platform
    // drawn once on /scene/lines in its own frame and moved by transforms on /scene/tf.
    let r = run("reference/scenes/damper-wedge-vibrating.toml");
    let dir = tempfile::tempdir().unwrap();
    let (path, _) = write(&r, dir.path(), "run.mcap", &LogOptions::default());
    let bytes = std::fs::read(&path).unwrap();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut transitions = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        *counts.entry(m.channel.topic.clone()).or_default() += 1;
        if m.channel.topic == "/log" {
            let line = foxglove::messages::Log::decode(m.data.as_ref()).unwrap();
            transitions += usize::from(line.message.contains("stick-to-slip"));
        }
    }
    let count = |topic: &str| counts.get(topic).copied().unwrap_or(0);
    let (a, e) = (count("/analytic/contact"), count("/rapier2d/contact"));
    println!("contact messages: analytic {a}, engine {e}; scene/tf {}", count("/scene/tf"));
    assert_eq!(a, contact_times(&r.analytic.contact));
    assert_eq!(e, contact_times(&r.engines[0].run.contact));
    assert!(a > 0 && e > 0);
    assert_eq!(count("/scene/lines"), 1, "the lines are drawn once");
    assert_eq!(count("/scene/tf"), count("/analytic/tf"), "the moving platform moves at every analytic sample");
    assert!(transitions > 0);
    // Read back independently, the Foxglove messages checked against the official definitions.
    let (code, out, err) = python_reader(&path, &[]);
    println!("{out}{err}");
    assert_eq!(code, 0, "{err}");
}

/// Channels (topic -> schema name, with or without messages) and frames of a log.
fn contents(path: &Path) -> (BTreeMap<String, String>, Vec<String>) {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let topics = summary
        .channels
        .values()
        .map(|c| (c.topic.clone(), c.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default()))
        .collect();
    let mut frames = vec!["world".to_string()];
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.schema.as_ref().unwrap().name == names::FRAME_TRANSFORMS {
            let tf = foxglove::messages::FrameTransforms::decode(m.data.as_ref()).unwrap();
            for child in tf.transforms.into_iter().map(|t| t.child_frame_id) {
                if !frames.contains(&child) {
                    frames.push(child);
                }
            }
        }
    }
    (topics, frames)
}

/// Whether message path `field` (`total_energy`, `g_n[1]`, a filter `{obstacle_index==0}` before it) names
/// fields of the flat message `schema`.
fn has_field(schema_name: &str, field: &str) -> bool {
    let d = descriptor(schema_name);
    let named = |n: &str| d.field.iter().find(|f| f.name.as_deref() == Some(n));
    let repeated = foxglove::prost_types::field_descriptor_proto::Label::Repeated as i32;
    let (filter, rest) = match field.strip_prefix('{') {
        Some(f) => f.split_once("}.").unwrap(),
        None => ("", field),
    };
    let filter_ok = filter.is_empty() || filter.split_once("==").is_some_and(|(f, _)| named(f).is_some());
    let (name, indexed) = match rest.split_once('[') {
        Some((n, _)) => (n, true),
        None => (rest, false),
    };
    filter_ok && !name.contains('.') && named(name).is_some_and(|f| (f.label == Some(repeated)) == indexed)
}

#[test]
fn the_layout_refers_to_what_the_logs_hold() {
    let layout: Value =
        serde_json::from_str(&std::fs::read_to_string(manifest("reference/foxglove-layout.json")).unwrap()).unwrap();
    // A log with two sides, and one with the reference side too.
    let dir = tempfile::tempdir().unwrap();
    let (a, _) = write(frictionless(), dir.path(), "a.mcap", &LogOptions::default());
    let (b, _) = write(&run(POISSON), dir.path(), "b.mcap", &LogOptions::default());
    let logs = [contents(&a), contents(&b)];
    let in_any = |topic: &str| logs.iter().find_map(|(t, _)| t.get(topic));

    let panels = layout["configById"].as_object().unwrap();
    let mut checked = 0;
    for (id, config) in panels {
        // Titles that show in Foxglove and in Lichtblick.
        let title = config["foxglovePanelTitle"].as_str().unwrap_or_else(|| panic!("{id}: no foxglovePanelTitle"));
        assert_eq!(config["lichtblickPanelTitle"].as_str(), Some(title), "{id}: titles differ");
        let kind = id.split('!').next().unwrap();
        match kind {
            "3D" => {
                let follow = config["followTf"].as_str().unwrap();
                assert!(
                    logs.iter().any(|(_, frames)| frames.iter().any(|f| f == follow)),
                    "{id}: frame {follow} is not in the logs"
                );
                // No lines from the world origin to each body frame, and no frame axes: each frame of the logs
                // that the 3D panel would draw is hidden (moving lines' frames: those of the reference scenes).
                assert_eq!(config["scene"]["transforms"]["lineWidth"], 0, "{id}");
                // Transforms preloaded, so that a jump on the timeline finds them (Lichtblick warns otherwise).
                assert_eq!(config["scene"]["transforms"]["enablePreloading"], true, "{id}");
                let mut frames: Vec<String> = logs.iter().flat_map(|(_, frames)| frames.clone()).collect();
                for path in std::fs::read_dir(manifest("reference/scenes")).unwrap() {
                    let path = path.unwrap().path();
                    let scene = Scene::parse(&std::fs::read_to_string(&path).unwrap(), &path).unwrap();
                    frames
                        .extend(scene.obstacles.iter().filter(|o| o.is_moving()).map(|o| format!("lines/{}", o.name)));
                }
                for frame in &frames {
                    let key = format!("frame:{frame}");
                    assert_eq!(config["transforms"][key.as_str()]["visible"], false, "{id}: {key} is drawn");
                }
                for topic in config["topics"].as_object().unwrap().keys() {
                    let schema = in_any(topic).unwrap_or_else(|| panic!("{id}: topic {topic} is not in the logs"));
                    assert_eq!(schema, names::SCENE_UPDATE, "{id}: {topic}");
                    checked += 1;
                }
            }
            "Plot" => {
                for p in config["paths"].as_array().unwrap() {
                    let value = p["value"].as_str().unwrap();
                    let split = value.find(['{', '.']).unwrap();
                    let (topic, field) = (&value[..split], value[split..].trim_start_matches('.'));
                    // In every log, so that no series shows up empty and red for a side the run does not have.
                    for (topics, _) in &logs {
                        let schema = topics.get(topic).unwrap_or_else(|| panic!("{id}: {value}: no topic {topic}"));
                        assert!(has_field(schema, field), "{id}: {value}: no such field in {schema}");
                    }
                    checked += 1;
                }
            }
            "RosOut" => {
                let topic = config["topicToRender"].as_str().unwrap();
                assert_eq!(in_any(topic).map(String::as_str), Some(names::LOG), "{id}");
                checked += 1;
            }
            other => panic!("{id}: unexpected panel type {other}"),
        }
    }
    // Every topic with numbers to plot has a plot.
    let plotted: Vec<&str> =
        panels.values().filter_map(|c| c["paths"].as_array()).flatten().filter_map(|p| p["value"].as_str()).collect();
    for kind in ["state", "diff", "contact"] {
        assert!(plotted.iter().any(|p| p.contains(&format!("/{kind}"))), "no plot of /SIDE/{kind}");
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

/// A disk bouncing on a floor beside a wall it passes within a body size of, among 30 lines 50 m or more away.
fn many_line_scene() -> RunResult {
    let mut text = String::from(
        r#"name = "many-lines"
duration = 1.0
[body]
mass = 1.0
inertia = 0.125
position = [0.0, 1.0]
shape = { kind = "circle", radius = 0.5 }
[[obstacles]]
name = "floor"
kind = "line"
point = [0.0, 0.0]
direction = [1.0, 0.0]
[[obstacles]]
name = "near-wall"
kind = "line"
point = [0.9, 0.0]
direction = [0.0, 1.0]
"#,
    );
    text.push_str(&crate::common::far_lines(30, [0.0, 1.0], (50.0, 1.0), (0.3, 0.2)));
    // Bouncing for the whole second (e = 0.9 accumulates at 6 s): no persistent contact, no transitions.
    text.push_str("[contact]\nlaw = \"newton\"\nfriction = \"none\"\nrestitution = 0.9\n");
    let scene = Scene::parse(&text, "many-lines.toml".as_ref()).unwrap();
    run_scene(&scene, &RunOptions::default())
}

/// Regression (issue 29): every state message carried every line's gap (a 688 MB log with 100 lines). The log
/// carries the values of the lines the body comes near only, and says which.
#[test]
fn a_many_line_scene_logs_only_the_lines_near_the_body() {
    let r = many_line_scene();
    assert_eq!(r.scene.obstacles.len(), 32);
    assert!(r.analytic.impacts.iter().all(|i| i.obstacle == "floor"), "the wall is passed, not hit");
    // Independent of the writer's screen: the floor is hit, the wall is 0.4 m from the disk (within its 0.5 m
    // radius), every other line 49 m or more.
    let near = ["floor", "near-wall"];
    check_lines_with_python(&r, &LogOptions::default(), expected_with_lines(&r, 1000.0, &near));
    let dir = tempfile::tempdir().unwrap();
    let (path, near_stats) = write(&r, dir.path(), "run.mcap", &LogOptions::default());
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    for c in summary.channels.values().filter(|c| c.metadata.contains_key("g_n")) {
        assert_eq!(c.metadata["g_n"], "floor, near-wall", "{}", c.topic);
    }
    let text = record::inspect(&path).unwrap();
    let screened = text.lines().find(|l| l.contains("log.lines_screened_out")).unwrap_or_default();
    println!("{screened}\n{near_stats:?}");
    assert!(screened.contains("30 lines never within 0.5 m"), "{screened}");
}

/// A log whose sampled channels would exceed their budget is written at the highest rate that fits, its contact
/// samples on the logging grid, and says so; written uncompressed, it stays within the budget.
#[test]
fn a_log_beyond_its_budget_is_thinned_and_says_so() {
    let r = frictionless();
    let options = LogOptions { rate_hz: 1e6, compression: Compression::None, ..LogOptions::default() };
    let dir = tempfile::tempdir().unwrap();
    let (path, stats) = write(r, dir.path(), "run.mcap", &options);
    let text = record::inspect(&path).unwrap();
    let meta = |key: &str| {
        let line =
            text.lines().find(|l| l.trim_start().starts_with(&format!("{key} = "))).unwrap_or_else(|| panic!("{key}"));
        line.split(" = ").nth(1).unwrap().trim().to_string()
    };
    let rate: f64 = meta("log.rate_hz").parse().unwrap();
    println!("asked 1e6 Hz, written at {rate} Hz: {} bytes, {} messages", stats.bytes, stats.messages);
    assert_eq!(meta("log.rate_hz_requested"), "1000000");
    assert!(rate < 1e6 && rate > 1e4, "{rate}");
    let count = |topic: &str| {
        text.lines()
            .find(|l| l.split_whitespace().nth(1) == Some(topic))
            .map(|l| l.split_whitespace().nth(4).unwrap().parse::<usize>().unwrap())
            .unwrap()
    };
    assert_eq!(count("/analytic/state"), (rate * 1.0 + 1e-6).floor() as usize + 1, "the analytic side at that rate");
    assert_eq!(count("/rapier2d/state"), r.engines[0].run.steps + 1, "an engine logs its steps at most");
    // Uncompressed, the whole file (events, scene, metadata and attachment besides) is within the budget.
    assert!((stats.bytes as f64) < record::MAX_SAMPLED_BYTES + 1e6, "{} bytes", stats.bytes);
    let bytes = std::fs::read(&path).unwrap();
    let first_line = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .find(|m| m.channel.topic == "/log")
        .map(|m| foxglove::messages::Log::decode(m.data.as_ref()).unwrap())
        .unwrap();
    println!("first /log line: {}", first_line.message);
    assert!(first_line.message.starts_with("log thinned") && first_line.message.contains("asked: 1000000 Hz"));
}
