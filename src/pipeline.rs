//! The public pipeline: a scene in, every side's result out.

use crate::analytic::{self, AnalyticRun};
use crate::scene::Scene;

/// What to run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Skip the engine side.
    pub analytic_only: bool,
}

/// Everything one scene produced.
#[derive(Clone, Debug)]
pub struct RunResult {
    pub scene: Scene,
    pub analytic: AnalyticRun,
}

/// Runs one scene.
pub fn run_scene(scene: &Scene, _options: &RunOptions) -> RunResult {
    RunResult { scene: scene.clone(), analytic: analytic::simulate(scene) }
}
