//! Writing one run's log: channels, the time-ordered merge of every side's messages, metadata, attachment, and
//! the atomic file replacement.
//!
//! Messages are produced lazily by a few time-ordered streams (the static scene at t = 0; per side, its
//! samples, its events, its contact samples and its contact transitions) and merged by log time, ties broken
//! by a fixed stream order, so the file is in log-time order and the same input gives the same bytes. Channels
//! of groups not asked for are not registered and their messages not computed. Encoding and writing overlap:
//! see [`write_to`].

use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::Path;
use std::sync::mpsc;

use foxglove::messages::log::Level;
use foxglove::messages::{FrameTransform, FrameTransforms, Quaternion};
use foxglove::Encode;
use mcap::McapError;
use nalgebra::Point2;

use super::budget::{self, Rate, SideCost};
use super::container::{ChunkBuilder, Container};
use super::messages::{self, about_z, drawn, log_line, names, plotted, time_ns, timestamp, xy, BodyState, Difference};
use super::sample::{Decimator, Sampler};
use super::scene::{self as draw, WORLD};
use super::{LogOptions, RecordError, WriteStats};
use crate::analytic::AnalyticRun;
use crate::engine::ImpactDetail;
use crate::files::AtomicFile;
use crate::model::Side as RunSide;
use crate::scene::Scene;
use crate::sides::{Reach, RunResult};
use crate::trace::{ContactSample, ContactTransition, ImpactRecord, StateSample};

/// Name of the metadata record holding the run configuration.
pub const METADATA_NAME: &str = "xcheck.run";
/// Media type of the scene-file attachment.
pub const SCENE_MEDIA_TYPE: &str = "application/toml";

/// Writes `result` to `path` atomically ([`crate::files::AtomicFile`]): on any error `path` is left as it was.
pub fn write_run(result: &RunResult, path: &Path, options: &LogOptions) -> Result<WriteStats, RecordError> {
    options.validate().map_err(|detail| RecordError::Invalid { path: path.to_path_buf(), detail })?;
    let io =
        |doing: &'static str| move |e: std::io::Error| RecordError::Io { path: path.to_path_buf(), doing, cause: e };
    let file = AtomicFile::create(path).map_err(io("creating the temporary file"))?;
    let (file, stats) =
        write_to(result, file, options).map_err(|e| RecordError::Mcap { path: path.to_path_buf(), cause: e })?;
    let bytes = file.commit().map_err(io("writing"))?;
    Ok(WriteStats { bytes, ..stats })
}

/// Uncompressed bytes per chunk (the `mcap` writers' default order of size: a viewer decompresses one chunk
/// to seek into it), and chunks in flight between the two threads.
const CHUNK_BYTES: usize = 1 << 20;
const CHUNKS_IN_FLIGHT: usize = 2;
/// Room beyond a chunk's size for the message that fills it (the largest are a few kB).
const CHUNK_SLACK: usize = 64 << 10;

/// Writes the log of `result` to `w` and returns it, finished, with the message and channel counts (the
/// byte count is left 0).
///
/// Two threads: this one samples the runs and encodes the messages straight into a chunk's buffer; a second
/// one checksums, compresses and writes each full chunk with its message indexes (`Container`). The file is
/// the same as written by one thread: chunks end at the same messages, whatever the timing.
pub fn write_to<W: Write + Seek + Send>(
    result: &RunResult,
    w: W,
    options: &LogOptions,
) -> Result<(W, WriteStats), McapError> {
    let library = format!(
        "impact-xcheck {} (foxglove-sdk-rust {} messages, MCAP framed by impact-xcheck)",
        env!("CARGO_PKG_VERSION"),
        messages::FOXGLOVE_SDK_VERSION,
    );
    let mut file = Container::new(w, &library, options.compression)?;
    let reach = Reach::of(result);
    let logged = reach.near();
    let mut log = Log::new(result, options, &reach, &logged);
    log.register(&mut file);
    log.header(&mut file)?;
    let first = file.first_chunk(CHUNK_BYTES + CHUNK_SLACK);
    let file = std::thread::scope(|scope| {
        let (tx, rx) = mpsc::sync_channel::<ChunkBuilder>(CHUNKS_IN_FLIGHT);
        let (spare_tx, spare_rx) = mpsc::channel::<ChunkBuilder>();
        let writer = scope.spawn(move || -> Result<Container<W>, McapError> {
            for mut chunk in rx {
                file.write_chunk(&mut chunk)?;
                let _ = spare_tx.send(chunk);
            }
            Ok(file)
        });
        let mut out = Out { chunk: first, tx, spare: spare_rx, sequence: Vec::new() };
        let encoded = log.messages(&mut out).and_then(|()| out.send());
        drop(out); // ends the writer's loop
        let written = writer.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        // The writer's own error first: the encoder only stops when the writer has.
        let file = written?;
        encoded.map(|()| file)
    })?;
    let (w, totals) = file.finish()?;
    Ok((w, WriteStats { messages: totals.messages as usize, channels: totals.channels, bytes: 0 }))
}

/// The encoding side: fills a chunk, numbers each channel's messages, hands full chunks over.
struct Out {
    chunk: ChunkBuilder,
    tx: mpsc::SyncSender<ChunkBuilder>,
    spare: mpsc::Receiver<ChunkBuilder>,
    /// Last sequence number per channel id.
    sequence: Vec<u32>,
}

/// The writing thread has stopped (its error is reported instead).
fn writer_stopped() -> McapError {
    McapError::Io(std::io::Error::other("the MCAP writing thread stopped"))
}

impl Out {
    /// Adds `message`, encoded, to the chunk; log time = publish time = `ns`.
    fn write<T: Encode>(&mut self, channel: u16, ns: u64, message: &T) -> Result<(), McapError> {
        let c = channel as usize;
        if self.sequence.len() <= c {
            self.sequence.resize(c + 1, 0);
        }
        self.sequence[c] += 1;
        self.chunk.message(channel, self.sequence[c], ns, |buf| {
            // Encoding fails only on a buffer too small; a Vec grows.
            message.encode(buf).unwrap_or_else(|e| panic!("encoding a message into memory: {e}"));
        });
        if self.chunk.len() >= CHUNK_BYTES {
            self.send()?;
        }
        Ok(())
    }

    /// Hands the current chunk over (if it holds anything) and starts the next.
    fn send(&mut self) -> Result<(), McapError> {
        if self.chunk.is_empty() {
            return Ok(());
        }
        let next = self.spare.try_recv().unwrap_or_else(|_| ChunkBuilder::with_capacity(CHUNK_BYTES + CHUNK_SLACK));
        let full = std::mem::replace(&mut self.chunk, next);
        self.tx.send(full).map_err(|_| writer_stopped())
    }
}

/// Registers `topic` (and its schema, once) with the file.
fn add_channel<W: Write>(
    file: &mut Container<W>,
    schemas: &mut BTreeMap<&'static str, u16>,
    topic: &str,
    schema: &'static str,
    meta: &[(&str, String)],
) -> u16 {
    let id = match schemas.get(schema) {
        Some(&id) => id,
        None => {
            let s = messages::schema(schema).expect("known schema");
            let id = file.add_schema(&s.name, &s.encoding, &s.data);
            schemas.insert(schema, id);
            id
        }
    };
    let meta: BTreeMap<String, String> = meta.iter().map(|(k, v)| (k.to_string(), v.clone())).collect();
    file.add_channel(id, topic, messages::MESSAGE_ENCODING, meta)
}

/// The time-ordered message streams of one side; at equal log times they are written in this order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Stream {
    /// States on the logging grid: transforms, body state, difference.
    Samples,
    /// Impacts (log line, impact message, marker), then the closing log lines at the side's end.
    Events,
    /// Persistent-contact force samples.
    Contact,
    /// Persistent-contact transitions, as log lines.
    Transitions,
}

impl Stream {
    /// Every stream, in tie-breaking order (`ALL[s as usize] == s`).
    const ALL: [Stream; 4] = [Stream::Samples, Stream::Events, Stream::Contact, Stream::Transitions];
}

/// Channels of one side (`None` / empty where the group is off).
#[derive(Default)]
struct SideChannels {
    body: Option<u16>,
    tf: Option<u16>,
    contacts: Option<u16>,
    state: Option<u16>,
    impacts: Option<u16>,
    contact: Option<u16>,
    /// An engine's difference from the reference.
    diff: Option<u16>,
}

/// One simulation as logged.
struct Side<'a> {
    kind: RunSide,
    frame: String,
    /// The side's transform message, reused: only its time and pose change.
    transform: FrameTransforms,
    /// The side's state message, reused (its gap list keeps its allocation).
    state: BodyState,
    impacts: &'a [ImpactRecord],
    details: &'a [ImpactDetail],
    sampler: Option<Sampler<'a>>,
    /// Next impact to log; `impacts.len()` for the closing lines, past it when done.
    next_event: usize,
    end: f64,
    closing: Vec<(Level, String)>,
    outline: Vec<Point2<f64>>,
    outline_kind: String,
    ch: SideChannels,
    /// Persistent contact: force samples and transitions, each logged in time order.
    contact: &'a [ContactSample],
    transitions: &'a [ContactTransition],
    /// First sample of the next contact instant logged.
    next_contact: usize,
    /// Keeps the contact instants on the logging grid, as the states are, where the budget asks for it.
    contact_grid: Option<Decimator>,
    next_transition: usize,
    /// An engine's reference at each of its samples (empty for an exact side).
    on_grid: &'a [StateSample],
    /// The contact message, reused: one entry per logged line.
    contact_message: messages::Contact,
}

impl Side<'_> {
    fn name(&self) -> &'static str {
        self.kind.name()
    }

    /// Log time of the next message of `stream`, if any.
    fn next_ns(&self, stream: Stream) -> Option<u64> {
        match stream {
            Stream::Samples => self.sampler.as_ref().and_then(Sampler::peek_ns),
            Stream::Events => self.events_ns(),
            Stream::Contact => self.contact_ns(),
            Stream::Transitions => self.transition_ns(),
        }
    }

    fn contact_ns(&self) -> Option<u64> {
        self.ch.contact.and(self.contact.get(self.next_contact)).map(|s| time_ns(s.t))
    }

    /// Moves `next_contact` to the first sample of the next contact instant on the logging grid (an instant is
    /// every sample of one time, one per closed contact).
    fn skip_to_grid(&mut self) {
        let Some(grid) = &mut self.contact_grid else { return };
        while let Some(t) = self.contact.get(self.next_contact).map(|s| s.t) {
            if grid.keep(t) {
                return;
            }
            while self.contact.get(self.next_contact).is_some_and(|s| s.t == t) {
                self.next_contact += 1;
            }
        }
    }

    fn transition_ns(&self) -> Option<u64> {
        self.transitions.get(self.next_transition).map(|s| time_ns(s.t))
    }

    fn events_ns(&self) -> Option<u64> {
        match self.next_event.cmp(&self.impacts.len()) {
            std::cmp::Ordering::Less => Some(time_ns(self.impacts[self.next_event].t)),
            std::cmp::Ordering::Equal => Some(time_ns(self.end)),
            std::cmp::Ordering::Greater => None,
        }
    }
}

struct Log<'a> {
    result: &'a RunResult,
    scene: &'a Scene,
    options: &'a LogOptions,
    /// The lines logged (scene indices): the near ones.
    logged: &'a [usize],
    /// Per scene line, its place among the logged ones.
    slot: Vec<Option<usize>>,
    /// Lines screened out, and the margin they stay beyond (m).
    far: (usize, f64),
    /// The rate written at, within the budget.
    rate: Rate,
    /// Impacts each marker message carries: [`draw::CARRIED_IMPACTS`], fewer in a log of many impacts.
    carried: usize,
    sides: Vec<Side<'a>>,
    lines: Option<u16>,
    /// The moving lines' transforms (`None` without moving lines), one per moving line, reused.
    lines_tf: Option<u16>,
    line_transforms: FrameTransforms,
    log: Option<u16>,
    /// Body size (m) for markers, and arrow length per unit impulse (m / N s).
    size: f64,
    arrow_scale: f64,
    /// The difference message, reused; the sample's gaps to the logged lines and the gap differences, in f64
    /// before the messages take them.
    difference: Difference,
    logged_gaps: Vec<f64>,
    gap_difference: Vec<f64>,
}

/// A transform from the world to frame `child`, at t = 0 and the identity until set.
fn world_to(child: &str) -> FrameTransform {
    FrameTransform {
        timestamp: Some(timestamp(0)),
        parent_frame_id: WORLD.into(),
        child_frame_id: child.into(),
        translation: Some(xy(0.0, 0.0)),
        rotation: Some(about_z(0.0)),
    }
}

/// The transforms message of a side's body frame.
fn body_transform(child: &str) -> FrameTransforms {
    FrameTransforms { transforms: vec![world_to(child)] }
}

/// The first `cap` of a side's `items` (its impacts or its contact transitions), and the closing line that says
/// how many there were, when that is more.
fn first<'a, T>(items: &'a [T], cap: usize, side: &str, what: &str) -> (&'a [T], Option<(Level, String)>) {
    let n = items.len().min(cap);
    let note = (n < items.len()).then(|| {
        let text = format!(
            "{side}: {} {what}, the first {n} logged (as many as the scene's analytic.max_impacts); summary.json \
             counts them all",
            items.len()
        );
        (messages::LOG_WARNING, text)
    });
    (&items[..n], note)
}

fn analytic_side<'a>(kind: RunSide, run: &'a AnalyticRun, scene: &'a Scene, logged: &[usize]) -> Side<'a> {
    let name = kind.name();
    let cap = scene.analytic.max_impacts;
    let (transitions, more_transitions) = first(&run.contact.transitions, cap, name, "contact transitions");
    let mut closing = vec![(
        messages::LOG_INFO,
        format!(
            "{name} ({}, {} friction): {}, {} impacts",
            run.law.law.name(),
            run.law.friction.name(),
            run.termination,
            run.impacts.len()
        ),
    )];
    if !matches!(run.termination, crate::trace::Termination::Duration { .. }) {
        closing[0].0 = messages::LOG_WARNING;
    }
    closing.extend(more_transitions);
    Side {
        kind,
        frame: format!("{name}/body"),
        transform: body_transform(&format!("{name}/body")),
        state: BodyState::default(),
        impacts: &run.impacts,
        details: &[],
        sampler: None,
        next_event: 0,
        end: run.trajectory.end,
        closing,
        outline: draw::exact_outline(&scene.body.shape),
        outline_kind: format!("exact {}", scene.body.shape.kind()),
        ch: SideChannels::default(),
        contact: &run.contact.samples,
        transitions,
        next_contact: 0,
        contact_grid: None,
        next_transition: 0,
        on_grid: &[],
        contact_message: contact_message(kind, scene, logged),
    }
}

/// An empty contact message of `side` with one entry per logged line of `scene`.
fn contact_message(side: RunSide, scene: &Scene, logged: &[usize]) -> messages::Contact {
    let n = logged.len();
    messages::Contact {
        side: side.name().to_string(),
        obstacles: logged.iter().map(|&i| scene.obstacles[i].name.clone()).collect(),
        normal_force: vec![f32::NAN; n],
        tangential_force: vec![f32::NAN; n],
        slip_velocity: vec![f32::NAN; n],
        friction_work: vec![f32::NAN; n],
        ..messages::Contact::default()
    }
}

impl<'a> Log<'a> {
    /// The log of `result` with the lines `logged` (the near ones of `reach`), at the rate the budget allows.
    fn new(result: &'a RunResult, options: &'a LogOptions, reach: &Reach, logged: &'a [usize]) -> Self {
        let scene = &result.scene;
        let mut sides = vec![analytic_side(RunSide::Analytic, &result.analytic, scene, logged)];
        if !result.engines.is_empty() && result.reference.law != result.analytic.law {
            sides.push(analytic_side(RunSide::Reference, &result.reference, scene, logged));
        }
        for engine in &result.engines {
            let (e, kind) = (&engine.run, RunSide::Engine(engine.engine));
            let collision = &e.collision;
            let mut closing = vec![(
                messages::LOG_INFO,
                format!(
                    "{kind} ({}, dt = {} s): {} steps, {} impacts, max penetration {} m",
                    crate::engine::precision(engine.engine, scene),
                    scene.engine.dt,
                    e.steps,
                    e.impacts.len(),
                    crate::present::num(e.max_penetration)
                ),
            )];
            closing.extend(e.notes.iter().map(|w| (messages::LOG_WARNING, format!("{kind}: {w}"))));
            // The exact side's run ends at max_impacts; an engine's does not, so its log stops listing there.
            let cap = scene.analytic.max_impacts;
            let (impacts, more_impacts) = first(&e.impacts, cap, kind.name(), "impacts");
            let (transitions, more_transitions) =
                first(&e.contact.transitions, cap, kind.name(), "contact transitions");
            closing.extend(more_impacts.into_iter().chain(more_transitions));
            sides.push(Side {
                kind,
                frame: format!("{kind}/body"),
                transform: body_transform(&format!("{kind}/body")),
                state: BodyState::default(),
                impacts,
                details: &e.impact_details[..impacts.len().min(e.impact_details.len())],
                sampler: None,
                next_event: 0,
                end: e.final_state.t,
                closing,
                outline: draw::engine_outline(collision),
                outline_kind: format!("engine collision shape, {} vertices", collision.vertex_count()),
                ch: SideChannels::default(),
                contact: &e.contact.samples,
                transitions,
                next_contact: 0,
                contact_grid: None,
                next_transition: 0,
                on_grid: &engine.comparison.reference_on_engine_grid,
                contact_message: contact_message(kind, scene, logged),
            });
        }
        let rate = Self::budget(result, options, logged, &sides);
        let sampled = options.channels.scene || options.channels.plots;
        for side in &mut sides {
            let r = rate.rate_hz;
            side.sampler = sampled.then(|| match side.kind {
                RunSide::Analytic => Sampler::analytic(scene, &result.analytic.trajectory, r),
                RunSide::Reference => Sampler::analytic(scene, &result.reference.trajectory, r),
                RunSide::Engine(id) => {
                    let e = result.engine(id).expect("a logged engine ran");
                    Sampler::engine(scene, &e.run.samples, r)
                }
            });
            side.contact_grid = rate.contact_on_grid.then(|| Decimator::new(r));
            side.skip_to_grid();
        }
        let mut slot = vec![None; scene.obstacles.len()];
        for (k, &i) in logged.iter().enumerate() {
            slot[i] = Some(k);
        }
        let size = scene.body.shape.bounding_radius();
        let max_impulse =
            sides.iter().flat_map(|s| s.impacts.iter()).map(|r| r.lambda_n.hypot(r.lambda_h)).fold(0.0, f64::max);
        let arrow_scale = if max_impulse > 0.0 { size / max_impulse } else { 0.0 };
        let impacts: usize = sides.iter().map(|s| s.impacts.len()).sum();
        Log {
            result,
            scene,
            options,
            carried: draw::carried(impacts),
            logged,
            slot,
            far: (scene.obstacles.len() - logged.len(), reach.margin),
            rate,
            sides,
            lines: None,
            lines_tf: None,
            line_transforms: FrameTransforms {
                transforms: scene
                    .obstacles
                    .iter()
                    .filter(|l| l.is_moving())
                    .map(|l| world_to(&draw::line_frame(l)))
                    .collect(),
            },
            log: None,
            size,
            arrow_scale,
            difference: Difference::default(),
            logged_gaps: Vec::new(),
            gap_difference: Vec::new(),
        }
    }

    /// The rate within [`budget::MAX_SAMPLED_BYTES`] for these sides and lines.
    fn budget(result: &RunResult, options: &LogOptions, logged: &[usize], sides: &[Side]) -> Rate {
        let scene = &result.scene;
        let instants =
            |c: &[ContactSample]| c.windows(2).filter(|w| w[0].t != w[1].t).count() + usize::from(!c.is_empty());
        let costs: Vec<SideCost> = sides
            .iter()
            .map(|s| SideCost {
                side: s.kind,
                frame: &s.frame,
                contact_instants: instants(s.contact),
                steps: s.kind.engine().and_then(|id| result.engine(id)).map(|e| e.run.samples.len()),
            })
            .collect();
        let names: Vec<&str> = logged.iter().map(|&i| scene.obstacles[i].name.as_str()).collect();
        let frames: Vec<String> = scene.obstacles.iter().filter(|l| l.is_moving()).map(draw::line_frame).collect();
        let span = sides.iter().map(|s| s.end).fold(0.0, f64::max);
        budget::rate(&costs, &names, &frames, options.channels, span, options.rate_hz)
    }

    /// Registers every channel asked for, in a fixed order.
    fn register<W: Write>(&mut self, out: &mut Container<W>) {
        let g = self.options.channels;
        let mut schemas = BTreeMap::new();
        let rate = format!("{}", self.rate.rate_hz);
        if g.scene {
            self.lines = Some(add_channel(out, &mut schemas, "/scene/lines", names::SCENE_UPDATE, &[]));
            if self.scene.obstacles.iter().any(|l| l.is_moving()) {
                self.lines_tf = Some(add_channel(out, &mut schemas, "/scene/tf", names::FRAME_TRANSFORMS, &[]));
            }
        }
        if g.events {
            self.log = Some(add_channel(out, &mut schemas, "/log", names::LOG, &[]));
        }
        let lines = self.logged.iter().map(|&i| self.scene.obstacles[i].name.as_str()).collect::<Vec<_>>().join(", ");
        for side in &mut self.sides {
            let n = side.name();
            let who = [("side", n.to_string())];
            if g.scene {
                side.ch.body = Some(add_channel(out, &mut schemas, &format!("/{n}/body"), names::SCENE_UPDATE, &who));
                side.ch.tf = Some(add_channel(out, &mut schemas, &format!("/{n}/tf"), names::FRAME_TRANSFORMS, &who));
                side.ch.contacts =
                    Some(add_channel(out, &mut schemas, &format!("/{n}/contacts"), names::SCENE_UPDATE, &who));
            }
            if g.plots {
                let meta = [("side", n.to_string()), ("g_n", lines.clone()), ("rate_hz", rate.clone())];
                side.ch.state = Some(add_channel(out, &mut schemas, &format!("/{n}/state"), names::BODY_STATE, &meta));
                // Registered without persistent contact too (then empty), so that the layout's contact plot
                // finds its topics in every log.
                side.ch.contact = Some(add_channel(out, &mut schemas, &format!("/{n}/contact"), names::CONTACT, &who));
                if !side.kind.is_exact() {
                    side.ch.diff = Some(add_channel(
                        out,
                        &mut schemas,
                        &format!("/{n}/diff"),
                        names::DIFFERENCE,
                        &[
                            ("minuend", n.into()),
                            ("subtrahend", RunSide::Reference.name().into()),
                            ("g_n", lines.clone()),
                            ("rate_hz", rate.clone()),
                        ],
                    ));
                }
            }
            if g.events {
                side.ch.impacts = Some(add_channel(out, &mut schemas, &format!("/{n}/impacts"), names::IMPACT, &who));
            }
            if !(g.scene || g.events) {
                side.next_event = usize::MAX; // no event stream at all
            }
            if !g.events {
                side.next_transition = usize::MAX;
            }
        }
    }

    /// The metadata record and the scene-file attachment (in the data section before the first chunk).
    fn header<W: Write>(&self, file: &mut Container<W>) -> Result<(), McapError> {
        file.write_metadata(METADATA_NAME, &run_metadata(self))?;
        let scene = self.scene;
        if !scene.source_text.is_empty() {
            let name = scene.source.file_name().map_or("scene.toml".into(), |n| n.to_string_lossy().into_owned());
            file.attach(0, 0, &name, SCENE_MEDIA_TYPE, scene.source_text.as_bytes())?;
        }
        Ok(())
    }

    /// Merges the streams by log time.
    fn messages(&mut self, out: &mut Out) -> Result<(), McapError> {
        self.static_scene(out)?;
        // Each stream's next log time, recomputed only when that stream advances.
        let mut heads: Vec<[Option<u64>; 4]> =
            self.sides.iter().map(|side| Stream::ALL.map(|stream| side.next_ns(stream))).collect();
        loop {
            // (time, side, stream): the earliest, ties by side and then stream order.
            let mut best: Option<(u64, usize, Stream)> = None;
            for (i, side) in heads.iter().enumerate() {
                for (t, stream) in side.iter().zip(Stream::ALL) {
                    if let Some(t) = *t {
                        if best.is_none_or(|b| (t, i, stream) < b) {
                            best = Some((t, i, stream));
                        }
                    }
                }
            }
            let Some((_, i, stream)) = best else { return Ok(()) };
            match stream {
                Stream::Samples => self.sample(out, i)?,
                Stream::Events => self.event(out, i)?,
                Stream::Contact => self.contact_sample(out, i)?,
                Stream::Transitions => self.transition(out, i)?,
            }
            heads[i][stream as usize] = self.sides[i].next_ns(stream);
        }
    }

    /// At t = 0: the fixed lines and each side's body outline.
    fn static_scene(&self, out: &mut Out) -> Result<(), McapError> {
        if let (Some(ch), true) = (self.log, self.rate.thinned()) {
            // The budget is a limit, a power of ten, written as one (`{:e}`: 5e8).
            let text = format!(
                "log thinned to keep its sampled channels within {:e} bytes uncompressed: states at {} Hz (asked: {} \
                 Hz), persistent-contact samples at the same rate; summary.json has every number",
                budget::MAX_SAMPLED_BYTES,
                self.rate.rate_hz,
                self.rate.requested_hz
            );
            out.write(ch, 0, &log_line(0, messages::LOG_WARNING, text, "log"))?;
        }
        if let Some(ch) = self.lines {
            let (centre, half) = self.extent();
            out.write(ch, 0, &draw::lines_update(&self.scene.obstacles, centre, half))?;
        }
        for side in &self.sides {
            if let Some(ch) = side.ch.body {
                let update = draw::body_update(side.kind, &side.frame, &side.outline, self.size, &side.outline_kind);
                out.write(ch, 0, &update)?;
            }
        }
        Ok(())
    }

    /// Centre and half size of the region the body moves in (the analytic run's, and the engine's end).
    fn extent(&self) -> (Point2<f64>, f64) {
        let a = &self.result.analytic.trajectory;
        let mut pts: Vec<Point2<f64>> = (0..=64).map(|k| a.state_at(a.end * k as f64 / 64.0).position).collect();
        pts.extend(a.pieces.iter().map(|(_, s)| s.position));
        for e in &self.result.engines {
            pts.push(Point2::new(e.run.final_state.position[0], e.run.final_state.position[1]));
        }
        let (mut lo, mut hi) = (pts[0], pts[0]);
        for p in &pts {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let centre = nalgebra::center(&lo, &hi);
        let half = (0.5 * (hi - lo).norm() + 3.0 * self.size).max(5.0 * self.size);
        (centre, half)
    }

    fn sample(&mut self, out: &mut Out, i: usize) -> Result<(), McapError> {
        // Moving lines are moved by their frames' transforms, on the first side's sample times.
        if i == 0 {
            if let (Some(ch), Some(ns)) = (self.lines_tf, self.sides[0].sampler.as_ref().and_then(Sampler::peek_ns)) {
                let t = ns as f64 * 1e-9;
                let moving = self.scene.obstacles.iter().filter(|l| l.is_moving());
                for (tf, line) in self.line_transforms.transforms.iter_mut().zip(moving) {
                    let d = line.motion.displacement(t);
                    tf.timestamp = Some(timestamp(ns));
                    tf.translation = Some(xy(drawn(d.x), drawn(d.y)));
                }
                out.write(ch, ns, &self.line_transforms)?;
            }
        }
        let reference = &self.result.reference;
        let side = &mut self.sides[i];
        let sampler = side.sampler.as_mut().expect("a sampled side");
        let s: &StateSample = sampler.advance().expect("peeked");
        let (st, ns) = (s.state, time_ns(s.t));
        let gaps = &mut self.logged_gaps;
        gaps.clear();
        gaps.extend(self.logged.iter().map(|&i| s.gap(i)));
        if let Some(ch) = side.ch.tf {
            let tf = &mut side.transform.transforms[0];
            tf.timestamp = Some(timestamp(ns));
            tf.translation = Some(xy(drawn(st.position.x), drawn(st.position.y)));
            let q = about_z(st.angle);
            tf.rotation = Some(Quaternion { x: 0.0, y: 0.0, z: drawn(q.z), w: drawn(q.w) });
            out.write(ch, ns, &side.transform)?;
        }
        if let Some(ch) = side.ch.state {
            side.state.set(&st, s.kinetic_energy, s.potential_energy, gaps);
            out.write(ch, ns, &side.state)?;
        }
        if let Some(ch) = side.ch.diff {
            // Up to the reference's end only: past an accumulation point it has no motion to compare with.
            if s.t <= reference.trajectory.end + 1e-12 {
                // The reference at this engine sample, computed once upstream; the initial state has no entry
                // there, and needs none: both sides start from the scene's initial state.
                let on_grid = side.on_grid;
                let at = on_grid.binary_search_by(|r| r.t.total_cmp(&s.t)).ok().map(|k| &on_grid[k]);
                let difference = &mut self.gap_difference;
                difference.clear();
                let (r, rk, rp) = match at {
                    Some(r) => {
                        difference.extend(self.logged.iter().zip(gaps.iter()).map(|(&i, g)| g - r.gap(i)));
                        (r.state, r.kinetic_energy, r.potential_energy)
                    }
                    None => {
                        difference.extend(gaps.iter().map(|_| 0.0));
                        (st, s.kinetic_energy, s.potential_energy)
                    }
                };
                let msg = &mut self.difference;
                msg.set(&st, &r, s.kinetic_energy + s.potential_energy - rk - rp, difference);
                out.write(ch, ns, msg)?;
            }
        }
        Ok(())
    }

    /// The persistent-contact samples of one instant on `/<side>/contact`, every obstacle in one message.
    fn contact_sample(&mut self, out: &mut Out, i: usize) -> Result<(), McapError> {
        let side = &mut self.sides[i];
        let t = side.contact[side.next_contact].t;
        let msg = &mut side.contact_message;
        msg.timestamp = timestamp(time_ns(t));
        for v in [&mut msg.normal_force, &mut msg.tangential_force, &mut msg.slip_velocity, &mut msg.friction_work] {
            v.iter_mut().for_each(|x| *x = f32::NAN);
        }
        while let Some(s) = side.contact.get(side.next_contact).filter(|s| s.t == t) {
            // A line in contact is touched, so it is logged.
            if let Some(k) = self.slot[s.obstacle_index] {
                msg.normal_force[k] = plotted(s.normal_force);
                msg.tangential_force[k] = plotted(s.tangential_force);
                msg.slip_velocity[k] = plotted(s.slip_velocity);
                msg.friction_work[k] = plotted(s.friction_work);
            }
            side.next_contact += 1;
        }
        if let Some(ch) = side.ch.contact {
            out.write(ch, time_ns(t), &side.contact_message)?;
        }
        side.skip_to_grid();
        Ok(())
    }

    /// A contact transition as a `/log` line.
    fn transition(&mut self, out: &mut Out, i: usize) -> Result<(), McapError> {
        let side = &mut self.sides[i];
        let tr = &side.transitions[side.next_transition];
        side.next_transition += 1;
        let ns = time_ns(tr.t);
        if let Some(ch) = self.log {
            // To the nanosecond (`{:.9}`), the log's own time resolution: a viewer seeks to it.
            let text = format!("{}: {} on '{}' at t = {:.9} s", side.name(), tr.kind.name(), tr.obstacle, tr.t);
            out.write(ch, ns, &log_line(ns, messages::LOG_INFO, text, side.name()))?;
        }
        Ok(())
    }

    fn event(&mut self, out: &mut Out, i: usize) -> Result<(), McapError> {
        let log_ch = self.log;
        let side = &mut self.sides[i];
        let (kind, name) = (side.kind, side.name());
        let k = side.next_event;
        side.next_event += 1;
        if k == side.impacts.len() {
            if let Some(ch) = log_ch {
                let ns = time_ns(side.end);
                for (level, text) in &side.closing {
                    out.write(ch, ns, &log_line(ns, *level, text.clone(), name))?;
                }
            }
            return Ok(());
        }
        let r = &side.impacts[k];
        let ns = time_ns(r.t);
        if let Some(ch) = log_ch {
            let level = if r.notes.is_empty() { messages::LOG_INFO } else { messages::LOG_WARNING };
            out.write(ch, ns, &log_line(ns, level, impact_text(name, k, r), name))?;
        }
        if let Some(ch) = side.ch.impacts {
            let mut msg = messages::Impact::new(ns, name, k, r);
            if let Some(d) = side.details.get(k) {
                msg.gap_start = Some(d.gap_start);
                msg.penetration = Some(d.penetration);
                msg.window_steps = Some(d.steps as u32);
                msg.capped = Some(d.capped);
            }
            out.write(ch, ns, &msg)?;
        }
        if let Some(ch) = side.ch.contacts {
            let update = draw::impacts_update(kind, ns, &side.impacts[..=k], self.carried, self.arrow_scale, self.size);
            out.write(ch, ns, &update)?;
        }
        Ok(())
    }
}

/// One impact as a log line.
pub fn impact_text(side: &str, index: usize, r: &ImpactRecord) -> String {
    // Fixed decimals (not `present::number`): a log panel lists the impacts line under line, their numbers in
    // aligned columns, and the time to the microsecond seeks to the impact.
    let mut s = format!(
        "{side} impact {} on '{}' at t = {:.6} s: Lambda_N = {:.6} N s, Lambda_H = {:.6} N s, g_N {:.4} -> {:.4} m/s, \
         g_H {:.4} -> {:.4} m/s, dT = {:.6} J, {}",
        index + 1,
        r.obstacle,
        r.t,
        r.lambda_n,
        r.lambda_h,
        r.g_na,
        r.g_ne,
        r.g_ha,
        r.g_he,
        r.delta_energy,
        r.regime
    );
    for w in &r.notes {
        s.push_str("; note: ");
        s.push_str(&w.to_string());
    }
    s
}

/// The metadata record: versions, the scene's identity and settings, the reference law and the log options.
fn run_metadata(log: &Log) -> BTreeMap<String, String> {
    let (r, options, sides) = (log.result, log.options, &log.sides);
    let sc = &r.scene;
    let mut m = BTreeMap::new();
    let mut put = |k: &str, v: String| {
        m.insert(k.to_string(), v);
    };
    put("harness_version", env!("CARGO_PKG_VERSION").into());
    for e in &r.engines {
        put(&format!("{}.version", e.engine), crate::engine::version(e.engine).into());
    }
    put("foxglove_sdk_version", messages::FOXGLOVE_SDK_VERSION.into());
    put("scene", sc.name.clone());
    put("scene_description", sc.description.clone());
    put("scene_file", sc.source.display().to_string());
    put("scene_sha256", sc.source_hash());
    put("duration", sc.duration.to_string());
    put("gravity", format!("[{}, {}]", sc.gravity.x, sc.gravity.y));
    put("body.mass", sc.body.mass.to_string());
    put("body.inertia", sc.body.inertia.to_string());
    put("body.shape", sc.body.shape.kind().into());
    put("obstacles", sc.obstacles.iter().map(|l| l.name.as_str()).collect::<Vec<_>>().join(", "));
    for (prefix, law) in [("contact", &r.analytic.law), ("reference", &r.reference.law)] {
        put(&format!("{prefix}.law"), law.law.name().into());
        put(&format!("{prefix}.friction"), law.friction.name().into());
        put(&format!("{prefix}.restitution"), law.restitution.to_string());
        put(&format!("{prefix}.mu"), law.mu.to_string());
    }
    let flight = serde_json::to_value(sc.analytic.flight).ok();
    put("analytic.flight", flight.as_ref().and_then(|v| v.as_str()).unwrap_or_default().to_string());
    put("analytic.termination", r.analytic.termination.to_string());
    if let Ok(serde_json::Value::Object(engine)) = serde_json::to_value(&sc.engine) {
        for (k, v) in engine {
            let text = match &v {
                serde_json::Value::String(s) => s.clone(),
                serde_json::Value::Number(n) if n.is_f64() => n.as_f64().unwrap_or(f64::NAN).to_string(),
                other => other.to_string(),
            };
            put(&format!("engine.{k}"), text);
        }
    }
    for e in &r.engines {
        put(&format!("{}.steps", e.engine), e.run.steps.to_string());
    }
    put("log.rate_hz", log.rate.rate_hz.to_string());
    put("log.rate_hz_requested", log.rate.requested_hz.to_string());
    put("log.contact_on_grid", log.rate.contact_on_grid.to_string());
    put("log.lines", log.logged.iter().map(|&i| sc.obstacles[i].name.as_str()).collect::<Vec<_>>().join(", "));
    let (far, margin) = log.far;
    put(
        "log.lines_screened_out",
        format!("{far} lines never within {margin} m (the body's bounding radius) of the body on any side"),
    );
    put("log.channels", options.channels.to_string());
    put("log.compression", options.compression.to_string());
    put("log.encoding", messages::MESSAGE_ENCODING.into());
    put("log.sides", sides.iter().map(|s| s.name()).collect::<Vec<_>>().join(","));
    put("log.time", "log_time = publish_time = simulated time since t = 0, in ns".into());
    m
}
