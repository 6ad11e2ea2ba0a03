//! `xcheck inspect FILE.mcap`: what a log holds (channels, schemas, message counts, time range, attachments,
//! metadata), after checking that it is whole.
//!
//! Checks: both magic bytes and the footer (a file cut short fails here), the summary section and its CRC,
//! every chunk's CRC while reading every message, the data section's CRC, each attachment's CRC, and that the
//! messages read agree with the summary's statistics. The report says which CRCs were checked (a CRC stored as 0
//! means "not computed" in MCAP, and is listed as absent).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use mcap::read::{footer, MessageStream, Options};
use mcap::records::Record;
use mcap::Summary;

use super::RecordError;

const MAGIC_LEN: usize = 8;
/// Opcode + length + summary start + summary offset start + CRC.
const FOOTER_RECORD_LEN: usize = 1 + 8 + 8 + 8 + 4;
/// Opcode + length + CRC.
const DATA_END_RECORD_LEN: usize = 1 + 8 + 4;

#[derive(Default)]
struct ChannelCount {
    messages: u64,
    first: u64,
    last: u64,
}

/// The CRCs checked, each of which matched (a mismatch is an error, not a report).
#[derive(Default)]
struct Crcs {
    data: Option<u32>,
    summary: Option<u32>,
    chunks: usize,
    chunks_absent: usize,
    attachments: usize,
    attachments_absent: usize,
}

impl std::fmt::Display for Crcs {
    /// `CRCs checked, all match: data section 1a2b3c4d, summary section ..., 2 chunks, 1 attachment`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let section = |crc: Option<u32>| crc.map_or("not stored".to_string(), |c| format!("{c:08x}"));
        write!(
            f,
            "CRCs checked, all match: data section {}, summary section {}, {} of {} chunks, {} of {} attachments",
            section(self.data),
            section(self.summary),
            self.chunks,
            self.chunks + self.chunks_absent,
            self.attachments,
            self.attachments + self.attachments_absent
        )?;
        if self.chunks_absent + self.attachments_absent > 0 {
            write!(f, " (the others store no CRC)")?;
        }
        Ok(())
    }
}

/// Reads and checks `path`; returns its description, or an error naming the file and what is wrong with it.
pub fn inspect(path: &Path) -> Result<String, RecordError> {
    let buf =
        std::fs::read(path).map_err(|e| RecordError::Io { path: path.to_path_buf(), doing: "reading", cause: e })?;
    report(&buf).map_err(|detail| RecordError::Invalid { path: path.to_path_buf(), detail })
}

fn secs(ns: u64) -> String {
    format!("{}.{:09}", ns / 1_000_000_000, ns % 1_000_000_000)
}

/// One channel of a checked log.
struct ChannelRow {
    id: u16,
    topic: String,
    schema: String,
    encoding: String,
    count: Option<ChannelCount>,
}

/// What a checked log holds.
struct Inventory {
    bytes: usize,
    library: String,
    profile: String,
    stats: mcap::records::Statistics,
    chunk_kinds: BTreeMap<String, usize>,
    channels: Vec<ChannelRow>,
    /// `(id, name, encoding, bytes)`.
    schemas: Vec<(u16, String, String, usize)>,
    /// `(name, media type, bytes, log time)`.
    attachments: Vec<(String, String, u64, u64)>,
    crcs: Crcs,
    /// `(name, key-value pairs)`.
    metadata: Vec<(String, BTreeMap<String, String>)>,
}

/// The description of an MCAP file in memory, after checking it.
pub fn report(buf: &[u8]) -> Result<String, String> {
    check(buf).map(|inventory| inventory.describe())
}

/// Checks an MCAP file in memory (see the module documentation) and lists what it holds.
fn check(buf: &[u8]) -> Result<Inventory, String> {
    let f = footer(buf).map_err(|e| format!("not a complete MCAP file (cut short or not MCAP): {e}"))?;
    let (profile, library) = match mcap::read::LinearReader::new(buf).map_err(|e| e.to_string())?.next() {
        Some(Ok(Record::Header(h))) => (h.profile, h.library),
        Some(Err(e)) => return Err(format!("unreadable header: {e}")),
        _ => return Err("no header record at the start".into()),
    };
    let summary = Summary::read(buf)
        .map_err(|e| format!("unreadable summary section: {e}"))?
        .ok_or("no summary section (nothing to list channels from)")?;
    let stats = summary.stats.clone().ok_or("no statistics record in the summary")?;

    // CRCs of the summary and data sections.
    let mut crcs = Crcs::default();
    let end = buf.len() - MAGIC_LEN;
    let summary_start = f.summary_start as usize;
    let slice = |range: std::ops::Range<usize>| buf.get(range).ok_or("the footer points outside the file");
    if f.summary_crc != 0 {
        let crc = crc32fast::hash(slice(summary_start..end - 4)?);
        if crc != f.summary_crc {
            return Err(format!("summary section CRC mismatch: stored {:08x}, computed {crc:08x}", f.summary_crc));
        }
        crcs.summary = Some(crc);
    }
    let data_end = if summary_start > 0 { summary_start } else { end - FOOTER_RECORD_LEN }
        .checked_sub(DATA_END_RECORD_LEN)
        .ok_or("no room for a data end record")?;
    let record = slice(data_end..data_end + DATA_END_RECORD_LEN)?;
    if record[0] != mcap::records::op::DATA_END {
        return Err("no data end record before the summary".into());
    }
    let stored = u32::from_le_bytes(record[9..13].try_into().expect("4 bytes"));
    if stored != 0 {
        let crc = crc32fast::hash(&buf[..data_end]);
        if crc != stored {
            return Err(format!("data section CRC mismatch: stored {stored:08x}, computed {crc:08x}"));
        }
        crcs.data = Some(crc);
    }
    let mut chunk_kinds: BTreeMap<String, usize> = BTreeMap::new();
    for c in &summary.chunk_indexes {
        // Opcode, record length, start and end time, uncompressed size; then the uncompressed data's CRC.
        let at = c.chunk_start_offset as usize + 1 + 8 + 8 + 8 + 8;
        let stored = slice(at..at + 4)?;
        match u32::from_le_bytes(stored.try_into().expect("4 bytes")) {
            0 => crcs.chunks_absent += 1,
            _ => crcs.chunks += 1,
        }
        *chunk_kinds
            .entry(if c.compression.is_empty() { "none".into() } else { c.compression.clone() })
            .or_default() += 1;
    }

    // Every message, chunk CRCs checked.
    let mut counts: BTreeMap<u16, ChannelCount> = BTreeMap::new();
    let mut total = 0u64;
    for m in MessageStream::new_with_options(buf, Options::ValidateChunkCrcs.into()).map_err(|e| e.to_string())? {
        let m = m.map_err(|e| format!("reading messages: {e}"))?;
        let c = counts.entry(m.channel.id).or_insert(ChannelCount { messages: 0, first: u64::MAX, last: 0 });
        c.messages += 1;
        c.first = c.first.min(m.log_time);
        c.last = c.last.max(m.log_time);
        total += 1;
    }
    if total != stats.message_count {
        return Err(format!("{total} messages read, but the statistics record says {}", stats.message_count));
    }
    for (id, n) in &stats.channel_message_counts {
        let read = counts.get(id).map_or(0, |c| c.messages);
        if read != *n {
            return Err(format!("channel {id}: {read} messages read, but the statistics record says {n}"));
        }
    }
    let channels: BTreeMap<u16, _> = summary.channels.iter().map(|(k, v)| (*k, v)).collect();
    let channels = channels
        .into_iter()
        .map(|(id, ch)| ChannelRow {
            id,
            topic: ch.topic.clone(),
            schema: ch.schema.as_ref().map_or("(none)".to_string(), |s| s.name.clone()),
            encoding: ch.message_encoding.clone(),
            count: counts.remove(&id),
        })
        .collect();
    let schemas: BTreeMap<u16, _> = summary.schemas.iter().map(|(k, v)| (*k, v)).collect();
    let schemas = schemas.into_iter().map(|(id, s)| (id, s.name.clone(), s.encoding.clone(), s.data.len())).collect();

    let mut attachments = Vec::new();
    for a in &summary.attachment_indexes {
        let (start, len) = (a.offset as usize, a.length as usize);
        let rec = buf
            .get(start..start.saturating_add(len))
            .filter(|r| r.len() >= 13)
            .ok_or_else(|| format!("attachment '{}' lies outside the file", a.name))?;
        let stored = u32::from_le_bytes(rec[len - 4..].try_into().expect("4 bytes"));
        let crc = crc32fast::hash(&rec[9..len - 4]);
        if stored != 0 && stored != crc {
            return Err(format!("attachment '{}': CRC mismatch: stored {stored:08x}, computed {crc:08x}", a.name));
        }
        match stored {
            0 => crcs.attachments_absent += 1,
            _ => crcs.attachments += 1,
        }
        attachments.push((a.name.clone(), a.media_type.clone(), a.data_size, a.log_time));
    }
    let mut metadata = Vec::new();
    for index in &summary.metadata_indexes {
        let m = mcap::read::metadata(buf, index).map_err(|e| format!("metadata '{}': {e}", index.name))?;
        metadata.push((m.name, m.metadata));
    }
    Ok(Inventory {
        bytes: buf.len(),
        library,
        profile,
        stats,
        chunk_kinds,
        channels,
        schemas,
        attachments,
        crcs,
        metadata,
    })
}

impl Inventory {
    /// The inventory as text for the terminal (names from the file shown escaped).
    fn describe(&self) -> String {
        let p = crate::present::printable;
        let (stats, w) = (&self.stats, &mut String::new());
        let _ = writeln!(w, "{} bytes, library {:?}, profile {:?}", self.bytes, self.library, self.profile);
        let _ = writeln!(
            w,
            "time {} s .. {} s (log time), {} messages, {} channels, {} schemas, {} chunks, {} attachments, {} metadata",
            secs(stats.message_start_time),
            secs(stats.message_end_time),
            stats.message_count,
            stats.channel_count,
            stats.schema_count,
            stats.chunk_count,
            stats.attachment_count,
            stats.metadata_count
        );
        let kinds: Vec<String> = self.chunk_kinds.iter().map(|(k, n)| format!("{n} {}", p(k))).collect();
        let _ = writeln!(w, "chunks: {}", if kinds.is_empty() { "none".into() } else { kinds.join(", ") });
        let _ = writeln!(w, "\nchannels:");
        let _ = writeln!(
            w,
            "  {:>3}  {:<28} {:<26} {:<5} {:>8}  {:>12}  {:>12}",
            "id", "topic", "schema", "enc", "messages", "first (s)", "last (s)"
        );
        for ch in &self.channels {
            let c = ch.count.as_ref();
            let (first, last) = c.map_or(("-".into(), "-".into()), |c| (secs(c.first), secs(c.last)));
            let _ = writeln!(
                w,
                "  {:>3}  {:<28} {:<26} {:<5} {:>8}  {:>12}  {:>12}",
                ch.id,
                p(&ch.topic),
                p(&ch.schema),
                p(&ch.encoding),
                c.map_or(0, |c| c.messages),
                first,
                last
            );
        }
        let _ = writeln!(w, "\nschemas:");
        for (id, name, encoding, bytes) in &self.schemas {
            let _ = writeln!(w, "  {:>3}  {:<26} {:<11} {:>6} bytes", id, p(name), p(encoding), bytes);
        }
        if !self.attachments.is_empty() {
            let _ = writeln!(w, "\nattachments:");
        }
        for (name, media, bytes, t) in &self.attachments {
            let _ = writeln!(w, "  {}  {}  {} bytes  log time {} s", p(name), p(media), bytes, secs(*t));
        }
        let _ = writeln!(w, "\n{}", self.crcs);
        for (name, pairs) in &self.metadata {
            let _ = writeln!(w, "\nmetadata {}:", p(name));
            for (k, v) in pairs {
                let _ = writeln!(w, "  {} = {}", p(k), p(v));
            }
        }
        std::mem::take(w)
    }
}
