//! Direct JSON encoding of the messages written at the logging rate (transforms, states, differences).
//!
//! These are most of a log's messages; writing their JSON straight into the buffer, with serde_json's own
//! number formatting, skips the general serializer's per-field work. The output is byte for byte what
//! `serde_json::to_writer` gives for the serde types of [`super::schema`] (the tests check it), so the types
//! and their generated schemas stay the single definition.

use serde_json::ser::{CompactFormatter, Formatter};

use super::schema::{BodyState, Difference, Quaternion, Time, Vector3};

#[inline]
fn num(buf: &mut Vec<u8>, x: f64) {
    if x == 0.0 && x.is_sign_positive() {
        buf.extend_from_slice(b"0.0"); // frequent (z, rotation axes): as serde_json writes it, without formatting
    } else if x.is_finite() {
        CompactFormatter.write_f64(buf, x).expect("writing to a Vec");
    } else {
        buf.extend_from_slice(b"null"); // as serde_json writes NaN and infinities
    }
}

#[inline]
fn int(buf: &mut Vec<u8>, x: u32) {
    CompactFormatter.write_u32(buf, x).expect("writing to a Vec");
}

#[inline]
fn field(buf: &mut Vec<u8>, key: &[u8], x: f64) {
    buf.extend_from_slice(key);
    num(buf, x);
}

fn array(buf: &mut Vec<u8>, xs: &[f64]) {
    buf.push(b'[');
    for (i, &x) in xs.iter().enumerate() {
        if i > 0 {
            buf.push(b',');
        }
        num(buf, x);
    }
    buf.push(b']');
}

/// A `foxglove.FrameTransforms` holding one transform between two fixed frames.
pub struct Transform {
    /// `{"transforms":[{"timestamp":` and, after the time, `,"parent_frame_id":...,"child_frame_id":...`.
    head: &'static [u8],
    frames: Vec<u8>,
}

impl Transform {
    pub fn new(parent: &str, child: &str) -> Transform {
        let mut frames = b",\"parent_frame_id\":".to_vec();
        serde_json::to_writer(&mut frames, parent).expect("a string serializes");
        frames.extend_from_slice(b",\"child_frame_id\":");
        serde_json::to_writer(&mut frames, child).expect("a string serializes");
        Transform { head: b"{\"transforms\":[{\"timestamp\":", frames }
    }

    pub fn write(&self, buf: &mut Vec<u8>, time: Time, t: Vector3, q: Quaternion) {
        buf.extend_from_slice(self.head);
        buf.extend_from_slice(b"{\"sec\":");
        int(buf, time.sec);
        buf.extend_from_slice(b",\"nsec\":");
        int(buf, time.nsec);
        buf.push(b'}');
        buf.extend_from_slice(&self.frames);
        field(buf, b",\"translation\":{\"x\":", t.x);
        field(buf, b",\"y\":", t.y);
        field(buf, b",\"z\":", t.z);
        field(buf, b"},\"rotation\":{\"x\":", q.x);
        field(buf, b",\"y\":", q.y);
        field(buf, b",\"z\":", q.z);
        field(buf, b",\"w\":", q.w);
        buf.extend_from_slice(b"}}]}");
    }
}

pub fn body_state(buf: &mut Vec<u8>, m: &BodyState) {
    field(buf, b"{\"x\":", m.x);
    field(buf, b",\"y\":", m.y);
    field(buf, b",\"angle\":", m.angle);
    field(buf, b",\"vx\":", m.vx);
    field(buf, b",\"vy\":", m.vy);
    field(buf, b",\"omega\":", m.omega);
    field(buf, b",\"kinetic_energy\":", m.kinetic_energy);
    field(buf, b",\"potential_energy\":", m.potential_energy);
    field(buf, b",\"total_energy\":", m.total_energy);
    buf.extend_from_slice(b",\"g_n\":");
    array(buf, m.g_n);
    buf.push(b'}');
}

pub fn difference(buf: &mut Vec<u8>, m: &Difference) {
    field(buf, b"{\"position_error\":", m.position_error);
    field(buf, b",\"dx\":", m.dx);
    field(buf, b",\"dy\":", m.dy);
    field(buf, b",\"angle\":", m.angle);
    field(buf, b",\"vx\":", m.vx);
    field(buf, b",\"vy\":", m.vy);
    field(buf, b",\"omega\":", m.omega);
    field(buf, b",\"total_energy\":", m.total_energy);
    buf.extend_from_slice(b",\"g_n\":");
    array(buf, m.g_n);
    buf.push(b'}');
}

#[cfg(test)]
mod tests {
    use super::super::schema::{xy, FrameTransform, FrameTransforms};
    use super::*;

    /// Awkward numbers: zero and negative zero, tiny and huge, integers, non-finite (written as null).
    const VALUES: [f64; 12] =
        [0.0, -0.0, 1.0, -2.5, 0.1, 1e-300, -3.4e200, 5e-324, 123456789.123, f64::NAN, f64::INFINITY, 0.3];

    fn pick(i: usize) -> f64 {
        VALUES[i % VALUES.len()] * if i.is_multiple_of(7) { -1.0 } else { 1.0 } + (i / VALUES.len()) as f64 * 0.017
    }

    #[test]
    fn same_bytes_as_serde_json() {
        for k in 0..200 {
            let v = |j: usize| pick(k * 13 + j);
            let gaps: Vec<f64> = (0..k % 4).map(|j| v(20 + j)).collect();
            let s = BodyState {
                x: v(0),
                y: v(1),
                angle: v(2),
                vx: v(3),
                vy: v(4),
                omega: v(5),
                kinetic_energy: v(6),
                potential_energy: v(7),
                total_energy: v(8),
                g_n: &gaps,
            };
            let mut fast = Vec::new();
            body_state(&mut fast, &s);
            assert_eq!(String::from_utf8(fast).unwrap(), serde_json::to_string(&s).unwrap());

            let d = Difference {
                position_error: v(10),
                dx: v(11),
                dy: v(12),
                angle: v(13),
                vx: v(14),
                vy: v(15),
                omega: v(16),
                total_energy: v(18),
                g_n: &gaps,
            };
            let mut fast = Vec::new();
            difference(&mut fast, &d);
            assert_eq!(String::from_utf8(fast).unwrap(), serde_json::to_string(&d).unwrap());

            let time = Time { sec: (k * 7919) as u32, nsec: (k * 104_729) as u32 % 1_000_000_000 };
            let (t, q) = (xy(v(19), v(20)), Quaternion::about_z(v(21)));
            let child = if k % 2 == 0 { "analytic/body" } else { "engine \"body\"" };
            let mut fast = Vec::new();
            Transform::new("world", child).write(&mut fast, time, t, q);
            let msg = FrameTransforms {
                transforms: vec![FrameTransform {
                    timestamp: time,
                    parent_frame_id: "world",
                    child_frame_id: child,
                    translation: t,
                    rotation: q,
                }],
            };
            assert_eq!(String::from_utf8(fast).unwrap(), serde_json::to_string(&msg).unwrap());
        }
    }
}
