//! The messages of a run log and their schemas, protobuf throughout.
//!
//! Two families:
//!
//! - `foxglove.*`: the official Foxglove types that its panels recognise by schema name (3D scene, transforms,
//!   log lines), as the Foxglove SDK ships them ([`foxglove::messages`]) with their official descriptors;
//! - `xcheck.*`: this project's numeric and event messages, defined here as Rust types whose protobuf
//!   encoding and schema the SDK derives (`#[derive(foxglove::Encode)]`); flat, so that a plot panel addresses
//!   each number by path (`/analytic/state.total_energy`).
//!
//! The derive names a type's package after the type (`bodystate.BodyState`); [`schema`] moves each of ours into
//! the package `xcheck` so that the schema names say whose they are. A derived schema gives fields numbers in
//! declaration order: append new fields at the end of a type.

use std::borrow::Cow;

use foxglove::messages as fg;
use foxglove::prost_types;
use foxglove::{Encode, Schema};
use prost::Message as _;

use crate::trace::ImpactRecord;

pub use foxglove::messages::Timestamp;

/// The Foxglove SDK release the messages and schemas come from (`foxglove` in Cargo.toml; a test checks).
pub const FOXGLOVE_SDK_VERSION: &str = "0.30";

/// Simulated time (s) to log time (ns), rounded to the nanosecond (negative times clamp to 0).
pub fn time_ns(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

/// Log time (ns) as a protobuf timestamp; the runs are far shorter than the 136 years a `u32` of seconds holds.
pub fn timestamp(ns: u64) -> Timestamp {
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

/// Rotation by `angle` (rad) about the z axis, `(0, 0, sin(angle/2), cos(angle/2))`.
pub fn about_z(angle: f64) -> fg::Quaternion {
    let (s, c) = (0.5 * angle).sin_cos();
    fg::Quaternion { x: 0.0, y: 0.0, z: s, w: c }
}

/// A point in the x-y plane (z = 0 throughout: the scenes are planar).
pub fn xy(x: f64, y: f64) -> fg::Vector3 {
    fg::Vector3 { x, y, z: 0.0 }
}

/// A number computed in f64, as the sampled channels carry it: rounded to the nearest f32.
///
/// The channels at the logging rate (states, differences, contact forces) are for plots, where 7 significant
/// digits (a relative step of 6e-8) are finer than any panel shows; every difference is taken in f64 before
/// it is rounded, so a small difference keeps its own 7 digits. f32 fields take half the bytes of f64 ones
/// and, once compressed, about 55 % (measured on the paper scene; see README). The exact values are in
/// `summary.json`; impacts are logged in f64.
pub fn plotted(x: f64) -> f32 {
    x as f32
}

/// A coordinate of a 3D-panel pose, rounded to f32 precision (kept in the official f64 field): the panel draws
/// in f32 (WebGL), so nothing visible changes, while the low 29 bits of each number become zeros that the
/// chunk compression removes.
pub fn drawn(x: f64) -> f64 {
    x as f32 as f64
}

/// `xcheck.BodyState`: the body's state, energies and gaps at one instant of one side (at the log time), in
/// f32 ([`plotted`]).
#[derive(Clone, Debug, Default, PartialEq, Encode)]
pub struct BodyState {
    /// Centre of mass, x (m).
    pub x: f32,
    /// Centre of mass, y (m).
    pub y: f32,
    /// Rotation angle (rad, counter-clockwise, unwrapped).
    pub angle: f32,
    /// Centre-of-mass velocity, x (m/s).
    pub vx: f32,
    /// Centre-of-mass velocity, y (m/s).
    pub vy: f32,
    /// Angular velocity (rad/s).
    pub omega: f32,
    /// Kinetic energy (J).
    pub kinetic_energy: f32,
    /// Potential energy, zero at the world origin (J).
    pub potential_energy: f32,
    /// Total mechanical energy (J).
    pub total_energy: f32,
    /// Gap `g_N` of the exact shape to each line, in scene order (m; negative: penetrating).
    pub g_n: Vec<f32>,
}

impl BodyState {
    /// Sets every field: the state `s`, its kinetic and potential energy (J), its gaps (m).
    pub fn set(&mut self, s: &crate::model::BodyState, kinetic: f64, potential: f64, gaps: &[f64]) {
        (self.x, self.y, self.angle) = (plotted(s.position.x), plotted(s.position.y), plotted(s.angle));
        (self.vx, self.vy, self.omega) = (plotted(s.velocity.x), plotted(s.velocity.y), plotted(s.omega));
        (self.kinetic_energy, self.potential_energy) = (plotted(kinetic), plotted(potential));
        self.total_energy = plotted(kinetic + potential);
        self.g_n.clear();
        self.g_n.extend(gaps.iter().map(|&g| plotted(g)));
    }
}

/// `xcheck.Difference`: engine minus reference (the like-for-like analytic run) at one engine sample, each
/// difference taken in f64 and then rounded to f32 ([`plotted`]).
#[derive(Clone, Debug, Default, PartialEq, Encode)]
pub struct Difference {
    /// Centre-of-mass distance (m).
    pub position_error: f32,
    /// Centre-of-mass offset, x (m).
    pub dx: f32,
    /// Centre-of-mass offset, y (m).
    pub dy: f32,
    /// Angle (rad).
    pub angle: f32,
    /// Velocity, x (m/s).
    pub vx: f32,
    /// Velocity, y (m/s).
    pub vy: f32,
    /// Angular velocity (rad/s).
    pub omega: f32,
    /// Total mechanical energy (J).
    pub total_energy: f32,
    /// Gap differences, one per line in scene order.
    pub g_n: Vec<f32>,
}

impl Difference {
    /// Sets every field: `engine` minus `reference` (states), the difference of their total energies (J) and
    /// of their gaps (m), each already taken in f64.
    pub fn set(
        &mut self,
        engine: &crate::model::BodyState,
        reference: &crate::model::BodyState,
        total_energy: f64,
        gaps: &[f64],
    ) {
        let d = engine.position - reference.position;
        (self.position_error, self.dx, self.dy) = (plotted(d.norm()), plotted(d.x), plotted(d.y));
        self.angle = plotted(engine.angle - reference.angle);
        self.vx = plotted(engine.velocity.x - reference.velocity.x);
        self.vy = plotted(engine.velocity.y - reference.velocity.y);
        self.omega = plotted(engine.omega - reference.omega);
        self.total_energy = plotted(total_energy);
        self.g_n.clear();
        self.g_n.extend(gaps.iter().map(|&g| plotted(g)));
    }
}

/// `xcheck.Contact`: every obstacle's persistent contact at one instant (the summary's contact samples of that
/// time), one entry per obstacle in scene order, NaN for an obstacle not in contact then; the forces in f32
/// ([`plotted`]). One message per instant, so that a viewer showing a topic's latest message after a seek has
/// every line's value (`normal_force[1]` is line 1's).
#[derive(Clone, Debug, Default, PartialEq, Encode)]
pub struct Contact {
    /// Log time: the simulated time.
    pub timestamp: Timestamp,
    /// `analytic`, `reference` or the engine's name.
    pub side: String,
    /// The obstacles' names, in scene order.
    pub obstacles: Vec<String>,
    /// Normal force on each obstacle (N).
    pub normal_force: Vec<f32>,
    /// Friction force along each line's direction (N).
    pub tangential_force: Vec<f32>,
    /// Slip velocity relative to each line (m/s).
    pub slip_velocity: Vec<f32>,
    /// Cumulative friction work on each obstacle (J).
    pub friction_work: Vec<f32>,
}

/// `xcheck.Impact`: one impact of one side, with the keys of the summary's impact records. An `Option` is a
/// field with presence (absent where the summary has `null`); `abc` is empty where the summary has `null`
/// (protobuf has no absent list).
#[derive(Clone, Debug, PartialEq, Encode)]
pub struct Impact<'a> {
    /// Log time: the simulated time.
    pub timestamp: Timestamp,
    /// `analytic`, `reference` or the engine's name (`rapier2d`, `box2d`).
    pub side: &'a str,
    /// Index in that side's impact list (the summary's order).
    pub index: u32,
    /// Time of the impact (s).
    pub t: f64,
    /// The obstacle's name.
    pub obstacle: &'a str,
    /// The obstacle's index in the scene's list.
    pub obstacle_index: u32,
    /// Contact point, world frame (m).
    pub point: [f64; 2],
    /// Line normal towards the body at the impact.
    pub normal: [f64; 2],
    /// The line's direction at the impact.
    pub tangent: [f64; 2],
    /// Normal contact velocity before the impact, `gN'_A < 0` approaching (m/s).
    pub g_na: f64,
    /// Tangential contact velocity before the impact, `gH'_A` (m/s).
    pub g_ha: f64,
    /// Normal impulse of the compression phase `Lambda_NC` (N s), where the side splits it.
    pub lambda_nc: Option<f64>,
    /// Tangential impulse of the compression phase `Lambda_HC` (N s).
    pub lambda_hc: Option<f64>,
    /// Normal impulse of the expansion phase `Lambda_NE` (N s).
    pub lambda_ne: Option<f64>,
    /// Tangential impulse of the expansion phase `Lambda_HE` (N s).
    pub lambda_he: Option<f64>,
    /// Total normal impulse `Lambda_N` (N s).
    pub lambda_n: f64,
    /// Total tangential impulse `Lambda_H` (N s).
    pub lambda_h: f64,
    /// Normal contact velocity after the impact, `gN'_E` (m/s).
    pub g_ne: f64,
    /// Tangential contact velocity after the impact, `gH'_E` (m/s).
    pub g_he: f64,
    /// Kinetic energy change from the impulse identity `1/2 Lambda . (g'_A + g'_E)` (J).
    pub delta_energy: f64,
    /// The same from the body velocities before and after (J).
    pub delta_energy_velocities: f64,
    /// What the impact did tangentially (a [`crate::model::Regime`] name).
    pub regime: &'static str,
    /// The impact's notes in words (summary.json has them as data).
    pub notes: Vec<String>,
    /// The shape features that touched (`vertex 0 + vertex 1`), where known.
    pub feature: Option<String>,
    /// `[A, B, C]` of the effective inverse mass (eq. (19)), empty where unknown.
    pub abc: Vec<f64>,
    /// Engine only: gap at the start of the impact window (m).
    pub gap_start: Option<f64>,
    /// Engine only: deepest penetration in the window (m).
    pub penetration: Option<f64>,
    /// Engine only: steps in the impact window.
    pub window_steps: Option<u32>,
    /// Engine only: the window was cut at `max_impact_steps`.
    pub capped: Option<bool>,
}

impl<'a> Impact<'a> {
    /// The message for impact `index` of `side`, logged at `ns`.
    pub fn new(ns: u64, side: &'a str, index: usize, r: &'a ImpactRecord) -> Impact<'a> {
        Impact {
            timestamp: timestamp(ns),
            side,
            index: index as u32,
            t: r.t,
            obstacle: &r.obstacle,
            obstacle_index: r.obstacle_index as u32,
            point: r.point,
            normal: r.normal,
            tangent: r.tangent,
            g_na: r.g_na,
            g_ha: r.g_ha,
            lambda_nc: r.lambda_nc,
            lambda_hc: r.lambda_hc,
            lambda_ne: r.lambda_ne,
            lambda_he: r.lambda_he,
            lambda_n: r.lambda_n,
            lambda_h: r.lambda_h,
            g_ne: r.g_ne,
            g_he: r.g_he,
            delta_energy: r.delta_energy,
            delta_energy_velocities: r.delta_energy_velocities,
            regime: r.regime.name(),
            notes: r.notes.iter().map(ToString::to_string).collect(),
            feature: r.features(),
            abc: r.abc.map_or_else(Vec::new, |abc| abc.to_vec()),
            gap_start: None,
            penetration: None,
            window_steps: None,
            capped: None,
        }
    }
}

/// `foxglove.Log` levels.
pub const LOG_INFO: fg::log::Level = fg::log::Level::Info;
/// The log level of warnings.
pub const LOG_WARNING: fg::log::Level = fg::log::Level::Warning;

/// A `foxglove.Log` line logged by `name` (the side: `analytic`, `reference` or an engine's name).
pub fn log_line(ns: u64, level: fg::log::Level, message: String, name: &str) -> fg::Log {
    fg::Log {
        timestamp: Some(timestamp(ns)),
        level: level as i32,
        message,
        name: name.to_string(),
        file: String::new(),
        line: 0,
    }
}

/// Schema names, as written in the file and matched by Foxglove's panels.
pub mod names {
    /// Foxglove's scene entities.
    pub const SCENE_UPDATE: &str = "foxglove.SceneUpdate";
    /// Foxglove's frame transforms.
    pub const FRAME_TRANSFORMS: &str = "foxglove.FrameTransforms";
    /// Foxglove's log line.
    pub const LOG: &str = "foxglove.Log";
    /// The body's state at the logging rate.
    pub const BODY_STATE: &str = "xcheck.BodyState";
    /// Engine minus reference at the logging rate.
    pub const DIFFERENCE: &str = "xcheck.Difference";
    /// One impact, with the summary's keys.
    pub const IMPACT: &str = "xcheck.Impact";
    /// One obstacle's persistent contact at one instant.
    pub const CONTACT: &str = "xcheck.Contact";
}

/// Every schema name [`schema`] knows.
pub const ALL: [&str; 7] = [
    names::SCENE_UPDATE,
    names::FRAME_TRANSFORMS,
    names::LOG,
    names::BODY_STATE,
    names::DIFFERENCE,
    names::IMPACT,
    names::CONTACT,
];

/// Package of this project's schemas.
pub const PACKAGE: &str = "xcheck";

/// The message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "protobuf";

/// The schema of a schema name, as written into the file: a serialized `FileDescriptorSet`.
pub fn schema(name: &str) -> Option<Schema> {
    match name {
        names::SCENE_UPDATE => fg::SceneUpdate::get_schema(),
        names::FRAME_TRANSFORMS => fg::FrameTransforms::get_schema(),
        names::LOG => fg::Log::get_schema(),
        names::BODY_STATE => ours::<BodyState>(),
        names::DIFFERENCE => ours::<Difference>(),
        names::IMPACT => ours::<Impact>(),
        names::CONTACT => ours::<Contact>(),
        _ => None,
    }
}

/// A derived schema moved into [`PACKAGE`]: the file that defines the message gets the package `xcheck`
/// (its message and nested types keep their names; references to them are relative, to well-known types
/// absolute, so none changes).
fn ours<T: Encode>() -> Option<Schema> {
    let derived = T::get_schema()?;
    let mut set = prost_types::FileDescriptorSet::decode(derived.data.as_ref()).ok()?;
    let message = derived.name.rsplit('.').next()?.to_string();
    let file = set.file.iter_mut().find(|f| f.message_type.iter().any(|m| m.name.as_deref() == Some(&message)))?;
    file.package = Some(PACKAGE.into());
    file.name = Some(format!("{PACKAGE}/{message}.proto"));
    Some(Schema {
        name: format!("{PACKAGE}.{message}"),
        encoding: derived.encoding,
        data: Cow::Owned(set.encode_to_vec()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn our_schemas_are_in_the_xcheck_package() {
        for name in ALL {
            let s = schema(name).unwrap_or_else(|| panic!("no schema for {name}"));
            assert_eq!(s.name, name);
            assert_eq!(s.encoding, "protobuf");
            let set = prost_types::FileDescriptorSet::decode(s.data.as_ref()).unwrap();
            let (package, message) = name.split_once('.').unwrap();
            let defining: Vec<_> =
                set.file.iter().filter(|f| f.message_type.iter().any(|m| m.name.as_deref() == Some(message))).collect();
            assert_eq!(defining.len(), 1, "{name}");
            assert_eq!(defining[0].package.as_deref(), Some(package), "{name}");
        }
    }

    #[test]
    fn optional_fields_have_presence() {
        let s = schema(names::IMPACT).unwrap();
        let set = prost_types::FileDescriptorSet::decode(s.data.as_ref()).unwrap();
        let m = set.file.iter().flat_map(|f| &f.message_type).find(|m| m.name.as_deref() == Some("Impact")).unwrap();
        let field = |n: &str| m.field.iter().find(|f| f.name.as_deref() == Some(n)).unwrap();
        assert_eq!(field("lambda_nc").proto3_optional, Some(true));
        assert_eq!(field("gap_start").proto3_optional, Some(true));
        assert_ne!(field("lambda_n").proto3_optional, Some(true));
    }

    #[test]
    fn the_sdk_version_is_the_one_in_cargo_toml() {
        let manifest = include_str!("../../Cargo.toml");
        let line = manifest.lines().find(|l| l.starts_with("foxglove = ")).expect("foxglove in Cargo.toml");
        assert!(line.contains(&format!("version = \"{FOXGLOVE_SDK_VERSION}\"")), "{line}");
    }

    #[test]
    fn time_and_rotation() {
        let t = timestamp(time_ns(1.25));
        assert_eq!((t.sec(), t.nsec()), (1, 250_000_000));
        let q = about_z(std::f64::consts::PI);
        assert!(q.z > 0.999_999 && q.w.abs() < 1e-12);
    }
}
