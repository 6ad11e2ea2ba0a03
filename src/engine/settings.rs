//! What an engine was asked for on a scene: the shared `[engine]` settings and the engine's own, as reports and
//! summary.json show them.

use serde::{Deserialize, Serialize};

use crate::model::EngineId;
use crate::scene::{Box2dFile, Precision, Scene};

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
    /// The engine's own settings.
    #[serde(flatten)]
    pub own: OwnSettings,
}

/// An engine's own settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum OwnSettings {
    /// rapier2d's.
    Rapier2d {
        /// Which build (`f32` or `f64`).
        precision: Precision,
        /// Solver iterations (substeps) per step.
        solver_iterations: usize,
        /// Full continuous collision detection on the body.
        ccd: bool,
        /// Stiffness of the soft contact (Hz).
        static_contact_natural_frequency: f64,
        /// Its damping ratio.
        static_contact_damping_ratio: f64,
    },
    /// Box2D's (`[engine.box2d]`), and whether continuous collision was asked for.
    Box2d {
        /// `[engine.box2d]`.
        #[serde(flatten)]
        file: Box2dFile,
        /// `engine.ccd` (the body is a bullet).
        ccd: bool,
    },
}

impl EngineSettings {
    /// What engine `id` is asked for on `scene`.
    pub fn of(id: EngineId, scene: &Scene) -> EngineSettings {
        let e = &scene.engine;
        let own = match id {
            EngineId::Rapier2d => OwnSettings::Rapier2d {
                precision: e.precision,
                solver_iterations: e.solver_iterations,
                ccd: e.ccd,
                static_contact_natural_frequency: e.static_contact_natural_frequency,
                static_contact_damping_ratio: e.static_contact_damping_ratio,
            },
            EngineId::Box2d => OwnSettings::Box2d { file: e.box2d.clone(), ccd: e.ccd },
        };
        EngineSettings {
            dt: e.dt,
            polygon_vertices: e.polygon_vertices,
            max_impact_steps: e.max_impact_steps,
            stick_speed: e.stick_speed,
            own,
        }
    }
}
