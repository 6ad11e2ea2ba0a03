//! The engine side: the scene in rapier2d (f32 or f64), stepped, with impacts detected from contact impulses.
//!
//! Nothing here knows about the analytic side: it consumes a [`Scene`] and produces the shared vocabulary of
//! [`crate::trace`].
//!
//! - `shape`: the collision shape for each scene shape and its area / polar-moment report;
//! - `world`: the rapier world built from a scene, one adapter written once for both precisions;
//! - `detect`: impact detection from contact impulses (the definition of an engine impact is there);
//! - `contact`: persistent contact, its phases, forces and friction work (its definition is there);
//! - `run`: the step loop, and `screen`, which spares it the exact gap far from the lines; with `record_samples`
//!   it keeps a [`StateSample`] of each step (the gaps to the lines computed only when read);
//! - [`limits`]: what an engine's floating-point numbers can step (a scene beyond it is refused for that engine);
//! - [`box2d`] (feature `box2d`, on by default): the same scene in Box2D v3, driven by the same loop.
//!
//! Moving lines are kinematic bodies in rapier (`world`); every gap and relative velocity here is measured
//! against the line where it is at that time and relative to its velocity.

#[cfg(feature = "box2d")]
pub mod box2d;
pub(crate) mod contact;
pub(crate) mod detect;
pub mod limits;
pub(crate) mod run;
pub(crate) mod screen;
mod settings;
pub(crate) mod shape;
pub(crate) mod world;

use serde::{Deserialize, Serialize};

use crate::model::EngineId;
use crate::scene::{Precision, Scene};
use crate::trace::{ContactHistory, EngineNote, FinalState, ImpactRecord, StateSample};
pub use detect::ImpactDetail;
pub use settings::{EngineSettings, OwnSettings};
pub use shape::CollisionShape;
pub use world::{rapier_f32, rapier_f64};

/// Options of an engine run that are not part of the scene.
#[derive(Clone, Debug, Default)]
pub struct EngineOptions {
    /// Keep a [`StateSample`] for every step (for comparison, logging and reports).
    pub record_samples: bool,
    /// Test-only: replaces the restitution `e` given to the engine (to prove the gate catches it).
    pub override_restitution: Option<f64>,
    /// Test-only: replaces the friction coefficient `mu` given to the engine (to prove the gate catches it).
    pub override_mu: Option<f64>,
}

/// Test-only coefficients given to the engine instead of the scene's, to prove that the gate catches an engine
/// asked for the wrong physics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EngineOverrides {
    /// The restitution `e`.
    pub restitution: Option<f64>,
    /// The friction coefficient `mu`.
    pub mu: Option<f64>,
}

impl From<EngineOverrides> for EngineOptions {
    fn from(o: EngineOverrides) -> Self {
        EngineOptions { record_samples: false, override_restitution: o.restitution, override_mu: o.mu }
    }
}

/// How well the engine's collision polygon represents the exact shape.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShapeReport {
    /// The scene shape's kind (`parabola`, `circle`, `box`, `polygon`).
    pub kind: String,
    /// Vertices of the engine's collision polygon (0 for a ball, 4 for a cuboid; a compound's outline's).
    pub vertices: usize,
    /// Convex pieces it is made of (1 but for a compound: Box2D's fan of a polygon of more than 8 vertices).
    pub pieces: usize,
    /// Area of the exact shape (m^2).
    pub area_exact: f64,
    /// Area of the engine's collision shape (m^2).
    pub area_engine: f64,
    /// Relative area error `(engine - exact) / exact`.
    pub area_error: f64,
    /// Relative error of the polar moment of area about the centre of mass (uniform density).
    pub inertia_error: f64,
}

/// The result of one engine run.
#[derive(Clone, Debug)]
pub struct EngineRun {
    /// Impacts in time order (see `detect` for the definition).
    pub impacts: Vec<ImpactRecord>,
    /// Engine-side facts about each impact, index for index with `impacts`.
    pub impact_details: Vec<ImpactDetail>,
    /// One per step with `record_samples`, else empty.
    pub samples: Vec<StateSample>,
    /// The body's state where the run ended, with its energies.
    pub final_state: FinalState,
    /// How well the engine's collision shape represents the exact one.
    pub shape: ShapeReport,
    /// The collision shape as rapier holds it (read back from its collider, in `f64`): what logs draw.
    pub collision: shape::CollisionShape,
    /// Largest penetration of the exact shape into any line over the run (m, >= 0), from the exact-shape
    /// gaps at the engine's pose after every step.
    pub max_penetration: f64,
    /// Steps taken (`round(duration / dt)` unless the engine failed).
    pub steps: usize,
    /// Wall time of the run, building the world included (s): a measurement, different on every run.
    pub wall_seconds: f64,
    /// Problems of the run (degenerate collision shape, an early stop, a deep penetration).
    pub notes: Vec<EngineNote>,
    /// Persistent contact: phases, transitions, friction work, and (with `record_samples`) force samples per
    /// obstacle (see `contact` for the definitions).
    pub contact: ContactHistory,
}

/// Version of rapier2d the engine side is built against (kept in step with Cargo.toml by a test).
pub const RAPIER_VERSION: &str = "0.36";

/// The engines this build can run, in report order (Box2D with the cargo feature `box2d`, on by default).
#[cfg(feature = "box2d")]
pub const BUILT: &[EngineId] = &[EngineId::Rapier2d, EngineId::Box2d];
/// The engines this build can run, in report order (built without the cargo feature `box2d`).
#[cfg(not(feature = "box2d"))]
pub const BUILT: &[EngineId] = &[EngineId::Rapier2d];

/// The version of Box2D the `box2d` engine is (the snapshot `boxdd-sys` vendors).
pub const BOX2D_VERSION: &str = "3.2";

/// The version of the engine `id` as it is built here.
pub fn version(id: EngineId) -> &'static str {
    match id {
        EngineId::Rapier2d => RAPIER_VERSION,
        EngineId::Box2d => BOX2D_VERSION,
    }
}

/// Runs the scene in engine `id` with the scene's `[engine]` settings.
pub fn simulate(id: EngineId, scene: &Scene, options: &EngineOptions) -> EngineRun {
    let start = std::time::Instant::now();
    let mut run = match id {
        EngineId::Rapier2d => match (scene.engine.precision, limits::stepping_rapier(scene)) {
            (_, Some(why)) => run::unbuilt(why, scene, options),
            (Precision::F32, None) => run::run(world::rapier_f32::build(scene, options), scene, options),
            (Precision::F64, None) => run::run(world::rapier_f64::build(scene, options), scene, options),
        },
        #[cfg(feature = "box2d")]
        EngineId::Box2d => box2d::simulate(scene, options),
        #[cfg(not(feature = "box2d"))]
        EngineId::Box2d => run::not_built(id, scene),
    };
    run.wall_seconds = start.elapsed().as_secs_f64();
    run
}

#[cfg(test)]
mod tests {
    #[test]
    fn rapier_version_matches_cargo_toml() {
        let manifest = include_str!("../../Cargo.toml");
        let line = manifest.lines().find(|l| l.starts_with("rapier2d =")).expect("rapier2d dependency");
        assert!(line.contains(&format!("\"{}\"", super::RAPIER_VERSION)), "{line}");
    }
}
