//! Damaged run logs through `xcheck inspect` under a 4 GiB address-space limit (issue 29: it aborted on
//! "memory allocation of 4600427019373577572 bytes failed"). A run's log in each compression (none, lz4, zstd)
//! is damaged where it hurts: a length, size or offset field of a record, in the file or inside a chunk's
//! records, set to an extreme or an off-by-one value, the chunk recompressed and every later offset moved so that
//! only that field is wrong; or bytes flipped, saturated, zeroed or cut. Then, or not, every CRC is computed
//! again, so that the damage reaches the framing checks instead of stopping at a CRC.
//!
//! The binary runs under `setrlimit(RLIMIT_AS, 4 GiB)` ([`super::bounded`]): reserving what a damaged length
//! says fails there, and the process aborts on a signal, which fails the test, where without the limit the
//! reservation would succeed untouched and the test pass by luck. Asserted: exit 0 or 2 only, within 60 s;
//! a refusal names the file; a field set to at least the file's size is always refused.
//!
//! Seeded; `XCHECK_FUZZ_LOGS` (default 120) sets the number of damaged logs, all through the binary.

use std::collections::BTreeMap;
use std::io::Read;
use std::ops::Range;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

use super::{damage, damaged, env_count, xcheck_bounded, Damage};

const MAGIC: usize = 8;
/// Opcode and record length.
const HEAD: usize = 9;

/// Record opcodes of the MCAP specification (<https://mcap.dev/spec>), spelled out here so that the test does
/// not share the reader's.
mod op {
    pub const HEADER: u8 = 0x01;
    pub const FOOTER: u8 = 0x02;
    pub const SCHEMA: u8 = 0x03;
    pub const CHANNEL: u8 = 0x04;
    pub const CHUNK: u8 = 0x06;
    pub const MESSAGE_INDEX: u8 = 0x07;
    pub const CHUNK_INDEX: u8 = 0x08;
    pub const ATTACHMENT: u8 = 0x09;
    pub const ATTACHMENT_INDEX: u8 = 0x0A;
    pub const STATISTICS: u8 = 0x0B;
    pub const METADATA: u8 = 0x0C;
    pub const METADATA_INDEX: u8 = 0x0D;
    pub const SUMMARY_OFFSET: u8 = 0x0E;
    pub const DATA_END: u8 = 0x0F;
}

#[derive(Clone, Debug)]
struct Rec {
    opcode: u8,
    at: usize,
    body: Range<usize>,
}

fn u64_at(b: &[u8], at: usize) -> u64 {
    u64::from_le_bytes(b[at..at + 8].try_into().unwrap())
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(b[at..at + 4].try_into().unwrap())
}

/// The records in `range` of `b`, up to the first that does not fit.
fn records(b: &[u8], range: Range<usize>) -> Vec<Rec> {
    let mut out = Vec::new();
    let mut p = range.start;
    while p + HEAD <= range.end {
        let end = usize::try_from(u64_at(b, p + 1)).ok().and_then(|l| (p + HEAD).checked_add(l));
        let Some(end) = end.filter(|e| *e <= range.end) else { break };
        out.push(Rec { opcode: b[p], at: p, body: p + HEAD..end });
        p = end;
    }
    out
}

/// The file's records, between the two magics.
fn file_records(b: &[u8]) -> Vec<Rec> {
    records(b, MAGIC..b.len().saturating_sub(MAGIC))
}

/// What a field holds: the byte length of what follows it, an offset in the file, an offset in a chunk's
/// records, or a size stated elsewhere than in front of its bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Length,
    Offset,
    ChunkOffset,
    Size,
}

#[derive(Clone, Debug)]
struct Field {
    name: &'static str,
    at: usize,
    width: usize,
    kind: Kind,
}

/// Reads a record's body field by field, listing its length, size and offset fields.
struct Cursor<'a> {
    b: &'a [u8],
    p: usize,
    end: usize,
    out: Vec<Field>,
}

impl Cursor<'_> {
    fn skip(&mut self, n: usize) {
        self.p += n;
    }

    fn num(&mut self, name: &'static str, width: usize, kind: Kind) {
        if self.p + width <= self.end {
            self.out.push(Field { name, at: self.p, width, kind });
        }
        self.p += width;
    }

    /// A length (u32 or u64) and the bytes it counts; their range.
    fn prefixed(&mut self, name: &'static str, width: usize) -> Range<usize> {
        if self.p + width > self.end {
            self.p = self.end + 1;
            return self.end..self.end;
        }
        let n = if width == 4 { u64::from(u32_at(self.b, self.p)) } else { u64_at(self.b, self.p) } as usize;
        self.num(name, width, Kind::Length);
        let start = self.p.min(self.end);
        self.p = self.p.saturating_add(n);
        start..self.p.min(self.end)
    }

    /// A map of strings: its length, and each key's and value's.
    fn string_map(&mut self, name: &'static str) {
        let range = self.prefixed(name, 4);
        let mut inner = Cursor { b: self.b, p: range.start, end: range.end, out: Vec::new() };
        while inner.p + 4 <= inner.end {
            inner.prefixed("map key or value", 4);
        }
        self.out.extend(inner.out);
    }

    /// An array of `width`-byte entries, each with an offset `at` bytes into it.
    fn offsets(&mut self, name: &'static str, width: usize, at: usize, kind: Kind) {
        let range = self.prefixed(name, 4);
        for entry in (range.start..range.end).step_by(width).filter(|e| e + width <= range.end) {
            self.out.push(Field { name: "entry offset", at: entry + at, width: 8, kind });
        }
    }
}

/// The length, size and offset fields of a record, as the specification lays its body out.
fn fields(b: &[u8], r: &Rec) -> Vec<Field> {
    let mut c = Cursor { b, p: r.body.start, end: r.body.end, out: Vec::new() };
    c.out.push(Field { name: "record length", at: r.at + 1, width: 8, kind: Kind::Length });
    match r.opcode {
        op::HEADER => {
            c.prefixed("profile", 4);
            c.prefixed("library", 4);
        }
        op::FOOTER => {
            c.num("summary_start", 8, Kind::Offset);
            c.num("summary_offset_start", 8, Kind::Offset);
        }
        op::SCHEMA => {
            c.skip(2);
            c.prefixed("name", 4);
            c.prefixed("encoding", 4);
            c.prefixed("data", 4);
        }
        op::CHANNEL => {
            c.skip(4);
            c.prefixed("topic", 4);
            c.prefixed("message_encoding", 4);
            c.string_map("metadata");
        }
        op::CHUNK => {
            c.skip(16);
            c.num("uncompressed_size", 8, Kind::Size);
            c.skip(4);
            c.prefixed("compression", 4);
            c.prefixed("compressed_size", 8);
        }
        op::MESSAGE_INDEX => {
            c.skip(2);
            c.offsets("records", 16, 8, Kind::ChunkOffset);
        }
        op::CHUNK_INDEX => {
            c.skip(16);
            c.num("chunk_start_offset", 8, Kind::Offset);
            c.num("chunk_length", 8, Kind::Size);
            c.offsets("message_index_offsets", 10, 2, Kind::Offset);
            c.num("message_index_length", 8, Kind::Size);
            c.prefixed("compression", 4);
            c.num("compressed_size", 8, Kind::Size);
            c.num("uncompressed_size", 8, Kind::Size);
        }
        op::ATTACHMENT => {
            c.skip(16);
            c.prefixed("name", 4);
            c.prefixed("media_type", 4);
            c.prefixed("data", 8);
        }
        op::ATTACHMENT_INDEX => {
            c.num("offset", 8, Kind::Offset);
            c.num("length", 8, Kind::Size);
            c.skip(16);
            c.num("data_size", 8, Kind::Size);
            c.prefixed("name", 4);
            c.prefixed("media_type", 4);
        }
        op::STATISTICS => {
            c.skip(8 + 2 + 4 * 4 + 8 + 8);
            c.prefixed("channel_message_counts", 4);
        }
        op::METADATA => {
            c.prefixed("name", 4);
            c.string_map("metadata");
        }
        op::METADATA_INDEX => {
            c.num("offset", 8, Kind::Offset);
            c.num("length", 8, Kind::Size);
            c.prefixed("name", 4);
        }
        op::SUMMARY_OFFSET => {
            c.skip(1);
            c.num("group_start", 8, Kind::Offset);
            c.num("group_length", 8, Kind::Size);
        }
        _ => {}
    }
    c.out
}

/// A chunk record's compression, where its CRC is, and its compressed data.
struct ChunkParts {
    compression: String,
    crc_at: usize,
    uncompressed_size: u64,
    data: Range<usize>,
}

fn chunk_parts(b: &[u8], r: &Rec) -> Option<ChunkParts> {
    let p = r.body.start;
    let crc_at = p + 24;
    let n = u32_at(b, crc_at + 4) as usize;
    let name = b.get(crc_at + 8..crc_at + 8 + n)?;
    let size_at = crc_at + 8 + n;
    let data_len = usize::try_from(u64_at(b, size_at)).ok()?;
    let data = size_at + 8..(size_at + 8).checked_add(data_len).filter(|e| *e <= r.body.end)?;
    let compression = String::from_utf8(name.to_vec()).ok()?;
    Some(ChunkParts { compression, crc_at, uncompressed_size: u64_at(b, p + 16), data })
}

/// A chunk's records, decompressed (at most its stated size, and 64 MiB: damaged data is read by the test too).
fn decompress(compression: &str, data: &[u8], size: u64) -> Option<Vec<u8>> {
    let limit = size.min(64 << 20);
    let mut out = Vec::new();
    match compression {
        "" => return Some(data.to_vec()),
        "zstd" => zstd::stream::read::Decoder::new(data).ok()?.take(limit).read_to_end(&mut out).ok()?,
        "lz4" => lz4::Decoder::new(data).ok()?.take(limit).read_to_end(&mut out).ok()?,
        _ => return None,
    };
    Some(out)
}

fn compress(compression: &str, records: &[u8]) -> Vec<u8> {
    match compression {
        "zstd" => zstd::bulk::compress(records, 1).unwrap(),
        "lz4" => {
            let mut e = lz4::EncoderBuilder::new().build(Vec::new()).unwrap();
            std::io::Write::write_all(&mut e, records).unwrap();
            e.finish().0
        }
        _ => records.to_vec(),
    }
}

/// `b` with the chunk `r` holding `records` instead (compressed as it was): the chunk record rebuilt, every
/// offset after it moved and the chunk's index updated, so that the file's framing stays whole.
fn replace_chunk(b: &[u8], r: &Rec, records: &[u8]) -> Vec<u8> {
    let parts = chunk_parts(b, r).unwrap();
    let data = compress(&parts.compression, records);
    let head = &b[r.body.start..parts.data.start - 8];
    let mut rec = vec![op::CHUNK];
    rec.extend_from_slice(&((head.len() + 8 + data.len()) as u64).to_le_bytes());
    rec.extend_from_slice(head);
    rec.extend_from_slice(&(data.len() as u64).to_le_bytes());
    rec.extend_from_slice(&data);
    let old_end = r.body.end;
    let delta = rec.len() as i64 - (old_end - r.at) as i64;
    let mut out = b[..r.at].to_vec();
    out.extend_from_slice(&rec);
    out.extend_from_slice(&b[old_end..]);
    let mut writes = Vec::new();
    for x in file_records(&out) {
        let fs = fields(&out, &x);
        for f in fs.iter().filter(|f| f.kind == Kind::Offset) {
            let v = u64_at(&out, f.at);
            if v >= old_end as u64 {
                writes.push((f.at, (v as i64 + delta) as u64));
            }
        }
        if x.opcode == op::CHUNK_INDEX
            && fs.iter().any(|f| f.name == "chunk_start_offset" && u64_at(&out, f.at) == r.at as u64)
        {
            for f in &fs {
                match f.name {
                    "chunk_length" => writes.push((f.at, rec.len() as u64)),
                    "compressed_size" if f.kind == Kind::Size => writes.push((f.at, data.len() as u64)),
                    _ => {}
                }
            }
        }
    }
    for (at, v) in writes {
        out[at..at + 8].copy_from_slice(&v.to_le_bytes());
    }
    out
}

/// Every CRC of `b` computed again where the records `recs` (of a whole file with the same layout) have them:
/// each chunk's (when it still decompresses, and its CRC was computed at all), each attachment's, the data
/// section's and the summary's.
fn fix_crcs(b: &mut [u8], recs: &[Rec]) {
    let put = |b: &mut [u8], at: usize, crc: u32| {
        if at + 4 <= b.len() {
            b[at..at + 4].copy_from_slice(&crc.to_le_bytes());
        }
    };
    let n = b.len();
    for r in recs.iter().filter(|r| r.body.end <= n) {
        match r.opcode {
            op::CHUNK => {
                let Some(p) = chunk_parts(b, r) else { continue };
                if u32_at(b, p.crc_at) != 0 {
                    if let Some(records) = decompress(&p.compression, &b[p.data.clone()], p.uncompressed_size) {
                        put(b, p.crc_at, crc32fast::hash(&records));
                    }
                }
            }
            op::ATTACHMENT if r.body.len() >= 4 => {
                let crc = crc32fast::hash(&b[r.body.start..r.body.end - 4]);
                put(b, r.body.end - 4, crc);
            }
            _ => {}
        }
    }
    let Some(end) = recs.iter().find(|r| r.opcode == op::DATA_END) else { return };
    if end.body.end <= b.len() {
        let crc = crc32fast::hash(&b[..end.at]);
        put(b, end.body.start, crc);
    }
    if n >= end.body.end + 12 && b.ends_with(&b"\x89MCAP0\r\n"[..]) {
        let crc = crc32fast::hash(&b[end.body.end..n - 12]);
        put(b, n - 12, crc);
    }
}

/// Every field that can be damaged, by class (inside a chunk or not, record kind, field name): a class is
/// picked first, then one of its fields, so that the thousands of message index entries do not drown the rest.
/// Each field: the index of the chunk record it lies in (inside a chunk) and the field, at its offset there.
type Catalogue = Vec<(Class, Vec<(Option<usize>, Field)>)>;

/// A class of fields: inside a chunk or not, the record's opcode, the field's name.
type Class = (bool, u8, &'static str);

fn catalogue(b: &[u8]) -> Catalogue {
    let mut classes: BTreeMap<Class, Vec<(Option<usize>, Field)>> = BTreeMap::new();
    let recs = file_records(b);
    for (k, r) in recs.iter().enumerate() {
        for f in fields(b, r) {
            classes.entry((false, r.opcode, f.name)).or_default().push((None, f));
        }
        if r.opcode != op::CHUNK {
            continue;
        }
        let p = chunk_parts(b, r).unwrap();
        let inner = decompress(&p.compression, &b[p.data], p.uncompressed_size).unwrap();
        for x in records(&inner, 0..inner.len()) {
            for f in fields(&inner, &x) {
                classes.entry((true, x.opcode, f.name)).or_default().push((Some(k), f));
            }
        }
    }
    classes.into_iter().collect()
}

/// A damage to a log.
#[derive(Clone, Debug)]
enum LogDamage {
    /// Field `field` of class `class` (see [`catalogue`]) set to value `value` of [`values`].
    Field { class: usize, field: usize, value: usize },
    /// Bytes damaged (see [`super::Damage`]).
    Bytes(Vec<Damage>),
}

fn log_damage() -> impl Strategy<Value = LogDamage> {
    prop_oneof![
        3 => (any::<usize>(), any::<usize>(), 0..9usize)
            .prop_map(|(class, field, value)| LogDamage::Field { class, field, value }),
        1 => proptest::collection::vec(damage(), 1..4).prop_map(LogDamage::Bytes),
    ]
}

/// The values a field is set to: extremes (2^32 - 1 or 2^64 - 1 and 7 less, 2^31, an f64's bits as a length,
/// 2^40, the file's size: the first six, each at least the file's size) and near misses (one more, one less,
/// zero).
fn values(width: usize, current: u64, file: u64) -> [u64; 9] {
    let max = if width == 4 { u64::from(u32::MAX) } else { u64::MAX };
    let extremes = [max, max - 7, 1 << 31, 0x3fd8_0000_00df_0564_u64.min(max), (1_u64 << 40).min(max), file];
    let near = [current.wrapping_add(1) & max, current.wrapping_sub(1) & max, 0];
    let mut all = [0; 9];
    all[..6].copy_from_slice(&extremes);
    all[6..].copy_from_slice(&near);
    all
}

/// `log` damaged by `d`, its CRCs computed again when `crcs`: the bytes, what was damaged (for the tally), and
/// whether the damage must be refused (a field set to at least the file's size).
fn apply(log: &[u8], cat: &Catalogue, d: &LogDamage, crcs: bool) -> (Vec<u8>, String, bool) {
    match d {
        LogDamage::Bytes(ds) => {
            let mut b = damaged(log, ds);
            if crcs {
                fix_crcs(&mut b, &file_records(log));
            }
            (b, "bytes".into(), false)
        }
        LogDamage::Field { class, field, value } => {
            let ((inner, opcode, name), fields) = &cat[class % cat.len()];
            let (chunk, f) = &fields[field % fields.len()];
            // The value set, and the one it replaced.
            let put = |b: &mut [u8], current: u64| {
                let v = values(f.width, current, log.len() as u64)[*value];
                b[f.at..f.at + f.width].copy_from_slice(&v.to_le_bytes()[..f.width]);
                (v, current)
            };
            let read = |b: &[u8]| if f.width == 4 { u64::from(u32_at(b, f.at)) } else { u64_at(b, f.at) };
            let (v, was);
            let b = match chunk {
                None => {
                    let mut b = log.to_vec();
                    let current = read(log);
                    (v, was) = put(&mut b, current);
                    if crcs {
                        fix_crcs(&mut b, &file_records(log));
                    }
                    b
                }
                Some(k) => {
                    let recs = file_records(log);
                    let r = &recs[*k];
                    let p = chunk_parts(log, r).unwrap();
                    let mut records = decompress(&p.compression, &log[p.data.clone()], p.uncompressed_size).unwrap();
                    let current = read(&records);
                    (v, was) = put(&mut records, current);
                    let mut b = if p.compression.is_empty() {
                        let mut b = log.to_vec();
                        b[p.data.clone()].copy_from_slice(&records);
                        b
                    } else {
                        replace_chunk(log, r, &records)
                    };
                    if crcs {
                        // The chunk's CRC over its damaged records, then the sections' over the rebuilt file.
                        let rebuilt = file_records(&b);
                        let q = chunk_parts(&b, &rebuilt[*k]).unwrap();
                        b[q.crc_at..q.crc_at + 4].copy_from_slice(&crc32fast::hash(&records).to_le_bytes());
                        let others: Vec<Rec> = rebuilt.into_iter().filter(|x| x.opcode != op::CHUNK).collect();
                        fix_crcs(&mut b, &others);
                    }
                    b
                }
            };
            let place = if *inner { "in a chunk:" } else { "file:" };
            // A near miss may be the value already there (zero for an empty name): no damage, said so.
            let what = format!("{place} {opcode:#04x} {name}{}", if v == was { " (unchanged)" } else { "" });
            (b, what, v >= log.len() as u64)
        }
    }
}

/// Issue 29, items 4 and 8: damaged logs never abort `inspect`, even where the reader would allocate what a
/// damaged length says; under a 4 GiB address-space limit such an allocation aborts, so the test sees it.
#[test]
fn damaged_logs_never_abort_inspect_under_an_address_space_limit() {
    let root = crate::common::root();
    let work = tempfile::tempdir().unwrap();
    let w = work.path();
    std::fs::copy(root.join("reference/scenes/bouncing-disk.toml"), w.join("disk.toml")).unwrap();
    let mut logs: Vec<(&str, Vec<u8>)> = Vec::new();
    for compression in ["none", "lz4", "zstd"] {
        let out = format!("log-{compression}");
        let args = [
            "run",
            "disk.toml",
            "--out",
            &out,
            "--engines",
            "rapier2d",
            "--no-report",
            "--quiet",
            "--log-rate",
            "100",
            "--log-compression",
            compression,
        ];
        let (code, err) = xcheck_bounded(w, &args);
        assert_eq!(code, Some(0), "{err}");
        logs.push((compression, std::fs::read(w.join(&out).join("bouncing-disk/run.mcap")).unwrap()));
    }
    let catalogues: Vec<Catalogue> = logs.iter().map(|(_, b)| catalogue(b)).collect();
    for ((name, b), cat) in logs.iter().zip(&catalogues) {
        let n: usize = cat.iter().map(|(_, f)| f.len()).sum();
        println!(
            "{name}: {} bytes, {} records, {} classes of fields, {n} fields",
            b.len(),
            file_records(b).len(),
            cat.len()
        );
    }
    // The test's own damage is sound: a log whose chunk was rebuilt unchanged (and its CRCs computed again) is
    // still read whole.
    for ((name, b), _) in logs.iter().zip(&catalogues) {
        let recs = file_records(b);
        let chunk = recs.iter().find(|r| r.opcode == op::CHUNK).unwrap();
        let p = chunk_parts(b, chunk).unwrap();
        let records = decompress(&p.compression, &b[p.data], p.uncompressed_size).unwrap();
        let mut rebuilt = replace_chunk(b, chunk, &records);
        let recs = file_records(&rebuilt);
        fix_crcs(&mut rebuilt, &recs);
        let file = w.join(format!("rebuilt-{name}.mcap"));
        std::fs::write(&file, &rebuilt).unwrap();
        let (code, err) = xcheck_bounded(w, &["inspect", file.to_str().unwrap()]);
        assert_eq!(code, Some(0), "{name}: a rebuilt chunk must read as the original: {err}");
    }
    let cases = env_count("XCHECK_FUZZ_LOGS", 120);
    let config = Config { cases, failure_persistence: None, ..Config::default() };
    let mut runner = TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[29; 32]));
    let strategy = (0..logs.len(), any::<bool>(), log_damage());
    let tally = std::cell::RefCell::new(BTreeMap::<(String, bool, i32), usize>::new());
    let n = std::cell::Cell::new(0usize);
    let slowest = std::cell::Cell::new(std::time::Duration::ZERO);
    runner
        .run(&strategy, |(k, crcs, d)| {
            let (name, log) = &logs[k];
            let (bytes, what, must_refuse) = apply(log, &catalogues[k], &d, crcs);
            let file = w.join(format!("damaged-{}.mcap", n.get()));
            n.set(n.get() + 1);
            std::fs::write(&file, &bytes).unwrap();
            let f = file.to_str().unwrap();
            let start = std::time::Instant::now();
            let (code, err) = xcheck_bounded(w, &["inspect", f]);
            slowest.set(slowest.get().max(start.elapsed()));
            let said = format!(
                "{name}, {what}, CRCs {}: exit {code:?}: {}",
                if crcs { "recomputed" } else { "as damaged" },
                err.trim()
            );
            prop_assert!(matches!(code, Some(0) | Some(2)), "{said} ({d:?})");
            if code == Some(2) {
                prop_assert!(err.contains(f), "the error names the file: {said}");
            }
            prop_assert!(
                !must_refuse || code == Some(2),
                "a field set to at least the file's size must be refused: {said}"
            );
            *tally.borrow_mut().entry((what, crcs, code.unwrap())).or_default() += 1;
            std::fs::remove_file(&file).unwrap();
            Ok(())
        })
        .unwrap();
    let tally = tally.into_inner();
    let mut codes = BTreeMap::<i32, usize>::new();
    for ((what, crcs, code), count) in &tally {
        println!("  {what:<45} CRCs {:<10} exit {code}: {count}", if *crcs { "recomputed" } else { "damaged" });
        *codes.entry(*code).or_default() += count;
    }
    println!(
        "{cases} damaged logs through `xcheck inspect` under 4 GiB: exit codes {codes:?}, slowest {:?}",
        slowest.get()
    );
    assert!(codes.get(&2).is_some_and(|n| *n > 0), "the damage reaches refusals");
}
