//! The sides of a scene, run stage by stage.

use super::result::{EngineSide, RunOptions, RunResult};
use crate::analytic::{self, AnalyticRun};
use crate::compare;
use crate::engine::{self, EngineOptions};
use crate::model::EngineId;
use crate::scene::Scene;

/// The exact model under the scene's own law.
pub fn analytic(scene: &Scene) -> AnalyticRun {
    analytic::simulate(scene)
}

/// Engine `id`'s run of `scene`, compared with `reference` (the scene's [`super::reference`]). Samples are kept
/// whatever `options` says: the trajectory metrics need them.
pub fn engine(scene: &Scene, id: EngineId, reference: &AnalyticRun, options: &EngineOptions) -> EngineSide {
    let options = EngineOptions { record_samples: true, ..options.clone() };
    let run = engine::simulate(id, scene, &options);
    let comparison = compare::compare(scene, reference, &run);
    EngineSide { engine: id, run, comparison }
}

/// Runs one scene: its own law, the reference, each engine and its comparison, and every law when asked.
pub fn run_scene(scene: &Scene, options: &RunOptions) -> RunResult {
    let own = analytic(scene);
    let reference = super::reference(scene, Some(&own));
    let laws = if options.all_laws { super::every_law(scene, &own, &reference) } else { Vec::new() };
    let (run, not_run): (Vec<EngineId>, Vec<EngineId>) =
        options.engines.iter().partition(|&&id| scene.engine.applies_to(id));
    let engines = run.into_iter().map(|id| engine(scene, id, &reference, &options.engine)).collect();
    RunResult { scene: scene.clone(), analytic: own, reference, laws, engines, not_run }
}
