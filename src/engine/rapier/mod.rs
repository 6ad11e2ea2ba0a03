//! The rapier2d side: the scene in a rapier world (`f32` with the crate `rapier2d`, `f64` with `rapier2d-f64`,
//! as `[engine.rapier2d] precision` says), stepped by the shared loop (`engine::run`).
//!
//! - [`world`]: the world built from a scene, written once for both precisions, and the `Backend`.

pub mod world;

pub use world::{rapier_f32, rapier_f64};

use super::limits::stepping;
use super::registry::{Descriptor, Look, Marker, Stroke};
use super::run::{run, unbuilt};
use super::{EngineOptions, EngineRun};
use crate::model::{EngineId, Precision};
use crate::scene::Scene;
use crate::trace::EngineStop;

/// Version of rapier2d the engine side is built against (kept in step with Cargo.toml by a test).
pub const VERSION: &str = "0.36";

/// rapier2d, as the rest of the harness sees it.
pub const ENGINE: Descriptor = Descriptor {
    id: EngineId::Rapier2d,
    version: VERSION,
    precision: Precision::F64,
    // Tableau 10's orange, then its red and brown.
    look: Look {
        colours: [(255, 127, 14), (214, 39, 40), (140, 86, 75)],
        stroke: Stroke::Dashed,
        marker: Marker::Crosses,
    },
    restitution_pass: "rapier applies restitution in an end-of-step pass without friction",
    run: Some(simulate),
};

/// rapier's refusal of the scene, if its precision cannot step it (rapier has half-spaces: no segment limit).
pub fn refusal(scene: &Scene) -> Option<EngineStop> {
    let r = &scene.engine.own.rapier2d;
    stepping(scene, r.precision, r.solver_iterations).map(|limit| EngineStop::Refused { limit })
}

/// Runs the scene in rapier2d, in the precision its settings ask for.
pub fn simulate(scene: &Scene, options: &EngineOptions) -> EngineRun {
    match (scene.engine.own.rapier2d.precision, refusal(scene)) {
        (_, Some(why)) => unbuilt(why, scene, options),
        (Precision::F32, None) => run(world::rapier_f32::build(scene, options), scene, options),
        (Precision::F64, None) => run(world::rapier_f64::build(scene, options), scene, options),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn version_matches_cargo_toml() {
        let manifest = include_str!("../../../Cargo.toml");
        let line = manifest.lines().find(|l| l.starts_with("rapier2d =")).expect("rapier2d dependency");
        assert!(line.contains(&format!("\"{}\"", super::VERSION)), "{line}");
    }
}
