//! What an engine was asked for on a scene: the shared `[engine]` settings and the engine's own
//! (`[engine.<engine>]`), as reports and summary.json show them.

use serde::{Deserialize, Serialize};

use crate::model::{EngineId, Precision};
use crate::scene::Scene;

/// The settings one engine ran a scene with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EngineSettings {
    /// Time step (s).
    pub dt: f64,
    /// Points sampled on a parabolic arc (unused by other shapes).
    pub polygon_vertices: usize,
    /// Longest impact window (steps).
    pub max_impact_steps: usize,
    /// Slip speed below which a closed contact sticks in the contact phases (m/s).
    pub stick_speed: f64,
    /// The engine's own settings (`[engine.<engine>]`), by key, in its table's order.
    #[serde(flatten)]
    pub own: serde_json::Map<String, serde_json::Value>,
}

impl EngineSettings {
    /// What engine `id` is asked for on `scene`.
    pub fn of(id: EngineId, scene: &Scene) -> EngineSettings {
        let e = &scene.engine;
        EngineSettings {
            dt: e.dt,
            polygon_vertices: e.polygon_vertices,
            max_impact_steps: e.max_impact_steps,
            stick_speed: e.stick_speed,
            own: e.own.of(id).to_json(),
        }
    }
}

/// The precision engine `id` computes `scene` in.
pub fn precision(id: EngineId, scene: &Scene) -> Precision {
    super::descriptor(id).precision_under(&scene.engine.own)
}
