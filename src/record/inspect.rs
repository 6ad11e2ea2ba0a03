//! `xcheck inspect FILE.mcap`: what a log holds (channels, schemas, message counts, time range, attachments,
//! metadata), after checking that it is whole.
//!
//! Checks: both magic bytes and the footer (a file cut short fails here); the framing of every record, in the
//! file and in every chunk, with every length and offset in it (`framing`: before the `mcap` crate reads
//! anything, since it allocates what a length says and a damaged one aborted the process); the summary section
//! and its CRC, every chunk's CRC while reading every message, the data section's CRC, each attachment's CRC,
//! that the messages read agree with the summary's statistics, and that each channel the messages were read with
//! is the one the summary lists. The report says which CRCs were checked (a CRC stored as 0 means "not computed"
//! in MCAP, and is listed as absent).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use mcap::read::{footer, MessageStream, Options};
use mcap::records::Record;
use mcap::Summary;

use super::RecordError;

const MAGIC_LEN: usize = 8;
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
    /// `CRCs checked, all match: data section 1a2b3c4d, summary section ..., 2 of 2 chunks, 1 of 1 attachments`;
    /// CRCs stored as 0 are MCAP's "not computed" and said so, never counted as a match.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut checked = Vec::new();
        let mut absent = Vec::new();
        for (what, crc) in [("data section", self.data), ("summary section", self.summary)] {
            match crc {
                Some(c) => checked.push(format!("{what} {c:08x}")),
                None => absent.push(what.to_string()),
            }
        }
        for (what, n, missing) in
            [("chunks", self.chunks, self.chunks_absent), ("attachments", self.attachments, self.attachments_absent)]
        {
            if n > 0 {
                checked.push(format!("{n} of {} {what}", n + missing));
            }
            if missing > 0 {
                absent.push(format!("{missing} {}", if missing == 1 { &what[..what.len() - 1] } else { what }));
            }
        }
        match (checked.is_empty(), absent.is_empty()) {
            (true, _) => write!(f, "no CRC checked: the writer computed none (stored as 0: {})", absent.join(", ")),
            (false, true) => write!(f, "CRCs checked, all match: {}", checked.join(", ")),
            (false, false) => write!(
                f,
                "CRCs checked, all match: {}; not computed by the writer (stored as 0): {}",
                checked.join(", "),
                absent.join(", ")
            ),
        }
    }
}

/// Largest file `inspect` reads (it maps the file, and checks every chunk and message of it): 4 GiB.
pub const MAX_INSPECT_BYTES: u64 = 4 << 30;

/// Reads and checks `path`; returns its description, or an error naming the file and what is wrong with it.
pub fn inspect(path: &Path) -> Result<String, RecordError> {
    let invalid = |detail: String| RecordError::Invalid { path: path.to_path_buf(), detail };
    let io = |e| RecordError::Io { path: path.to_path_buf(), doing: "reading", cause: e };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(invalid("not a regular file (a folder, device or FIFO): expected an MCAP file".into()));
    }
    if meta.len() > MAX_INSPECT_BYTES {
        return Err(invalid(format!("{} bytes: inspect reads files up to {MAX_INSPECT_BYTES} bytes", meta.len())));
    }
    // Mapped, not read: the pages are brought in as the check walks the file and can be dropped again, so a
    // large log does not have to fit in memory. (A file truncated by another process while it is mapped raises
    // SIGBUS; a log being inspected is not being written.)
    let file = std::fs::File::open(path).map_err(io)?;
    // SAFETY: the mapping is read-only and private to this call; see above for concurrent truncation.
    let map = unsafe { memmap2::Mmap::map(&file) }.map_err(io)?;
    report(&map).map_err(invalid)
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

thread_local! {
    /// Whether this thread's panics are caught and reported (their default message silenced).
    static QUIET: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f`, catching a panic; the panic hook stays silent for this thread meanwhile (the panic is reported as
/// damage by the caller), and speaks as before for every other thread.
fn quietly<T>(f: impl FnOnce() -> T + std::panic::UnwindSafe) -> std::thread::Result<T> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(std::cell::Cell::get) {
                previous(info);
            }
        }));
    });
    QUIET.with(|q| q.set(true));
    let r = std::panic::catch_unwind(f);
    QUIET.with(|q| q.set(false));
    r
}

/// The description of an MCAP file in memory, after checking it.
pub fn report(buf: &[u8]) -> Result<String, String> {
    // The `mcap` crate's readers can panic on some damaged records (a message index length of u64::MAX, a
    // damaged lz4 frame: "capacity overflow"); such a file is damaged, not a reason to crash.
    let checked = quietly(|| check(buf));
    match checked {
        Ok(r) => r.map(|inventory| inventory.describe()),
        Err(panic) => {
            let why = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "no message".into());
            Err(format!("damaged: the MCAP reader failed on it ({why})"))
        }
    }
}

/// Checks an MCAP file in memory (see the module documentation) and lists what it holds.
fn check(buf: &[u8]) -> Result<Inventory, String> {
    let f = footer(buf).map_err(|e| format!("not a complete MCAP file (cut short or not MCAP): {e}"))?;
    // Every length and offset checked before the reader allocates from one.
    let layout = super::framing::walk(buf).map_err(|d| d.to_string())?;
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
    let data_end = layout.data_end as usize;
    let record = slice(data_end..data_end + DATA_END_RECORD_LEN)?;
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
    // Each channel as its messages were read with (its records in the data section).
    let mut defined = BTreeMap::new();
    for m in MessageStream::new_with_options(buf, Options::ValidateChunkCrcs.into()).map_err(|e| e.to_string())? {
        let m = m.map_err(|e| format!("reading messages: {e}"))?;
        defined.entry(m.channel.id).or_insert_with(|| m.channel.clone());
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
    // What the report lists is the summary's: it must be what the messages were read with.
    for (id, channel) in &defined {
        if summary.channels.get(id).is_some_and(|listed| listed != channel) {
            return Err(format!(
                "channel {id} ({}): the summary's channel or schema record differs from the one its messages were \
                 read with: damaged",
                crate::present::printable(&channel.topic)
            ));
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A panic inside the reader is caught and becomes an error; other threads' panics are not silenced.
    #[test]
    fn a_panicking_reader_is_reported_not_a_crash() {
        let caught = quietly(|| -> usize { panic!("capacity overflow") });
        let why = caught.unwrap_err();
        assert_eq!(why.downcast_ref::<&str>(), Some(&"capacity overflow"));
        assert_eq!(quietly(|| 7).unwrap(), 7);
        assert!(!QUIET.with(std::cell::Cell::get), "the thread speaks again afterwards");
        // Not an MCAP file at all: an error naming what is wrong.
        let e = report(b"not an mcap file").unwrap_err();
        println!("{e}");
        assert!(e.contains("not a complete MCAP file"), "{e}");
    }
}
