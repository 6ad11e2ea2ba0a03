//! The engine sides: the scene in each registered engine, stepped by one shared loop, with impacts detected
//! from contact impulses.
//!
//! Nothing here knows about the analytic side: it consumes a [`Scene`] and produces the shared vocabulary of
//! [`crate::trace`].
//!
//! - [`registry`]: the engines as one list of descriptors (name, version, precision, look, run): what the
//!   stages outside an engine's folder use of it;
//! - one folder per engine: [`rapier`] (rapier2d, `f32` or `f64`) and [`box2d`] (Box2D v3, feature `box2d`);
//! - `shape`: the collision shape for each scene shape and its area / polar-moment report;
//! - `detect`: impact detection from contact impulses (the definition of an engine impact is there);
//! - `contact`: persistent contact, its phases, forces and friction work (its definition is there);
//! - `run`: the step loop over a `run::Backend`, and `screen`, which spares it the exact gap far from the
//!   lines; with `record_samples` it keeps a [`StateSample`] of each step (the gaps computed only when read);
//! - [`limits`]: what an engine's floating-point numbers can step (a scene beyond it is refused for that engine);
//! - `settings`: what an engine was asked for on a scene, as summary.json and reports show it.
//!
//! Moving lines are kinematic bodies (rapier) or bodies moved each step (Box2D); every gap and relative velocity
//! here is measured against the line where it is at that time and relative to its velocity.

pub mod box2d;
pub(crate) mod contact;
pub(crate) mod detect;
pub mod limits;
pub mod rapier;
pub mod registry;
pub(crate) mod run;
pub(crate) mod screen;
mod settings;
pub(crate) mod shape;

use serde::{Deserialize, Serialize};

use crate::model::EngineId;
use crate::scene::Scene;
use crate::trace::{ContactHistory, EngineNote, FinalState, ImpactRecord, StateSample};
pub use detect::ImpactDetail;
pub use registry::{built, descriptor, Descriptor, Look, Marker, Stroke};
pub use settings::{precision, EngineSettings};
pub use shape::CollisionShape;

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

/// Every engine the harness knows, in report order: the registry's one list (each engine's descriptor is in its
/// folder).
pub const ENGINES: &[Descriptor] = &[rapier::ENGINE, box2d::ENGINE];

/// The version of the engine `id` as it is built here.
pub fn version(id: EngineId) -> &'static str {
    descriptor(id).version
}

/// Runs the scene in engine `id` with the scene's `[engine]` and `[engine.<id>]` settings.
pub fn simulate(id: EngineId, scene: &Scene, options: &EngineOptions) -> EngineRun {
    let start = std::time::Instant::now();
    let mut run = match descriptor(id).run {
        Some(simulate) => simulate(scene, options),
        None => run::not_built(id, scene),
    };
    run.wall_seconds = start.elapsed().as_secs_f64();
    run
}
