//! The MCAP container, framed here record by record as the MCAP specification defines it
//! (<https://mcap.dev/spec>): magic, header, schemas, channels, metadata and attachments, then the messages in
//! chunks, each followed by one message index per channel, a data-end record with the data section's CRC, and
//! a summary section (schemas, channels, statistics, chunk, attachment and metadata indexes, summary offsets)
//! closed by a footer with the summary's CRC. Reading stays with the `mcap` crate ([`super::inspect()`], after
//! `framing` has checked every length it will read) and the independent Python reader (`tests/mcap_reader.py`).
//!
//! Why not `mcap::Writer`: a log at 1 kHz is tens of thousands of messages of 50-100 bytes, and that writer
//! puts each message header field by field through three layers of counting and CRC writers into a streaming
//! compressor, which measured as much time as encoding the messages (README, `benches/mcap_logging.rs`). Here
//! a chunk is one plain buffer the messages are encoded straight into ([`ChunkBuilder`]), its index is a list
//! per channel, and a full chunk is checksummed and compressed in one call ([`Container::write_chunk`]).
//! Everything is written in a fixed order, so the same input gives the same bytes.

use std::collections::BTreeMap;
use std::io::{self, Write};

use super::Compression;

/// Magic bytes at both ends of an MCAP file (format version 0).
pub const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

/// Record opcodes of the MCAP specification.
mod op {
    pub const HEADER: u8 = 0x01;
    pub const FOOTER: u8 = 0x02;
    pub const SCHEMA: u8 = 0x03;
    pub const CHANNEL: u8 = 0x04;
    pub const MESSAGE: u8 = 0x05;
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

/// Little-endian primitives of the record bodies, appended to a buffer.
trait Put {
    fn u16(&mut self, v: u16);
    fn u32(&mut self, v: u32);
    fn u64(&mut self, v: u64);
    /// A `String`: u32 byte length, then UTF-8.
    fn str(&mut self, s: &str);
    /// A `Map<string, string>`: u32 byte length, then key-value pairs in key order.
    fn string_map(&mut self, m: &BTreeMap<String, String>);
    /// Starts a record: opcode and a length to be set by [`Put::end_record`]; returns where the record starts.
    fn begin_record(&mut self, opcode: u8) -> usize;
    /// Sets the length of the record begun at `start` to the bytes written since.
    fn end_record(&mut self, start: usize);
}

impl Put for Vec<u8> {
    fn u16(&mut self, v: u16) {
        self.extend_from_slice(&v.to_le_bytes());
    }
    fn u32(&mut self, v: u32) {
        self.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.extend_from_slice(&v.to_le_bytes());
    }
    fn str(&mut self, s: &str) {
        self.u32(s.len() as u32);
        self.extend_from_slice(s.as_bytes());
    }
    fn string_map(&mut self, m: &BTreeMap<String, String>) {
        let length = m.iter().map(|(k, v)| 8 + k.len() + v.len()).sum::<usize>();
        self.u32(length as u32);
        for (k, v) in m {
            self.str(k);
            self.str(v);
        }
    }
    fn begin_record(&mut self, opcode: u8) -> usize {
        let start = self.len();
        self.push(opcode);
        self.u64(0);
        start
    }
    fn end_record(&mut self, start: usize) {
        let length = (self.len() - start - 9) as u64;
        self[start + 1..start + 9].copy_from_slice(&length.to_le_bytes());
    }
}

/// The messages of one chunk, uncompressed, with their index: filled by the encoding thread, written by
/// [`Container::write_chunk`].
#[derive(Default)]
pub struct ChunkBuilder {
    /// Message records, as they are inside the chunk.
    records: Vec<u8>,
    /// `(log_time, offset in records)` of each message, per channel id.
    index: Vec<Vec<(u64, u64)>>,
    messages: u64,
    start: u64,
    end: u64,
}

impl ChunkBuilder {
    /// An empty chunk with room for `bytes` of records.
    pub fn with_capacity(bytes: usize) -> Self {
        ChunkBuilder { records: Vec::with_capacity(bytes), ..ChunkBuilder::default() }
    }

    /// Uncompressed bytes so far.
    pub fn len(&self) -> usize {
        self.records.len()
    }

    /// Whether the chunk holds no record.
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// Appends a message record whose data `encode` writes; `log_time` is also the publish time.
    pub fn message(&mut self, channel: u16, sequence: u32, log_time: u64, encode: impl FnOnce(&mut Vec<u8>)) {
        if self.messages == 0 {
            (self.start, self.end) = (log_time, log_time);
        }
        (self.start, self.end) = (self.start.min(log_time), self.end.max(log_time));
        self.messages += 1;
        let c = channel as usize;
        if self.index.len() <= c {
            self.index.resize_with(c + 1, Vec::new);
        }
        let at = self.records.begin_record(op::MESSAGE);
        self.index[c].push((log_time, at as u64));
        self.records.u16(channel);
        self.records.u32(sequence);
        self.records.u64(log_time);
        self.records.u64(log_time);
        encode(&mut self.records);
        self.records.end_record(at);
    }

    /// Empties the chunk, keeping its allocations.
    fn clear(&mut self) {
        self.start = 0;
        self.end = 0;
        self.records.clear();
        self.index.iter_mut().for_each(Vec::clear);
        self.messages = 0;
    }
}

/// Compresses chunks as MCAP names them (`""`, `"lz4"`, `"zstd"`), one call per chunk.
enum Compressor {
    None,
    Lz4,
    Zstd(Box<zstd::bulk::Compressor<'static>>),
}

/// zstd and lz4 at their fastest levels: at 1 kHz the log is written while the run is waited for.
const ZSTD_LEVEL: i32 = 1;

impl Compressor {
    fn new(compression: Compression) -> io::Result<Self> {
        Ok(match compression {
            Compression::None => Compressor::None,
            Compression::Lz4 => Compressor::Lz4,
            Compression::Zstd => Compressor::Zstd(Box::new(zstd::bulk::Compressor::new(ZSTD_LEVEL)?)),
        })
    }

    fn name(&self) -> &'static str {
        match self {
            Compressor::None => "",
            Compressor::Lz4 => "lz4",
            Compressor::Zstd(_) => "zstd",
        }
    }

    /// `data` compressed into `out` (replacing its content); None when stored as it is.
    fn compress(&mut self, data: &[u8], out: &mut Vec<u8>) -> io::Result<bool> {
        out.clear();
        match self {
            Compressor::None => return Ok(false),
            Compressor::Lz4 => {
                // An LZ4 frame without block or content checksums: the chunk record holds a CRC of its own.
                let mut encoder = lz4::EncoderBuilder::new()
                    .level(1)
                    .block_checksum(lz4::liblz4::BlockChecksum::NoBlockChecksum)
                    .checksum(lz4::ContentChecksum::NoChecksum)
                    .build(std::mem::take(out))?;
                encoder.write_all(data)?;
                let (buf, result) = encoder.finish();
                *out = buf;
                result?;
            }
            Compressor::Zstd(z) => {
                out.reserve(zstd::zstd_safe::compress_bound(data.len()));
                z.compress_to_buffer(data, out)?;
            }
        }
        Ok(true)
    }
}

/// What a finished file holds, from its statistics record.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Totals {
    pub messages: u64,
    pub channels: usize,
    pub bytes: u64,
}

struct Schema {
    id: u16,
    name: String,
    encoding: String,
    data: Vec<u8>,
}

struct Channel {
    id: u16,
    schema: u16,
    topic: String,
    encoding: String,
    metadata: BTreeMap<String, String>,
}

/// An MCAP file being written to `W`: records go out as they are added; [`Container::finish`] writes the
/// summary and returns `W`.
pub struct Container<W: Write> {
    w: W,
    /// Bytes written so far, and their CRC (the data section's, until the data-end record).
    position: u64,
    crc: crc32fast::Hasher,
    compressor: Compressor,
    schemas: Vec<Schema>,
    channels: Vec<Channel>,
    /// Summary records, each group in file order.
    chunk_indexes: Vec<u8>,
    attachment_indexes: Vec<u8>,
    metadata_indexes: Vec<u8>,
    chunks: u32,
    attachments: u32,
    metadata: u32,
    /// Messages per channel id, and the time range of all.
    counts: BTreeMap<u16, u64>,
    time_range: Option<(u64, u64)>,
    /// Reused buffers: a record being framed, a compressed chunk.
    scratch: Vec<u8>,
    compressed: Vec<u8>,
}

impl<W: Write> Container<W> {
    /// Starts the file: magic and header record (empty profile, `library` naming the writer).
    pub fn new(w: W, library: &str, compression: Compression) -> io::Result<Self> {
        let mut c = Container {
            w,
            position: 0,
            crc: crc32fast::Hasher::new(),
            compressor: Compressor::new(compression)?,
            schemas: Vec::new(),
            channels: Vec::new(),
            chunk_indexes: Vec::new(),
            attachment_indexes: Vec::new(),
            metadata_indexes: Vec::new(),
            chunks: 0,
            attachments: 0,
            metadata: 0,
            counts: BTreeMap::new(),
            time_range: None,
            scratch: Vec::new(),
            compressed: Vec::new(),
        };
        c.emit(MAGIC)?;
        let mut r = std::mem::take(&mut c.scratch);
        let at = r.begin_record(op::HEADER);
        r.str("");
        r.str(library);
        r.end_record(at);
        c.emit_scratch(r)?;
        Ok(c)
    }

    /// Writes `bytes`, counting them into the position and the running CRC.
    fn emit(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.w.write_all(bytes)?;
        self.crc.update(bytes);
        self.position += bytes.len() as u64;
        Ok(())
    }

    /// Writes a buffer of framed records and keeps it for reuse.
    fn emit_scratch(&mut self, mut r: Vec<u8>) -> io::Result<()> {
        let result = self.emit(&r);
        r.clear();
        self.scratch = r;
        result
    }

    /// Adds a schema (ids from 1: 0 means "no schema"). Its record goes at the start of the first chunk
    /// (compressed with it, before any message; [`Container::first_chunk`]) and again into the summary.
    pub fn add_schema(&mut self, name: &str, encoding: &str, data: &[u8]) -> u16 {
        let id = self.schemas.len() as u16 + 1;
        self.schemas.push(Schema { id, name: name.into(), encoding: encoding.into(), data: data.to_vec() });
        id
    }

    /// Adds a channel (ids from 0); its record goes where its schema's does.
    pub fn add_channel(&mut self, schema: u16, topic: &str, encoding: &str, metadata: BTreeMap<String, String>) -> u16 {
        let id = self.channels.len() as u16;
        self.channels.push(Channel { id, schema, topic: topic.into(), encoding: encoding.into(), metadata });
        id
    }

    /// The chunk to fill first: it opens with every schema and channel record, so that a reader that streams
    /// the file meets each before the messages that refer to it (as the `mcap` writers do).
    pub fn first_chunk(&self, capacity: usize) -> ChunkBuilder {
        let mut chunk = ChunkBuilder::with_capacity(capacity);
        self.schemas.iter().for_each(|s| put_schema(&mut chunk.records, s));
        self.channels.iter().for_each(|c| put_channel(&mut chunk.records, c));
        chunk
    }

    /// A metadata record, indexed in the summary.
    pub fn write_metadata(&mut self, name: &str, metadata: &BTreeMap<String, String>) -> io::Result<()> {
        let offset = self.position;
        let mut r = std::mem::take(&mut self.scratch);
        let at = r.begin_record(op::METADATA);
        r.str(name);
        r.string_map(metadata);
        r.end_record(at);
        let length = r.len() as u64;
        self.emit_scratch(r)?;
        let i = &mut self.metadata_indexes;
        let at = i.begin_record(op::METADATA_INDEX);
        i.u64(offset);
        i.u64(length);
        i.str(name);
        i.end_record(at);
        self.metadata += 1;
        Ok(())
    }

    /// An attachment record with its CRC, indexed in the summary.
    pub fn attach(
        &mut self,
        log_time: u64,
        create_time: u64,
        name: &str,
        media_type: &str,
        data: &[u8],
    ) -> io::Result<()> {
        let offset = self.position;
        let mut r = std::mem::take(&mut self.scratch);
        let at = r.begin_record(op::ATTACHMENT);
        r.u64(log_time);
        r.u64(create_time);
        r.str(name);
        r.str(media_type);
        r.u64(data.len() as u64);
        r.extend_from_slice(data);
        // The CRC covers every field before it.
        let crc = crc32fast::hash(&r[at + 9..]);
        r.u32(crc);
        r.end_record(at);
        let length = r.len() as u64;
        self.emit_scratch(r)?;
        let i = &mut self.attachment_indexes;
        let at = i.begin_record(op::ATTACHMENT_INDEX);
        i.u64(offset);
        i.u64(length);
        i.u64(log_time);
        i.u64(create_time);
        i.u64(data.len() as u64);
        i.str(name);
        i.str(media_type);
        i.end_record(at);
        self.attachments += 1;
        Ok(())
    }

    /// Writes `chunk` (compressed as asked, with the CRC of its uncompressed records), then its message
    /// indexes in channel order, records its chunk index, and empties it.
    pub fn write_chunk(&mut self, chunk: &mut ChunkBuilder) -> io::Result<()> {
        if chunk.records.is_empty() {
            return Ok(());
        }
        let mut compressed = std::mem::take(&mut self.compressed);
        let result = self.write_chunk_with(chunk, &mut compressed);
        self.compressed = compressed;
        result?;
        self.chunks += 1;
        self.time_range = Some(match self.time_range {
            None => (chunk.start, chunk.end),
            Some((a, b)) => (a.min(chunk.start), b.max(chunk.end)),
        });
        chunk.clear();
        Ok(())
    }

    /// [`Container::write_chunk`], compressing into `compressed`.
    fn write_chunk_with(&mut self, chunk: &ChunkBuilder, compressed: &mut Vec<u8>) -> io::Result<()> {
        let records = &chunk.records;
        let uncompressed_crc = crc32fast::hash(records);
        {
            let packed = self.compressor.compress(records, compressed)?;
            let data: &[u8] = if packed { compressed } else { records };
            let chunk_start = self.position;
            let compression = self.compressor.name();
            let mut r = std::mem::take(&mut self.scratch);
            r.push(op::CHUNK);
            let body = 8 + 8 + 8 + 4 + 4 + compression.len() + 8 + data.len();
            r.u64(body as u64);
            r.u64(chunk.start);
            r.u64(chunk.end);
            r.u64(records.len() as u64);
            r.u32(uncompressed_crc);
            r.str(compression);
            r.u64(data.len() as u64);
            self.emit_scratch(r)?;
            self.emit(data)?;
            let chunk_length = self.position - chunk_start;

            let mut r = std::mem::take(&mut self.scratch);
            let mut offsets = BTreeMap::new();
            for (channel, entries) in chunk.index.iter().enumerate().filter(|(_, e)| !e.is_empty()) {
                offsets.insert(channel as u16, self.position + r.len() as u64);
                let at = r.begin_record(op::MESSAGE_INDEX);
                r.u16(channel as u16);
                r.u32((entries.len() * 16) as u32);
                for &(t, offset) in entries {
                    r.u64(t);
                    r.u64(offset);
                }
                r.end_record(at);
                *self.counts.entry(channel as u16).or_insert(0) += entries.len() as u64;
            }
            let index_length = r.len() as u64;
            self.emit_scratch(r)?;

            let i = &mut self.chunk_indexes;
            let at = i.begin_record(op::CHUNK_INDEX);
            i.u64(chunk.start);
            i.u64(chunk.end);
            i.u64(chunk_start);
            i.u64(chunk_length);
            i.u32((offsets.len() * 10) as u32);
            for (channel, offset) in offsets {
                i.u16(channel);
                i.u64(offset);
            }
            i.u64(index_length);
            i.str(compression);
            i.u64(data.len() as u64);
            i.u64(records.len() as u64);
            i.end_record(at);
        }
        Ok(())
    }

    /// Data end, summary section and footer; returns the writer and what the file holds.
    pub fn finish(mut self) -> io::Result<(W, Totals)> {
        let mut r = std::mem::take(&mut self.scratch);
        let at = r.begin_record(op::DATA_END);
        r.u32(self.crc.clone().finalize());
        r.end_record(at);
        self.emit_scratch(r)?;

        // The summary: its CRC runs from here to the footer's last field before the CRC.
        let summary_start = self.position;
        self.crc = crc32fast::Hasher::new();
        let mut s = Vec::new();
        let mut groups = Vec::new();
        let mut group = |s: &mut Vec<u8>, opcode: u8, start: usize| {
            if s.len() > start {
                groups.push((opcode, summary_start + start as u64, (s.len() - start) as u64));
            }
        };
        let start = s.len();
        self.schemas.iter().for_each(|x| put_schema(&mut s, x));
        group(&mut s, op::SCHEMA, start);
        let start = s.len();
        self.channels.iter().for_each(|x| put_channel(&mut s, x));
        group(&mut s, op::CHANNEL, start);

        let messages: u64 = self.counts.values().sum();
        let (first, last) = self.time_range.unwrap_or((0, 0));
        let start = s.len();
        let at = s.begin_record(op::STATISTICS);
        s.u64(messages);
        s.u16(self.schemas.len() as u16);
        s.u32(self.channels.len() as u32);
        s.u32(self.attachments);
        s.u32(self.metadata);
        s.u32(self.chunks);
        s.u64(first);
        s.u64(last);
        s.u32((self.counts.len() * 10) as u32);
        for (&channel, &n) in &self.counts {
            s.u16(channel);
            s.u64(n);
        }
        s.end_record(at);
        group(&mut s, op::STATISTICS, start);
        for (opcode, records) in [
            (op::CHUNK_INDEX, &self.chunk_indexes),
            (op::ATTACHMENT_INDEX, &self.attachment_indexes),
            (op::METADATA_INDEX, &self.metadata_indexes),
        ] {
            let start = s.len();
            s.extend_from_slice(records);
            group(&mut s, opcode, start);
        }
        let summary_offset_start = summary_start + s.len() as u64;
        for (opcode, start, length) in groups {
            let at = s.begin_record(op::SUMMARY_OFFSET);
            s.push(opcode);
            s.u64(start);
            s.u64(length);
            s.end_record(at);
        }
        s.push(op::FOOTER);
        s.u64(8 + 8 + 4);
        s.u64(summary_start);
        s.u64(summary_offset_start);
        self.emit(&s)?;
        let summary_crc = self.crc.clone().finalize();
        self.emit(&summary_crc.to_le_bytes())?;
        self.emit(MAGIC)?;
        self.w.flush()?;
        let totals = Totals { messages, channels: self.channels.len(), bytes: self.position };
        Ok((self.w, totals))
    }
}

fn put_schema(r: &mut Vec<u8>, s: &Schema) {
    let at = r.begin_record(op::SCHEMA);
    r.u16(s.id);
    r.str(&s.name);
    r.str(&s.encoding);
    r.u32(s.data.len() as u32);
    r.extend_from_slice(&s.data);
    r.end_record(at);
}

fn put_channel(r: &mut Vec<u8>, c: &Channel) {
    let at = r.begin_record(op::CHANNEL);
    r.u16(c.id);
    r.u16(c.schema);
    r.str(&c.topic);
    r.str(&c.encoding);
    r.string_map(&c.metadata);
    r.end_record(at);
}

/// A file begun for tests: a schema, channels `/a` (with metadata `k = v`) and `/b`, a metadata record `run` and
/// an attachment `scene.toml`; returns it and the two channel ids.
#[cfg(test)]
pub(super) fn test_container(compression: Compression) -> (Container<io::Cursor<Vec<u8>>>, [u16; 2]) {
    let mut c = Container::new(io::Cursor::new(Vec::new()), "test", compression).unwrap();
    let schema = c.add_schema("test.Message", "protobuf", b"descriptor");
    let meta = BTreeMap::from([("k".to_string(), "v".to_string())]);
    let a = c.add_channel(schema, "/a", "protobuf", meta.clone());
    let b = c.add_channel(schema, "/b", "protobuf", BTreeMap::new());
    c.write_metadata("run", &meta).unwrap();
    c.attach(0, 0, "scene.toml", "application/toml", b"x = 1").unwrap();
    (c, [a, b])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small file read back with the `mcap` crate: messages, statistics, indexes, attachment, metadata.
    #[test]
    fn the_mcap_crate_reads_what_is_written() {
        for compression in [Compression::None, Compression::Lz4, Compression::Zstd] {
            let (mut c, [a, b]) = test_container(compression);
            let meta = BTreeMap::from([("k".to_string(), "v".to_string())]);
            let mut chunk = c.first_chunk(0);
            for k in 0..1000u64 {
                let ch = if k % 3 == 0 { b } else { a };
                chunk.message(ch, k as u32 + 1, k * 1000, |out| out.extend_from_slice(&k.to_le_bytes()));
                if chunk.len() > 10_000 {
                    c.write_chunk(&mut chunk).unwrap();
                }
            }
            c.write_chunk(&mut chunk).unwrap();
            let (cursor, totals) = c.finish().unwrap();
            let buf = cursor.into_inner();
            assert_eq!(totals.bytes as usize, buf.len());
            assert_eq!(totals.messages, 1000);

            let summary = mcap::Summary::read(&buf).unwrap().expect("a summary");
            let stats = summary.stats.as_ref().unwrap();
            assert_eq!((stats.message_count, stats.channel_count, stats.attachment_count), (1000, 2, 1));
            assert_eq!((stats.message_start_time, stats.message_end_time), (0, 999_000));
            assert_eq!(stats.channel_message_counts[&b], 334);
            assert!(summary.chunk_indexes.len() > 1, "{compression:?}: several chunks");
            assert_eq!(summary.channels[&a].metadata, meta);
            let mut n: u64 = 0;
            for m in mcap::MessageStream::new(&buf).unwrap() {
                let m = m.unwrap();
                assert_eq!(m.data.as_ref(), &n.to_le_bytes());
                assert_eq!(m.log_time, n * 1000);
                n += 1;
            }
            assert_eq!(n, 1000);
            // The indexed reader goes through the chunk indexes and message indexes.
            let mut indexed = 0;
            for chunk in &summary.chunk_indexes {
                let index = summary.read_message_indexes(&buf, chunk).unwrap();
                for (channel, entries) in index {
                    for e in entries {
                        let m = summary.seek_message(&buf, chunk, &e).unwrap();
                        assert_eq!(m.channel.id, channel.id);
                        assert_eq!(m.log_time, e.log_time);
                        indexed += 1;
                    }
                }
            }
            assert_eq!(indexed, 1000);
            let att = mcap::read::attachment(&buf, &summary.attachment_indexes[0]).unwrap();
            assert_eq!(att.data.as_ref(), b"x = 1");
            let md = mcap::read::metadata(&buf, &summary.metadata_indexes[0]).unwrap();
            assert_eq!(md.metadata, meta);
        }
    }
}
