//! The scene's own scales, against which the gate expresses agreement: a time step, a body size, an energy.
//!
//! "The engine agrees with exact mechanics" is a statement relative to what the scene is: an impact 1 ms late
//! is one step at `dt = 1e-3` s but ten at `1e-4` s; 1 cm of position error is nothing for a 1 m body and
//! everything for a 1 cm one; 1 mJ of friction work is noise in a 2 kJ impact and the whole story in a body
//! that barely moves. Speeds are taken per impact (the approach speed of each reference impact).

use serde::{Deserialize, Serialize};

use crate::analytic::AnalyticRun;
use crate::engine::EngineRun;
use crate::scene::Scene;
use crate::trace::StateSample;

/// Scales of one scene (SI units).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SceneScales {
    /// The engine's time step `dt` (s).
    pub step: f64,
    /// The body's size `L`: largest distance of a material point from its centre of mass (m).
    pub length: f64,
    /// The scene's energy scale `E = max(T_max, m |g| L, |W_f|)` (J): the largest kinetic energy the reference
    /// run carries (sampled on the engine's grid), the work of the body's weight over its own size (what a
    /// body at rest or pressed into a contact exchanges), and the reference's total friction work (the energy
    /// a driven contact dissipates).
    pub energy: f64,
}

impl SceneScales {
    /// Measures the scales from the scene and the reference run, up to `horizon`.
    pub fn measure(
        scene: &Scene,
        reference: &AnalyticRun,
        engine: &EngineRun,
        on_grid: &[StateSample],
        horizon: f64,
    ) -> SceneScales {
        let body = &scene.body;
        let length = body.shape.bounding_radius();
        let kinetic = engine
            .samples
            .iter()
            .zip(on_grid)
            .filter(|(s, _)| s.t <= horizon)
            .map(|(_, r)| r.kinetic_energy)
            .fold(body.kinetic_energy(&scene.initial), f64::max);
        let weight = body.mass * scene.gravity.norm() * length;
        let friction = reference.contact.total_friction_work().abs();
        SceneScales { step: scene.engine.dt, length, energy: kinetic.max(weight).max(friction) }
    }
}
