//! The MCAP framing read back, before the `mcap` crate reads a log ([`super::inspect()`]): every record from the
//! magic to the footer, and every record inside each chunk, with every length in it (the record's own, each
//! string, map, array and data field, a chunk's compressed and uncompressed size) checked against what holds it;
//! then every offset of the footer and of the summary's indexes checked to point at a well-formed record of the
//! kind it names.
//!
//! Why first: the crate allocates what a length field says before it finds out whether the bytes are there (a
//! string's bytes: up to 4 GiB; a record inside a compressed chunk: any u64). A damaged log made `inspect` abort
//! ("memory allocation of 4600427019373577572 bytes failed"), which no panic handler can catch. After this walk,
//! every length the crate reads is one that fits in its record, and its record in the file.
//!
//! A chunk is decompressed to at most the size its header states, which is at most [`MAX_CHUNK_BYTES`] (see
//! `inflate`); the chunks together may claim at most [`MAX_INFLATION`] times the file's size, so that a small
//! file of decompression bombs cannot keep the check busy for minutes. Memory is one chunk at a time; nothing
//! else grows with the file.
//!
//! Damage is reported with its byte offset in the file (or in a chunk's uncompressed records, with the chunk's
//! offset) and what was wrong, the field named as the MCAP specification names it (<https://mcap.dev/spec>).

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fmt;
use std::io::Read;

use mcap::records::op;
use mcap::MAGIC;

use crate::present::printable;

/// Largest uncompressed chunk `inspect` decompresses: a chunk claiming more is damage, not a log of this program
/// (whose chunks are a few MB).
pub const MAX_CHUNK_BYTES: u64 = 1 << 30;

/// The chunks of a log may claim at most this many times the file's size uncompressed, in all. This program's
/// logs are 2.3-3.5 times smaller than their records (docs/foxglove.md).
pub const MAX_INFLATION: u64 = 256;

/// Opcode and record length, in front of every record.
const RECORD_HEAD: u64 = 1 + 8;
/// The footer's fields: summary start, summary offset start, summary CRC.
const FOOTER_BODY: u64 = 8 + 8 + 4;

/// Where something is in a log: a byte of the file, or a byte of the uncompressed records of the chunk at a
/// byte of the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Place {
    File(u64),
    Chunk { chunk: u64, at: u64 },
}

impl Place {
    fn plus(self, n: u64) -> Place {
        match self {
            Place::File(at) => Place::File(at + n),
            Place::Chunk { chunk, at } => Place::Chunk { chunk, at: at + n },
        }
    }
}

/// What is wrong with a log, and where.
#[derive(Debug)]
pub struct Damage {
    place: Place,
    what: String,
}

impl fmt::Display for Damage {
    /// `damaged at byte 1234: ...`, or `damaged at byte 56 of the uncompressed records of the chunk at byte
    /// 1234: ...`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.place {
            Place::File(at) => write!(f, "damaged at byte {at}: {}", self.what),
            Place::Chunk { chunk, at } => {
                write!(
                    f,
                    "damaged at byte {at} of the uncompressed records of the chunk at byte {chunk}: {}",
                    self.what
                )
            }
        }
    }
}

fn damage<T>(place: Place, what: impl Into<String>) -> Result<T, Damage> {
    Err(Damage { place, what: what.into() })
}

/// The record kind an opcode names, as the specification names it.
fn kind(opcode: u8) -> String {
    match opcode {
        op::HEADER => "header",
        op::FOOTER => "footer",
        op::SCHEMA => "schema",
        op::CHANNEL => "channel",
        op::MESSAGE => "message",
        op::CHUNK => "chunk",
        op::MESSAGE_INDEX => "message index",
        op::CHUNK_INDEX => "chunk index",
        op::ATTACHMENT => "attachment",
        op::ATTACHMENT_INDEX => "attachment index",
        op::STATISTICS => "statistics",
        op::METADATA => "metadata",
        op::METADATA_INDEX => "metadata index",
        op::SUMMARY_OFFSET => "summary offset",
        op::DATA_END => "data end",
        other => return format!("unknown (opcode 0x{other:02x})"),
    }
    .into()
}

/// The fields of one record's body, read in order, each checked to lie inside it.
struct Fields<'a> {
    bytes: &'a [u8],
    pos: usize,
    /// Where `bytes[0]` is.
    start: Place,
    /// The record's kind, for the messages.
    kind: String,
}

impl<'a> Fields<'a> {
    fn new(bytes: &'a [u8], start: Place, kind: String) -> Self {
        Fields { bytes, pos: 0, start, kind }
    }

    fn place(&self) -> Place {
        self.start.plus(self.pos as u64)
    }

    fn remaining(&self) -> u64 {
        (self.bytes.len() - self.pos) as u64
    }

    /// The next `n` bytes, which field `field` says it holds.
    fn take(&mut self, field: &str, n: u64) -> Result<&'a [u8], Damage> {
        if n > self.remaining() {
            return damage(
                self.place(),
                format!(
                    "the {} record's `{field}` needs {n} bytes, but only {} remain in the record",
                    self.kind,
                    self.remaining()
                ),
            );
        }
        let bytes = &self.bytes[self.pos..self.pos + n as usize];
        self.pos += n as usize;
        Ok(bytes)
    }

    fn u8(&mut self, field: &str) -> Result<u8, Damage> {
        Ok(self.take(field, 1)?[0])
    }

    fn u16(&mut self, field: &str) -> Result<u16, Damage> {
        Ok(u16::from_le_bytes(self.take(field, 2)?.try_into().expect("2 bytes")))
    }

    fn u32(&mut self, field: &str) -> Result<u32, Damage> {
        Ok(u32::from_le_bytes(self.take(field, 4)?.try_into().expect("4 bytes")))
    }

    fn u64(&mut self, field: &str) -> Result<u64, Damage> {
        Ok(u64::from_le_bytes(self.take(field, 8)?.try_into().expect("8 bytes")))
    }

    /// Bytes of a length the record states in front of them (`wide`: a u64 length, else a u32), checked
    /// against what remains of the record before they are taken.
    fn sized(&mut self, field: &str, wide: bool) -> Result<(Place, &'a [u8]), Damage> {
        let at = self.place();
        let n = if wide { self.u64(field)? } else { u64::from(self.u32(field)?) };
        if n > self.remaining() {
            return damage(
                at,
                format!(
                    "the {} record's `{field}` claims {n} bytes, but only {} remain in the record",
                    self.kind,
                    self.remaining()
                ),
            );
        }
        let start = self.place();
        Ok((start, self.take(field, n)?))
    }

    /// A `String`: u32 length, then UTF-8.
    fn string(&mut self, field: &str) -> Result<&'a str, Damage> {
        let (at, bytes) = self.sized(field, false)?;
        std::str::from_utf8(bytes).or_else(|e| {
            damage(at.plus(e.valid_up_to() as u64), format!("the {} record's `{field}` is not UTF-8", self.kind))
        })
    }

    /// A `Map<string, string>`: u32 byte length, then keys and values, each a `String` inside those bytes.
    fn string_map(&mut self, field: &str) -> Result<(), Damage> {
        let (at, bytes) = self.sized(field, false)?;
        let mut inner = Fields::new(bytes, at, self.kind.clone());
        while inner.remaining() > 0 {
            inner.string(&format!("{field}` key `"))?;
            inner.string(&format!("{field}` value `"))?;
        }
        Ok(())
    }

    /// An array or integer map of entries `width` bytes wide: u32 byte length, a whole number of entries.
    fn entries(&mut self, field: &str, width: usize) -> Result<(Place, &'a [u8]), Damage> {
        let (at, bytes) = self.sized(field, false)?;
        if bytes.len() % width != 0 {
            return damage(
                at,
                format!(
                    "the {} record's `{field}` holds {} bytes, not a whole number of its {width}-byte entries",
                    self.kind,
                    bytes.len()
                ),
            );
        }
        Ok((at, bytes))
    }
}

/// A chunk record's header, as read.
struct ChunkHeader<'a> {
    uncompressed_size: u64,
    uncompressed_crc: u32,
    compression: &'a str,
    compressed_size: u64,
    /// Where the compressed data starts, and the data.
    data: (Place, &'a [u8]),
}

/// A record's fields checked (see the module documentation); a chunk's header returned, its records not read.
fn check_fields<'a>(opcode: u8, f: &mut Fields<'a>) -> Result<Option<ChunkHeader<'a>>, Damage> {
    let mut chunk = None;
    match opcode {
        op::HEADER => {
            f.string("profile")?;
            f.string("library")?;
        }
        op::FOOTER => {
            f.u64("summary_start")?;
            f.u64("summary_offset_start")?;
            f.u32("summary_crc")?;
        }
        op::SCHEMA => {
            f.u16("id")?;
            f.string("name")?;
            f.string("encoding")?;
            f.sized("data", false)?;
        }
        op::CHANNEL => {
            f.u16("id")?;
            f.u16("schema_id")?;
            f.string("topic")?;
            f.string("message_encoding")?;
            f.string_map("metadata")?;
        }
        op::MESSAGE => {
            f.u16("channel_id")?;
            f.u32("sequence")?;
            f.u64("log_time")?;
            f.u64("publish_time")?;
        }
        op::CHUNK => {
            f.u64("message_start_time")?;
            f.u64("message_end_time")?;
            let uncompressed_size = f.u64("uncompressed_size")?;
            let uncompressed_crc = f.u32("uncompressed_crc")?;
            let compression = f.string("compression")?;
            let data = f.sized("compressed_size", true)?;
            let compressed_size = data.1.len() as u64;
            chunk = Some(ChunkHeader { uncompressed_size, uncompressed_crc, compression, compressed_size, data });
        }
        op::MESSAGE_INDEX => {
            f.u16("channel_id")?;
            f.entries("records", 16)?;
        }
        op::CHUNK_INDEX => {
            for field in ["message_start_time", "message_end_time", "chunk_start_offset", "chunk_length"] {
                f.u64(field)?;
            }
            f.entries("message_index_offsets", 2 + 8)?;
            f.u64("message_index_length")?;
            f.string("compression")?;
            f.u64("compressed_size")?;
            f.u64("uncompressed_size")?;
        }
        op::ATTACHMENT => {
            f.u64("log_time")?;
            f.u64("create_time")?;
            f.string("name")?;
            f.string("media_type")?;
            f.sized("data", true)?;
            f.u32("crc")?;
        }
        op::ATTACHMENT_INDEX => {
            for field in ["offset", "length", "log_time", "create_time", "data_size"] {
                f.u64(field)?;
            }
            f.string("name")?;
            f.string("media_type")?;
        }
        op::STATISTICS => {
            f.u64("message_count")?;
            f.u16("schema_count")?;
            for field in ["channel_count", "attachment_count", "metadata_count", "chunk_count"] {
                f.u32(field)?;
            }
            f.u64("message_start_time")?;
            f.u64("message_end_time")?;
            f.entries("channel_message_counts", 2 + 8)?;
        }
        op::METADATA => {
            f.string("name")?;
            f.string_map("metadata")?;
        }
        op::METADATA_INDEX => {
            f.u64("offset")?;
            f.u64("length")?;
            f.string("name")?;
        }
        op::SUMMARY_OFFSET => {
            f.u8("group_opcode")?;
            f.u64("group_start")?;
            f.u64("group_length")?;
        }
        op::DATA_END => {
            f.u32("data_section_crc")?;
        }
        // Unknown records are skipped, as the specification asks of readers.
        _ => return Ok(None),
    }
    // Version 0 of the format has no fields after these: bytes left over are what a length cut short leaves
    // (a name read shorter than it was written, the rest taken for a field to come).
    if f.remaining() > 0 && opcode != op::MESSAGE {
        return damage(f.place(), format!("{} bytes after the last field of the {} record", f.remaining(), f.kind));
    }
    Ok(chunk)
}

/// One record of a sequence (the file's, or a chunk's): its opcode and body, checked to fit in what is left.
fn next_record<'a>(bytes: &'a [u8], pos: usize, start: Place, holder: &str) -> Result<(u8, &'a [u8]), Damage> {
    let at = start.plus(pos as u64);
    let left = (bytes.len() - pos) as u64;
    if left < RECORD_HEAD {
        return damage(at, format!("a record cut short: its opcode and length need 9 bytes, {left} remain {holder}"));
    }
    let opcode = bytes[pos];
    let length = u64::from_le_bytes(bytes[pos + 1..pos + 9].try_into().expect("8 bytes"));
    if length > left - RECORD_HEAD {
        return damage(
            at,
            format!(
                "the {} record claims {length} bytes, but only {} remain {holder}",
                kind(opcode),
                left - RECORD_HEAD
            ),
        );
    }
    Ok((opcode, &bytes[pos + 9..pos + 9 + length as usize]))
}

/// What the walk found that the rest of `inspect` uses.
#[derive(Debug)]
pub struct Layout {
    /// Offset of the data end record (the data section's CRC covers every byte before it).
    pub data_end: u64,
}

/// Which part of the file a record is in.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Section {
    Data,
    Summary,
    /// From the first summary offset record on: only summary offsets, then the footer.
    Offsets,
}

/// Whether a record of kind `opcode` may stand in `section`; unknown kinds may stand anywhere, as the
/// specification lets writers add them.
fn belongs(section: Section, opcode: u8) -> bool {
    let known = (op::HEADER..=op::DATA_END).contains(&opcode);
    match section {
        Section::Data => true,
        Section::Summary => {
            !known
                || [op::SCHEMA, op::CHANNEL, op::STATISTICS, op::CHUNK_INDEX, op::ATTACHMENT_INDEX, op::METADATA_INDEX]
                    .contains(&opcode)
        }
        Section::Offsets => !known || opcode == op::SUMMARY_OFFSET,
    }
}

/// Walks and checks `buf`, a whole MCAP file (see the module documentation).
pub fn walk(buf: &[u8]) -> Result<Layout, Damage> {
    let magic = MAGIC.len();
    if buf.len() < 2 * magic || !buf.starts_with(MAGIC) || !buf.ends_with(MAGIC) {
        return damage(Place::File(0), "no MCAP magic bytes at both ends");
    }
    let records = &buf[..buf.len() - magic];
    let mut walk = Walk { buf, budget: MAX_INFLATION.saturating_mul(buf.len() as u64), ..Walk::default() };
    let mut pos = magic;
    let mut section = Section::Data;
    let mut footer = None;
    while pos < records.len() {
        let at = pos as u64;
        let (opcode, body) = next_record(records, pos, Place::File(0), "before the end magic")?;
        pos += RECORD_HEAD as usize + body.len();
        if at == magic as u64 && opcode != op::HEADER {
            return damage(Place::File(at), format!("the first record is a {} record, not a header", kind(opcode)));
        }
        if footer.is_some() {
            return damage(Place::File(at), format!("a {} record after the footer", kind(opcode)));
        }
        let chunk = check_fields(opcode, &mut Fields::new(body, Place::File(at + RECORD_HEAD), kind(opcode)))?;
        if opcode == op::SUMMARY_OFFSET && section == Section::Summary {
            section = Section::Offsets;
            walk.summary_offset_start = Some(at);
        }
        match opcode {
            op::FOOTER => footer = Some((at, body)),
            op::DATA_END if section == Section::Data => {
                walk.data_end = Some(at);
                walk.after_data_end = Some(pos as u64);
                section = Section::Summary;
            }
            _ if !belongs(section, opcode) => {
                let what = if section == Section::Offsets { "summary offsets" } else { "summary records" };
                return damage(
                    Place::File(at),
                    format!("a {} record after the data end record, where only {what} belong", kind(opcode)),
                );
            }
            // Indexes point into the data section, whose end the summary knows.
            op::CHUNK_INDEX | op::ATTACHMENT_INDEX | op::METADATA_INDEX | op::SUMMARY_OFFSET
                if section != Section::Data =>
            {
                walk.index(opcode, at, body)?;
            }
            _ => {}
        }
        if let Some(c) = chunk {
            // One chunk's records in memory at a time.
            walk.last_chunk = None;
            walk.last_chunk = Some(walk.chunk(at, c)?);
        }
        if opcode == op::MESSAGE_INDEX && section == Section::Data {
            walk.message_index(at, body)?;
        }
    }
    let Some((at, body)) = footer else {
        return damage(Place::File(records.len() as u64), "no footer record before the end magic");
    };
    if body.len() as u64 != FOOTER_BODY {
        return damage(Place::File(at), format!("the footer record holds {} bytes, not {FOOTER_BODY}", body.len()));
    }
    let (Some(data_end), Some(after_data_end)) = (walk.data_end, walk.after_data_end) else {
        return damage(Place::File(at), "no data end record before the footer");
    };
    let field = |k: usize| u64::from_le_bytes(body[k..k + 8].try_into().expect("8 bytes"));
    // The summary starts right after the data end record (0: the reader takes it to have none), its offsets
    // where the first summary offset record is (0: there is none).
    let offsets_start = walk.summary_offset_start.unwrap_or(at);
    for (name, stated, expected, none) in [
        ("summary_start", field(0), after_data_end, true),
        ("summary_offset_start", field(8), offsets_start, walk.summary_offset_start.is_none()),
    ] {
        if stated != expected && !(stated == 0 && none) {
            return damage(
                Place::File(at),
                format!("the footer's `{name}` is {stated}, but that part of the file starts at byte {expected}"),
            );
        }
    }
    walk.summary_end = offsets_start;
    walk.check_offsets()?;
    Ok(Layout { data_end })
}

/// A chunk as walked: where it is, its uncompressed records, and how many messages of each channel they hold.
#[derive(Debug)]
struct Chunk<'a> {
    at: u64,
    records: Cow<'a, [u8]>,
    messages: BTreeMap<u16, u64>,
}

/// The state of a walk over one file.
#[derive(Default)]
struct Walk<'a> {
    buf: &'a [u8],
    /// Uncompressed bytes the chunks may still claim.
    budget: u64,
    data_end: Option<u64>,
    /// The first byte after the data end record: where the summary starts.
    after_data_end: Option<u64>,
    summary_offset_start: Option<u64>,
    /// Where the summary's records (before its offsets) end.
    summary_end: u64,
    /// The latest chunk, which the message indexes after it index.
    last_chunk: Option<Chunk<'a>>,
    /// Summary offset records, checked once the summary's extent is known: `(at, opcode, start, length)`.
    offsets: Vec<(u64, u8, u64, u64)>,
}

impl<'a> Walk<'a> {
    /// A chunk's sizes and records (decompressed, bounded), and its CRC.
    fn chunk(&mut self, at: u64, c: ChunkHeader<'a>) -> Result<Chunk<'a>, Damage> {
        let place = Place::File(at);
        let claims = c.uncompressed_size;
        if claims > MAX_CHUNK_BYTES {
            return damage(
                place,
                format!(
                    "the chunk claims {claims} uncompressed bytes, more than the {MAX_CHUNK_BYTES} inspect \
                     decompresses"
                ),
            );
        }
        if claims > self.budget {
            return damage(
                place,
                format!(
                    "the chunks claim more than {} uncompressed bytes in all, {MAX_INFLATION} times the file's size: \
                     a decompression bomb or a damaged size",
                    MAX_INFLATION.saturating_mul(self.buf.len() as u64)
                ),
            );
        }
        self.budget -= claims;
        let (data_at, data) = c.data;
        let records: Cow<'a, [u8]> = match c.compression {
            "" => {
                if claims != c.compressed_size {
                    return damage(
                        place,
                        format!(
                            "an uncompressed chunk of {} bytes whose `uncompressed_size` says {claims}",
                            c.compressed_size
                        ),
                    );
                }
                Cow::Borrowed(data)
            }
            "zstd" | "lz4" => {
                let inflated = inflate(c.compression, data, claims as usize).or_else(|e| {
                    let what = format!(
                        "the chunk's {} data does not decompress within its `uncompressed_size` of {claims} bytes: {e}",
                        c.compression
                    );
                    damage(data_at, what)
                })?;
                if inflated.len() as u64 != claims {
                    return damage(
                        data_at,
                        format!(
                            "the chunk's {} data decompresses to {} bytes, but the chunk's `uncompressed_size` \
                             says {claims}",
                            c.compression,
                            inflated.len()
                        ),
                    );
                }
                Cow::Owned(inflated)
            }
            other => {
                return damage(
                    place,
                    format!(
                        "chunk compression {:?}: not one inspect reads (\"\", \"lz4\" or \"zstd\")",
                        printable(other)
                    ),
                )
            }
        };
        if c.uncompressed_crc != 0 {
            let computed = crc32fast::hash(&records);
            if computed != c.uncompressed_crc {
                return damage(
                    place,
                    format!(
                        "the chunk's CRC does not match its records: stored {:08x}, computed {computed:08x}",
                        c.uncompressed_crc
                    ),
                );
            }
        }
        let start = Place::Chunk { chunk: at, at: 0 };
        let mut pos = 0;
        let mut messages = BTreeMap::new();
        while pos < records.len() {
            let (opcode, body) = next_record(&records, pos, start, "in the chunk")?;
            let here = start.plus(pos as u64);
            if (op::HEADER..=op::DATA_END).contains(&opcode)
                && ![op::SCHEMA, op::CHANNEL, op::MESSAGE].contains(&opcode)
            {
                return damage(
                    here,
                    format!(
                        "a {} record inside a chunk, where only schemas, channels and messages belong",
                        kind(opcode)
                    ),
                );
            }
            check_fields(opcode, &mut Fields::new(body, here.plus(RECORD_HEAD), kind(opcode)))?;
            if opcode == op::MESSAGE {
                *messages.entry(u16::from_le_bytes([body[0], body[1]])).or_insert(0) += 1;
            }
            pos += RECORD_HEAD as usize + body.len();
        }
        Ok(Chunk { at, records, messages })
    }

    /// A message index record: one entry for each message of its channel in the chunk before it, each pointing
    /// at one, at its log time.
    fn message_index(&self, at: u64, body: &[u8]) -> Result<(), Damage> {
        let here = Place::File(at);
        let Some(Chunk { at: chunk, records, messages }) = &self.last_chunk else {
            return damage(here, "a message index record with no chunk before it");
        };
        let channel = &body[..2];
        let id = u16::from_le_bytes([channel[0], channel[1]]);
        let entries = &body[6..6 + u32::from_le_bytes(body[2..6].try_into().expect("4 bytes")) as usize];
        let (listed, held) = (entries.len() / 16, messages.get(&id).copied().unwrap_or(0));
        if listed as u64 != held {
            return damage(
                here,
                format!(
                    "the message index of channel {id} lists {listed} messages, but the chunk at byte {chunk} holds \
                     {held} of that channel"
                ),
            );
        }
        for (k, entry) in entries.chunks_exact(16).enumerate() {
            let log_time = &entry[..8];
            let offset = u64::from_le_bytes(entry[8..].try_into().expect("8 bytes"));
            let message = usize::try_from(offset)
                .ok()
                .filter(|o| *o < records.len())
                .and_then(|o| next_record(records, o, Place::File(0), "").ok())
                .filter(|(opcode, body)| *opcode == op::MESSAGE && body.len() >= 2 + 4 + 8);
            let fits = message.is_some_and(|(_, m)| &m[..2] == channel && &m[6..14] == log_time);
            if !fits {
                return damage(
                    here,
                    format!(
                        "entry {k} of the message index of channel {} points at byte {offset} of the chunk at byte \
                         {chunk}, where no message of that channel at that log time starts",
                        id
                    ),
                );
            }
        }
        Ok(())
    }

    /// The record at `offset` in the data section: checked to be a whole record of kind `opcode` of `length`
    /// bytes (opcode and length included; any length when `None`) with well-formed fields; its body returned.
    fn target(&self, offset: u64, opcode: u8, length: Option<u64>, from: (Place, String)) -> Result<&'a [u8], Damage> {
        let (place, field) = from;
        let data_end = self.data_end.unwrap_or(0);
        let refuse = |why: String| Damage { place, what: format!("{field} ({offset}) {why}") };
        if offset < MAGIC.len() as u64 || offset >= data_end {
            return Err(refuse(format!("lies outside the data section (bytes {} to {data_end})", MAGIC.len())));
        }
        let data = &self.buf[..data_end as usize];
        let (found, body) = next_record(data, offset as usize, Place::File(0), "in the data section")
            .map_err(|d| refuse(format!("does not point at a whole record ({})", d.what)))?;
        if found != opcode {
            return Err(refuse(format!("points at a {} record, not a {} record", kind(found), kind(opcode))));
        }
        let total = RECORD_HEAD + body.len() as u64;
        if let Some(length) = length.filter(|l| *l != total) {
            return Err(refuse(format!(
                "points at a {} record of {total} bytes, but the index says {length}",
                kind(opcode)
            )));
        }
        check_fields(found, &mut Fields::new(body, Place::File(offset + RECORD_HEAD), kind(found)))
            .map_err(|d| refuse(format!("points at a damaged {} record ({})", kind(found), d.what)))?;
        Ok(body)
    }

    /// An index record of the summary: the records it points at checked to be there.
    fn index(&mut self, opcode: u8, at: u64, body: &[u8]) -> Result<(), Damage> {
        let mut f = Fields::new(body, Place::File(at + RECORD_HEAD), kind(opcode));
        let here = Place::File(at);
        let from = |field: &str| (here, format!("the {} record's `{field}`", kind(opcode)));
        match opcode {
            op::CHUNK_INDEX => {
                for field in ["message_start_time", "message_end_time"] {
                    f.u64(field)?;
                }
                let (offset, length) = (f.u64("chunk_start_offset")?, f.u64("chunk_length")?);
                let chunk = self.target(offset, op::CHUNK, Some(length), from("chunk_start_offset"))?;
                let (_, offsets) = f.entries("message_index_offsets", 10)?;
                for entry in offsets.chunks_exact(10) {
                    let channel = u16::from_le_bytes(entry[..2].try_into().expect("2 bytes"));
                    let offset = u64::from_le_bytes(entry[2..].try_into().expect("8 bytes"));
                    let index = self.target(offset, op::MESSAGE_INDEX, None, from("message_index_offsets"))?;
                    if index[..2] != channel.to_le_bytes() {
                        return damage(
                            here,
                            format!(
                                "the chunk index's message index for channel {channel}, at byte {offset}, is \
                                 another channel's"
                            ),
                        );
                    }
                }
                let index_length = f.u64("message_index_length")?;
                let indexes = self.message_indexes_after(offset + length);
                if index_length != indexes {
                    return damage(
                        here,
                        format!(
                            "the chunk index's `message_index_length` is {index_length}, but the message index \
                             records after the chunk at byte {offset} take {indexes} bytes"
                        ),
                    );
                }
                // The chunk's own header, as the walk read it (its sizes were checked there).
                let mut c = Fields::new(chunk, Place::File(offset + RECORD_HEAD), kind(op::CHUNK));
                let header = check_fields(op::CHUNK, &mut c)?.expect("a chunk record");
                let compression = f.string("compression")?;
                let (compressed, uncompressed) = (f.u64("compressed_size")?, f.u64("uncompressed_size")?);
                for (field, index, record) in [
                    ("compressed_size", compressed, header.compressed_size),
                    ("uncompressed_size", uncompressed, header.uncompressed_size),
                ] {
                    if index != record {
                        return damage(
                            here,
                            format!(
                                "the chunk index's `{field}` is {index}, but the chunk at byte {offset} says {record}"
                            ),
                        );
                    }
                }
                if compression != header.compression {
                    return damage(
                        here,
                        format!(
                            "the chunk index's `compression` is {:?}, but the chunk at byte {offset} says {:?}",
                            printable(compression),
                            printable(header.compression)
                        ),
                    );
                }
            }
            op::ATTACHMENT_INDEX => {
                let (offset, length) = (f.u64("offset")?, f.u64("length")?);
                let record = self.target(offset, op::ATTACHMENT, Some(length), from("offset"))?;
                f.u64("log_time")?;
                f.u64("create_time")?;
                let data_size = f.u64("data_size")?;
                let mut a = Fields::new(record, Place::File(offset + RECORD_HEAD), kind(op::ATTACHMENT));
                a.u64("log_time")?;
                a.u64("create_time")?;
                let names = [("name", a.string("name")?, f.string("name")?)];
                let media = [("media_type", a.string("media_type")?, f.string("media_type")?)];
                let data = a.sized("data", true)?.1.len() as u64;
                if data != data_size {
                    return damage(
                        here,
                        format!(
                            "the attachment index's `data_size` is {data_size}, but the attachment at byte {offset} \
                             holds {data}"
                        ),
                    );
                }
                same_names(here, "attachment", offset, names.into_iter().chain(media))?;
            }
            op::METADATA_INDEX => {
                let (offset, length) = (f.u64("offset")?, f.u64("length")?);
                let record = self.target(offset, op::METADATA, Some(length), from("offset"))?;
                let mut m = Fields::new(record, Place::File(offset + RECORD_HEAD), kind(op::METADATA));
                same_names(here, "metadata", offset, [("name", m.string("name")?, f.string("name")?)].into_iter())?;
            }
            _ => {
                let group = f.u8("group_opcode")?;
                let (start, length) = (f.u64("group_start")?, f.u64("group_length")?);
                self.offsets.push((at, group, start, length));
            }
        }
        Ok(())
    }

    /// The bytes the message index records right after `end` (a chunk's end) take.
    fn message_indexes_after(&self, end: u64) -> u64 {
        let data = &self.buf[..self.data_end.unwrap_or(0) as usize];
        let mut pos = end;
        while let Ok((op::MESSAGE_INDEX, body)) = next_record(data, pos as usize, Place::File(0), "") {
            pos += RECORD_HEAD + body.len() as u64;
        }
        pos - end
    }

    /// Each summary offset's group: inside the summary, from a record of its kind to the end of a record.
    fn check_offsets(&self) -> Result<(), Damage> {
        let (start, end) = (self.after_data_end.unwrap_or(0), self.summary_end);
        for &(at, group, group_start, length) in &self.offsets {
            let here = Place::File(at);
            let group_end = group_start.checked_add(length).filter(|e| group_start >= start && *e <= end);
            let Some(group_end) = group_end else {
                return damage(
                    here,
                    format!(
                        "the summary offset's group ({} records, bytes {group_start} to {group_start} + \
                         {length}) lies outside the summary's records (bytes {start} to {end})",
                        kind(group)
                    ),
                );
            };
            let mut pos = group_start;
            while pos < group_end {
                let (found, body) =
                    next_record(&self.buf[..group_end as usize], pos as usize, Place::File(0), "in the group")
                        .or_else(|d| {
                            damage(
                                here,
                                format!(
                                    "the summary offset's {} group does not end at a record's end ({})",
                                    kind(group),
                                    d.what
                                ),
                            )
                        })?;
                if found != group {
                    return damage(
                        here,
                        format!(
                            "the summary offset's {} group holds a {} record at byte {pos}",
                            kind(group),
                            kind(found)
                        ),
                    );
                }
                pos += RECORD_HEAD + body.len() as u64;
            }
            // The whole group: not empty, and no record of its kind right after it.
            let next = next_record(&self.buf[..end as usize], group_end as usize, Place::File(0), "");
            if length == 0 || next.is_ok_and(|(found, _)| found == group) {
                return damage(
                    here,
                    format!(
                        "the summary offset's {} group ({length} bytes from byte {group_start}) is not the whole run \
                         of those records",
                        kind(group)
                    ),
                );
            }
        }
        Ok(())
    }
}

/// Checks that an index names what the record at `offset` names: `(field, the record's, the index's)`.
fn same_names<'n>(
    index: Place,
    record: &str,
    offset: u64,
    names: impl Iterator<Item = (&'static str, &'n str, &'n str)>,
) -> Result<(), Damage> {
    for (field, theirs, ours) in names {
        if theirs != ours {
            return damage(
                index,
                format!(
                    "the {record} index's `{field}` is {:?}, but the {record} at byte {offset} says {:?}",
                    printable(ours),
                    printable(theirs)
                ),
            );
        }
    }
    Ok(())
}

/// `data` decompressed with `compression`, to at most `size` bytes: zstd in one call into a buffer reserved at
/// that size (2.5 times faster than streaming; only the pages real data fills are touched), failing if it
/// holds more; lz4 into a buffer that grows with what it yields, cut at `size` (as the `mcap` crate reads it).
fn inflate(compression: &str, data: &[u8], size: usize) -> std::io::Result<Vec<u8>> {
    if compression == "zstd" {
        let mut out = Vec::with_capacity(size);
        zstd::bulk::Decompressor::new()?.decompress_to_buffer(data, &mut out)?;
        return Ok(out);
    }
    let mut reader = lz4::Decoder::new(data)?;
    let mut out: Vec<u8> = Vec::new();
    let mut filled = 0;
    while filled < size {
        if filled == out.len() {
            // Doubling, but never past the stated size: memory follows what the chunk really holds.
            let grow = out.len().max(1 << 16).min(size - out.len());
            out.reserve_exact(grow);
            out.resize(out.len() + grow, 0);
        }
        match reader.read(&mut out[filled..])? {
            0 => break,
            n => filled += n,
        }
    }
    out.truncate(filled);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::container::test_container;
    use super::super::Compression;
    use super::*;
    use std::collections::BTreeMap;

    /// A small log of every record kind: a schema and two channels, metadata, an attachment, two chunks of
    /// messages (`damage` may change the first chunk's records before they are compressed and checksummed).
    fn log(compression: Compression, damage: impl FnOnce(&mut Vec<u8>)) -> Vec<u8> {
        let (mut c, [a, b]) = test_container(compression);
        let mut chunk = c.first_chunk(0);
        let mut damage = Some(damage);
        for k in 0..200u64 {
            // The log time as an f64, as the log's own messages carry numbers.
            chunk.message(if k % 3 == 0 { b } else { a }, k as u32, k * 1000, |out| {
                out.extend_from_slice(&(0.375 + k as f64).to_le_bytes());
                if k == 99 {
                    (damage.take().unwrap())(out);
                }
            });
            if k == 99 {
                c.write_chunk(&mut chunk).unwrap();
            }
        }
        c.write_chunk(&mut chunk).unwrap();
        c.finish().unwrap().0.into_inner()
    }

    /// The data section's and the summary's CRCs computed again after a change, so that only the framing is
    /// wrong.
    fn recompute_crcs(buf: &mut [u8]) {
        let n = buf.len();
        let summary_start = u64::from_le_bytes(buf[n - 28..n - 20].try_into().unwrap()) as usize;
        let data_end = summary_start - 13;
        let crc = crc32fast::hash(&buf[..data_end]);
        buf[data_end + 9..data_end + 13].copy_from_slice(&crc.to_le_bytes());
        let crc = crc32fast::hash(&buf[summary_start..n - 12]);
        buf[n - 12..n - 8].copy_from_slice(&crc.to_le_bytes());
    }

    #[test]
    fn whole_logs_walk_in_every_compression() {
        for compression in [Compression::None, Compression::Lz4, Compression::Zstd] {
            let buf = log(compression, |_| {});
            let layout = walk(&buf).unwrap_or_else(|d| panic!("{compression:?}: {d}"));
            println!("{compression:?}: {} bytes, data end at {}", buf.len(), layout.data_end);
            let text = super::super::inspect::report(&buf).unwrap();
            assert!(text.contains("CRCs checked, all match") && text.contains("200 messages"), "{text}");
        }
    }

    /// The checks hold a log of another writer too (the `mcap` crate's, with its own chunking, indexes and
    /// summary offsets) to the specification, not to this program's layout.
    #[test]
    fn a_log_of_the_mcap_crates_own_writer_walks_whole() {
        for compression in [None, Some(mcap::Compression::Lz4), Some(mcap::Compression::Zstd)] {
            let mut out = std::io::Cursor::new(Vec::new());
            let options = mcap::WriteOptions::new().compression(compression).chunk_size(Some(4096));
            let mut w = options.create(&mut out).unwrap();
            let schema = w.add_schema("test.Message", "protobuf", b"descriptor").unwrap();
            let meta = BTreeMap::from([("k".to_string(), "v".to_string())]);
            let channels = [
                w.add_channel(schema, "/a", "protobuf", &meta).unwrap(),
                w.add_channel(0, "/b", "json", &BTreeMap::new()).unwrap(),
            ];
            w.write_metadata(&mcap::records::Metadata { name: "run".into(), metadata: meta.clone() }).unwrap();
            let attachment = mcap::Attachment {
                log_time: 1,
                create_time: 2,
                name: "scene.toml".into(),
                media_type: "application/toml".into(),
                data: std::borrow::Cow::Borrowed(b"x = 1"),
            };
            w.attach(&attachment).unwrap();
            for k in 0..1000u64 {
                let header = mcap::records::MessageHeader {
                    channel_id: channels[k as usize % 2],
                    sequence: k as u32,
                    log_time: k * 1000,
                    publish_time: k * 1000,
                };
                w.write_to_known_channel(&header, &k.to_le_bytes()).unwrap();
            }
            w.finish().unwrap();
            drop(w);
            let buf = out.into_inner();
            walk(&buf).unwrap_or_else(|d| panic!("{compression:?}: {d}"));
            let text = super::super::inspect::report(&buf).unwrap();
            println!("{compression:?}: {} bytes, {}", buf.len(), text.lines().nth(1).unwrap());
            assert!(text.contains("1000 messages"), "{text}");
        }
    }

    /// Regression (issue 29): a record length inside a compressed chunk read from the middle of an f64 made the
    /// reader allocate 4600427019373577572 bytes and abort. The chunk's CRC is computed over the damaged
    /// records, so that only the framing is wrong.
    #[test]
    fn a_record_length_inside_a_compressed_chunk_is_damage_not_an_abort() {
        let earlier_message_length = |out: &mut Vec<u8>| {
            // The first message record after the schema and channel records: its length, set to 0.375's bits.
            let first = out.iter().position(|&b| b == op::MESSAGE).unwrap();
            out[first + 1..first + 9].copy_from_slice(&0x3fd8_0000_00df_0564_u64.to_le_bytes());
        };
        for compression in [Compression::None, Compression::Lz4, Compression::Zstd] {
            let buf = log(compression, earlier_message_length);
            let e = walk(&buf).unwrap_err().to_string();
            println!("{compression:?}: {e}");
            assert!(e.contains("of the uncompressed records of the chunk at byte"), "{e}");
            assert!(e.contains("the message record claims 4600427019373577572 bytes, but only"), "{e}");
            let e = super::super::inspect::report(&buf).unwrap_err();
            assert!(e.contains("4600427019373577572"), "{e}");
        }
    }

    /// Regression (issue 29): a string's length of 2^32 - 1 made the reader reserve 4 GiB (an abort under a
    /// 4 GiB address-space limit). Each is refused at the offset of its length field.
    #[test]
    fn strings_maps_and_data_longer_than_their_record_are_damage_at_their_offset() {
        let whole = log(Compression::Zstd, |_| {});
        // The header's `profile` (after the magic, opcode and length), and the metadata record's `name` and
        // map, and the attachment's `name`, found from the summary's indexes.
        let summary = mcap::Summary::read(&whole).unwrap().unwrap();
        let metadata = summary.metadata_indexes[0].offset as usize;
        let attachment = summary.attachment_indexes[0].offset as usize;
        let cases = [
            (8 + 9, "the header record's `profile` claims 4294967295 bytes"),
            (metadata + 9, "the metadata record's `name` claims 4294967295 bytes"),
            (metadata + 9 + 4 + 3, "the metadata record's `metadata` claims 4294967295 bytes"),
            (attachment + 9 + 16, "the attachment record's `name` claims 4294967295 bytes"),
        ];
        for (at, expected) in cases {
            let mut buf = whole.clone();
            buf[at..at + 4].fill(0xff);
            recompute_crcs(&mut buf);
            let e = walk(&buf).unwrap_err().to_string();
            println!("{e}");
            assert!(e.starts_with(&format!("damaged at byte {at}: {expected}, but only ")), "{e}");
            assert!(super::super::inspect::report(&buf).is_err());
        }
    }

    /// The footer's and the indexes' offsets must point at the records they name.
    #[test]
    fn offsets_that_point_elsewhere_are_damage() {
        let whole = log(Compression::Lz4, |_| {});
        let n = whole.len();
        let summary = mcap::Summary::read(&whole).unwrap().unwrap();
        let chunk = &summary.chunk_indexes[1];
        let summary_start = u64::from_le_bytes(whole[n - 28..n - 20].try_into().unwrap());
        let find = |value: u64| {
            let v = value.to_le_bytes();
            (summary_start as usize..n - 8).find(|&i| whole[i..i + 8] == v).expect("the value in the summary")
        };
        let cases = [
            (n - 28, summary_start + 1, "the footer's `summary_start` is"),
            (find(chunk.chunk_start_offset), chunk.chunk_start_offset + 9, "record's `chunk_start_offset`"),
            (find(chunk.uncompressed_size), chunk.uncompressed_size + 1, "the chunk index's `uncompressed_size`"),
            (find(summary.metadata_indexes[0].offset), 8, "points at a header record, not a metadata record"),
        ];
        for (at, value, expected) in cases {
            let mut buf = whole.clone();
            buf[at..at + 8].copy_from_slice(&value.to_le_bytes());
            recompute_crcs(&mut buf);
            let e = walk(&buf).unwrap_err().to_string();
            println!("{e}");
            assert!(e.contains(expected), "{e}");
        }
    }

    /// A chunk may not claim more than it can hold, nor the chunks together a bomb's worth.
    #[test]
    fn chunk_sizes_are_bounded_before_anything_is_decompressed() {
        let records = vec![0u8; 1 << 20];
        let lz4 = {
            let mut e = lz4::EncoderBuilder::new().build(Vec::new()).unwrap();
            std::io::Write::write_all(&mut e, &records).unwrap();
            e.finish().0
        };
        println!("1 MiB of zeros: {} bytes of lz4", lz4.len());
        // An honest chunk whose records are zeros (opcode 0 is no known record: skipped).
        assert_eq!(inflate("lz4", &lz4, records.len()).unwrap(), records);
        // A stream that yields more than its chunk's size is cut there; less is what it yields.
        assert_eq!(inflate("lz4", &lz4, 100).unwrap().len(), 100);
        assert_eq!(inflate("lz4", &lz4, 2 << 20).unwrap().len(), 1 << 20);
        assert!(inflate("zstd", &lz4, 1 << 20).is_err(), "lz4 bytes are no zstd frame");
        // zstd is decompressed in one call into the stated size: a frame holding more fails.
        let zstd = zstd::bulk::compress(&records, 1).unwrap();
        assert_eq!(inflate("zstd", &zstd, records.len()).unwrap(), records);
        assert_eq!(inflate("zstd", &zstd, 2 << 20).unwrap().len(), 1 << 20);
        let e = inflate("zstd", &zstd, 100).unwrap_err();
        println!("1 MiB of zstd into 100 bytes: {e}");
        let mut walk = Walk { buf: &lz4, budget: 4 << 20, ..Walk::default() };
        let header = |size| ChunkHeader {
            uncompressed_size: size,
            uncompressed_crc: 0,
            compression: "lz4",
            compressed_size: lz4.len() as u64,
            data: (Place::File(100), &lz4),
        };
        let too_big = walk.chunk(8, header(MAX_CHUNK_BYTES + 1)).unwrap_err().to_string();
        let short = walk.chunk(8, header(2 << 20)).unwrap_err().to_string();
        walk.budget = 1 << 19;
        let bomb = walk.chunk(8, header(1 << 20)).unwrap_err().to_string();
        for e in [&too_big, &short, &bomb] {
            println!("{e}");
        }
        assert!(too_big.contains("the chunk claims 1073741825 uncompressed bytes, more than the 1073741824"));
        assert!(short.contains("decompresses to 1048576 bytes, but the chunk's `uncompressed_size` says 2097152"));
        assert!(bomb.contains("times the file's size"));
    }
}
