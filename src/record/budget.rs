//! How many bytes the log's sampled channels may take, and the logging rate that keeps them there.
//!
//! The channels at the logging rate (each side's transform, state and difference, the moving lines' transforms)
//! and the persistent-contact samples grow with the rate, the length of the run, the sides and the lines logged.
//! Their bytes are bounded by [`MAX_SAMPLED_BYTES`], counted uncompressed (chunk compression only makes them
//! smaller): each message is costed by encoding the largest one its channel can carry in this run (every field
//! set, the latest timestamp), with its record header and message-index entry. A run that fits is logged as
//! asked. One that does not has its contact samples kept only on the logging grid (one instant per period, as
//! the engine's steps are), and if it still does not fit, its rate is lowered, never raised, until it does. The
//! log says so in its metadata (`log.rate_hz` beside `log.rate_hz_requested`, `log.contact_on_grid`) and in a
//! warning line at t = 0.

use foxglove::messages::{FrameTransform, FrameTransforms, Quaternion};
use foxglove::Encode;

use super::messages::{self, Timestamp};
use super::scene::WORLD;
use super::Channels;
use crate::model::Side;

/// Bytes of the sampled channels at most, uncompressed. With zstd (the default) a log of a few lines is 3 to 5
/// times smaller; the values of a hundred lines near the body compress less (1.4 times in a cage of 100 lines).
/// With the events and the summary, this keeps every valid scene's outputs within 300 MB whatever the options.
pub const MAX_SAMPLED_BYTES: f64 = 1e8;

/// Bytes a message costs beyond its encoding: its MCAP record header (opcode 1, length 8, channel 2, sequence 4,
/// log and publish time 8 + 8) and its entry in the chunk's message index (time 8, offset 8).
pub const MESSAGE_OVERHEAD: usize = 31 + 16;

/// One side as the budget sees it.
pub struct SideCost<'a> {
    /// Which side.
    pub side: Side,
    /// Its body frame (`SIDE/body`).
    pub frame: &'a str,
    /// Its persistent-contact instants (one contact message each).
    pub contact_instants: usize,
    /// An engine's steps (its samples are its steps, decimated to the rate); `None` for an exact side.
    pub steps: Option<usize>,
}

/// What the log of a run holds at the rate: the rate written at and whether the contact samples are thinned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rate {
    /// Asked for (Hz): `--log-rate`, the scene's `[log] rate_hz`, or the default.
    pub requested_hz: f64,
    /// Written at (Hz), at most `requested_hz`.
    pub rate_hz: f64,
    /// Whether the contact samples are kept only on the logging grid (else every one is logged).
    pub contact_on_grid: bool,
    /// Bytes of the sampled channels at most (uncompressed), within [`MAX_SAMPLED_BYTES`].
    pub bytes: f64,
}

impl Rate {
    /// Whether the budget thinned the log: a lower rate, or contact samples on the grid only.
    pub fn thinned(&self) -> bool {
        self.rate_hz < self.requested_hz || self.contact_on_grid
    }
}

/// The largest value of a timestamp up to `end_ns` (the nanoseconds at their widest varint).
fn latest(end_ns: u64) -> Timestamp {
    Timestamp::new((end_ns / 1_000_000_000) as u32, 999_999_999)
}

/// Encoded bytes of `m` plus its record overhead.
fn cost<T: Encode>(m: &T) -> f64 {
    let mut buf = Vec::new();
    m.encode(&mut buf).unwrap_or_else(|e| panic!("encoding a message into memory: {e}"));
    (buf.len() + MESSAGE_OVERHEAD) as f64
}

/// A transform to `child` with every field set, at the latest time.
fn transform(child: &str, end_ns: u64) -> FrameTransform {
    FrameTransform {
        timestamp: Some(latest(end_ns)),
        parent_frame_id: WORLD.into(),
        child_frame_id: child.into(),
        translation: Some(foxglove::messages::Vector3 { x: 1.5, y: -2.5, z: 0.0 }),
        rotation: Some(Quaternion { x: 0.0, y: 0.0, z: 0.5, w: 0.75 }),
    }
}

/// Bytes of one side's sampled messages at one instant at most: its transform (scene group), its state and, for
/// an engine, its difference (plots), with gaps to `k` lines.
fn sample_bytes(s: &SideCost, k: usize, channels: Channels, end_ns: u64) -> f64 {
    let mut bytes = 0.0;
    if channels.scene {
        bytes += cost(&FrameTransforms { transforms: vec![transform(s.frame, end_ns)] });
    }
    if channels.plots {
        let g_n = vec![1.5f32; k];
        let v = 1.5;
        bytes += cost(&messages::BodyState {
            x: v,
            y: v,
            angle: v,
            vx: v,
            vy: v,
            omega: v,
            kinetic_energy: v,
            potential_energy: v,
            total_energy: v,
            g_n: g_n.clone(),
        });
        if !s.side.is_exact() {
            bytes += cost(&messages::Difference {
                position_error: v,
                dx: v,
                dy: v,
                angle: v,
                vx: v,
                vy: v,
                omega: v,
                total_energy: v,
                g_n,
            });
        }
    }
    bytes
}

/// Bytes of one contact message of side `s` at most, with the lines `lines` (plots group).
fn contact_bytes(s: &SideCost, lines: &[&str], channels: Channels, end_ns: u64) -> f64 {
    if !channels.plots {
        return 0.0;
    }
    let values = vec![1.5f32; lines.len()];
    cost(&messages::Contact {
        timestamp: latest(end_ns),
        side: s.side.name().to_string(),
        obstacles: lines.iter().map(|l| l.to_string()).collect(),
        normal_force: values.clone(),
        tangential_force: values.clone(),
        slip_velocity: values.clone(),
        friction_work: values,
    })
}

/// The rate and contact thinning for a log of `span` seconds of `sides`, logging the lines `lines` (names) and
/// moving the lines drawn in `frames` (scene group, with the first side's samples), asked for at `requested` Hz:
/// as asked if it fits [`MAX_SAMPLED_BYTES`], else contact samples on the grid, and the rate as high as fits.
pub fn rate(
    sides: &[SideCost],
    lines: &[&str],
    frames: &[String],
    channels: Channels,
    span: f64,
    requested: f64,
) -> Rate {
    let end_ns = super::messages::time_ns(span);
    let moving = if channels.scene && !frames.is_empty() {
        cost(&FrameTransforms { transforms: frames.iter().map(|f| transform(f, end_ns)).collect() })
    } else {
        0.0
    };
    let costs: Vec<(f64, f64)> = sides
        .iter()
        .map(|s| (sample_bytes(s, lines.len(), channels, end_ns), contact_bytes(s, lines, channels, end_ns)))
        .collect();
    // The bytes at `rate`: each side logs at most span * rate + 1 instants (an engine no more than its steps + 1),
    // and its contact instants all, or on the grid at most one per logged instant.
    let total = |rate: f64, on_grid: bool| -> f64 {
        let mut bytes = 0.0;
        for (k, (s, (sample, contact))) in sides.iter().zip(&costs).enumerate() {
            let grid = span * rate;
            let samples = s.steps.map_or(grid, |n| grid.min(n as f64)) + 1.0;
            let contacts = s.contact_instants as f64;
            bytes += samples * (sample + if k == 0 { moving } else { 0.0 });
            bytes += contact * if on_grid { contacts.min(samples) } else { contacts };
        }
        bytes
    };
    let asked = |contact_on_grid, rate_hz, bytes| Rate { requested_hz: requested, rate_hz, contact_on_grid, bytes };
    for on_grid in [false, true] {
        let bytes = total(requested, on_grid);
        if bytes <= MAX_SAMPLED_BYTES {
            return asked(on_grid, requested, bytes);
        }
    }
    // The bytes grow with the rate: bisect for the highest rate that fits (at rate 0 one instant a side does).
    let (mut lo, mut hi) = (0.0, requested);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if total(mid, true) <= MAX_SAMPLED_BYTES {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    asked(true, lo, total(lo, true))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::EngineId;

    fn sides(contact: usize) -> [SideCost<'static>; 2] {
        [
            SideCost { side: Side::Analytic, frame: "analytic/body", contact_instants: contact, steps: None },
            SideCost {
                side: Side::Engine(EngineId::Rapier2d),
                frame: "rapier2d/body",
                contact_instants: contact,
                steps: Some(10_000_000),
            },
        ]
    }

    #[test]
    fn a_short_run_is_logged_as_asked() {
        let r = rate(&sides(3000), &["floor"], &[], Channels::ALL, 12.0, 1000.0);
        println!("{r:?}");
        assert!(!r.thinned() && r.bytes < MAX_SAMPLED_BYTES);
        assert_eq!(rate(&sides(0), &["floor"], &[], Channels::NONE, 12.0, 1000.0).bytes, 0.0);
    }

    #[test]
    fn a_long_run_is_thinned_to_fit_and_never_raised() {
        let one = rate(&sides(0), &["floor"], &[], Channels::ALL, 1e4, 1e4);
        let many = rate(&sides(1_000_000), &["a-line"; 100], &[], Channels::ALL, 1e4, 1e4);
        println!("10 kHz over 10^4 s: one line {one:?}; 100 lines in contact {many:?}");
        for r in [one, many] {
            assert!(r.rate_hz < 1e4 && r.contact_on_grid && r.bytes <= MAX_SAMPLED_BYTES * (1.0 + 1e-12), "{r:?}");
        }
        assert!(many.rate_hz < one.rate_hz / 10.0, "each line costs a gap, a gap difference and four contact values");
        // Contact alone too dense: kept on the grid, the rate as asked.
        let dense = rate(&sides(10_000_000), &["floor"], &[], Channels::ALL, 10.0, 1000.0);
        println!("{dense:?}");
        assert!(dense.contact_on_grid && dense.rate_hz == 1000.0);
    }
}
