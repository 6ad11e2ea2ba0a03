//! The run log: both simulations of a run in one MCAP file, for Foxglove and for scripts.
//!
//! One file per run, protobuf messages with their schemas ([`messages`]), log time = publish time =
//! simulated time since t = 0 (ns), messages in log-time order. `SIDE` is `analytic` (the scene's own law),
//! `reference` (the like-for-like Newton + Coulomb run the engines are compared with; logged only when its law
//! differs from the scene's) and each engine that ran, by name (`rapier2d`, `box2d`).
//!
//! | group | topic | schema | when |
//! |---|---|---|---|
//! | scene | `/scene/lines` | `foxglove.SceneUpdate` | once, t = 0: the lines (a moving one in its frame `lines/NAME`) |
//! | scene | `/scene/tf` | `foxglove.FrameTransforms` | at the rate, with moving lines only: `world` -> `lines/NAME` |
//! | scene | `/SIDE/body` | `foxglove.SceneUpdate` | once, t = 0: the outline in frame `SIDE/body` |
//! | scene | `/SIDE/tf` | `foxglove.FrameTransforms` | at the rate: `world` -> `SIDE/body` |
//! | scene | `/SIDE/contacts` | `foxglove.SceneUpdate` | each impact: contact point and impulse arrow of it and of the latest ones before it (at most `CARRIED_IMPACTS`, fewer in a log of many impacts) |
//! | plots | `/SIDE/state` | `xcheck.BodyState` | at the rate: pose, velocities, energies, `g_n[I]` to logged line I |
//! | plots | `/SIDE/contact` | `xcheck.Contact` | each persistent-contact sample: one message, arrays indexed by logged line |
//! | plots | `/ENGINE/diff` | `xcheck.Difference` | each logged sample of that engine: engine minus reference |
//! | events | `/log` | `foxglove.Log` | each impact of each side, and each side's closing lines |
//! | events | `/SIDE/impacts` | `xcheck.Impact` | each impact: the summary's impact keys |
//!
//! Also a Metadata record `xcheck.run` (versions, scene hash, settings, log options) and the scene file as an
//! Attachment. The logged lines are those near the body (`sides::Reach`): the values with one entry per line
//! carry those only, named in the channels' `g_n` metadata and in `log.lines`. The log is bounded whatever the
//! scene: its sampled channels within `budget::MAX_SAMPLED_BYTES` (the rate lowered, contact samples put on the
//! grid, where a run would exceed it), each side's first `analytic.max_impacts` impacts and transitions. "At the rate": the analytic sides are sampled exactly at `k / rate_hz`; the engine's steps are
//! decimated to it (see `sample`). The 3D scene is drawn once (lines, outlines in the bodies' own frames)
//! and moved by the transforms; markers appear at impacts and stay. The numbers at the rate are f32, the
//! poses rounded to f32 ([`messages::plotted`], [`messages::drawn`]); impacts are f64.
//!
//! - [`messages`]: the message types (the Foxglove SDK's and this project's) and their protobuf schemas;
//! - `sample`: each side on the logging grid; `scene`: what the 3D panel draws; `budget`: the rate the log's
//!   byte budget allows;
//! - `writer`: the log (merge by log time, metadata, attachment, atomic replacement); `container`: the
//!   MCAP framing (chunks, indexes, summary, CRCs, compression);
//! - `framing`: the framing read back, every length and offset of a log checked against what holds it;
//! - [`inspect()`]: what a file holds, after checking it is whole.

mod budget;
mod container;
mod framing;
mod inspect;
pub mod messages;
mod sample;
mod scene;
mod writer;

use std::fmt;
use std::path::PathBuf;
use std::str::FromStr;

pub use budget::MAX_SAMPLED_BYTES;
pub use inspect::inspect;
pub use scene::CARRIED_IMPACTS;
pub use writer::{write_run, write_to, METADATA_NAME};

/// A group of channels, for `--log-channels scene,plots,events`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, clap::ValueEnum)]
pub enum ChannelGroup {
    /// What the 3D panel draws: lines, bodies, transforms, contacts.
    Scene,
    /// Numbers to plot: states, energies, gaps, engine-minus-reference.
    Plots,
    /// Impacts and closing lines: log lines and structured impact messages.
    Events,
}

/// Which groups of channels to write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Channels {
    /// The scene drawn in 3D: lines, bodies, their transforms, impact markers.
    pub scene: bool,
    /// The plotted series: body states, differences, contact forces.
    pub plots: bool,
    /// Impacts and closing lines: log lines and structured impact messages.
    pub events: bool,
}

impl Channels {
    /// Every group.
    pub const ALL: Channels = Channels { scene: true, plots: true, events: true };
    /// No group (no log is written).
    pub const NONE: Channels = Channels { scene: false, plots: false, events: false };

    /// Exactly the groups listed.
    pub fn only(groups: &[ChannelGroup]) -> Channels {
        let has = |g| groups.contains(&g);
        Channels { scene: has(ChannelGroup::Scene), plots: has(ChannelGroup::Plots), events: has(ChannelGroup::Events) }
    }
}

impl Default for Channels {
    fn default() -> Self {
        Channels::ALL
    }
}

impl fmt::Display for Channels {
    /// `scene,plots,events` (the groups on), or `none`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let on: Vec<&str> = [(self.scene, "scene"), (self.plots, "plots"), (self.events, "events")]
            .into_iter()
            .filter_map(|(on, name)| on.then_some(name))
            .collect();
        f.write_str(if on.is_empty() { "none".to_string() } else { on.join(",") }.as_str())
    }
}

impl FromStr for Channels {
    type Err = String;

    /// `all`, `none`, or a comma-separated list of `scene`, `plots`, `events`.
    fn from_str(s: &str) -> Result<Channels, String> {
        match s.trim() {
            "all" => return Ok(Channels::ALL),
            "none" | "" => return Ok(Channels::NONE),
            _ => {}
        }
        let mut groups = Vec::new();
        for part in s.split(',').map(str::trim) {
            groups.push(
                <ChannelGroup as clap::ValueEnum>::from_str(part, true).map_err(|_| {
                    format!("unknown channel group '{part}' (expected scene, plots, events, all or none)")
                })?,
            );
        }
        Ok(Channels::only(&groups))
    }
}

/// How the chunks of a log are compressed.
///
/// Zstandard by default, as the MCAP tooling and the Foxglove SDK write their chunks: at 1 kHz it makes the log
/// 2.3-3.5 times smaller than uncompressed (the suite's logs 13.7 MB instead of 35.8 MB) for 0.1 s more of the
/// suite's 1.1 s wall time; logging costs 0.1-0.8 times the CPU time of the engine runs it logs, against
/// 0.04-0.4 uncompressed (`benches/mcap_logging.rs`, docs/foxglove.md). lz4 costs as much and is 1.3 times
/// larger. Foxglove and the `mcap` readers read all three.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Compression {
    /// Chunks stored as they are.
    None,
    /// LZ4 frames.
    Lz4,
    /// Zstandard frames, level 1 (the default).
    #[default]
    Zstd,
}

impl fmt::Display for Compression {
    /// `none`, `lz4` or `zstd`, as on the command line.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Compression::None => "none",
            Compression::Lz4 => "lz4",
            Compression::Zstd => "zstd",
        })
    }
}

/// How a run is logged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogOptions {
    /// Samples per second of simulated time (the analytic side exactly on this grid, the engine's steps
    /// decimated to it).
    pub rate_hz: f64,
    /// The groups of channels written.
    pub channels: Channels,
    /// Chunk compression.
    pub compression: Compression,
}

/// The default logging rate (Hz).
pub const DEFAULT_RATE_HZ: f64 = 1000.0;

impl Default for LogOptions {
    fn default() -> Self {
        LogOptions { rate_hz: DEFAULT_RATE_HZ, channels: Channels::ALL, compression: Compression::default() }
    }
}

impl LogOptions {
    /// Why these options cannot be used, if they cannot.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.rate_hz.is_finite() && self.rate_hz > 0.0) {
            return Err(format!("log rate must be a positive number of Hz, got {}", self.rate_hz));
        }
        Ok(())
    }
}

/// What [`write_run`] wrote.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WriteStats {
    /// Messages written.
    pub messages: usize,
    /// Channels registered.
    pub channels: usize,
    /// Size of the file (bytes).
    pub bytes: u64,
}

/// A log that could not be written or read; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file could not be created, written or moved into place.
    #[error("{}: {doing}: {cause}", path.display())]
    Io {
        /// The log.
        path: PathBuf,
        /// What was being done.
        doing: &'static str,
        /// The I/O error.
        cause: std::io::Error,
    },
    /// The MCAP writer or reader failed.
    #[error("{}: writing MCAP: {}", path.display(), describe(cause))]
    Mcap {
        /// The log.
        path: PathBuf,
        /// The mcap error.
        cause: mcap::McapError,
    },
    /// Bad log options, or a file that is not a valid log (`inspect`).
    #[error("{}: {detail}", path.display())]
    Invalid {
        /// The log.
        path: PathBuf,
        /// What is wrong.
        detail: String,
    },
}

/// An mcap error with the I/O error inside it, if any (its own message leaves that out).
fn describe(e: &mcap::McapError) -> String {
    match e {
        mcap::McapError::Io(io) => format!("{e}: {io}"),
        other => other.to_string(),
    }
}

impl RecordError {
    /// The file concerned.
    pub fn path(&self) -> &std::path::Path {
        match self {
            RecordError::Io { path, .. } | RecordError::Mcap { path, .. } | RecordError::Invalid { path, .. } => path,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channel_groups_parse_and_print() {
        assert_eq!("all".parse::<Channels>().unwrap(), Channels::ALL);
        assert_eq!("none".parse::<Channels>().unwrap(), Channels::NONE);
        let c: Channels = "plots, events".parse().unwrap();
        assert_eq!(c, Channels { scene: false, plots: true, events: true });
        assert_eq!(c.to_string(), "plots,events");
        assert_eq!(Channels::NONE.to_string(), "none");
        assert!("plot".parse::<Channels>().unwrap_err().contains("unknown channel group 'plot'"));
    }

    #[test]
    fn errors_name_the_file_and_the_cause() {
        let e = RecordError::Mcap {
            path: "out/run.mcap".into(),
            cause: mcap::McapError::Io(std::io::Error::other("No space left on device")),
        };
        assert_eq!(
            e.to_string(),
            "out/run.mcap: writing MCAP: I/O error from writing, or reading a compression stream: No space left on device"
        );
        assert_eq!(e.path(), std::path::Path::new("out/run.mcap"));
    }

    #[test]
    fn rate_is_validated() {
        assert!(LogOptions::default().validate().is_ok());
        for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(LogOptions { rate_hz: r, ..LogOptions::default() }.validate().is_err());
        }
    }
}
