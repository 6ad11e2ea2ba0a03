//! What the sides of one scene produced.

use crate::analytic::AnalyticRun;
use crate::compare::Comparison;
use crate::engine::{EngineOptions, EngineRun};
use crate::model::EngineId;
use crate::scene::Scene;

/// Which sides to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// The engines to run the scene in, in order (empty: the exact side only).
    pub engines: Vec<EngineId>,
    /// Engine-side options (test-only overrides; samples are always kept, the comparison needs them).
    pub engine: EngineOptions,
    /// Also run every law and friction model on the scene (for the summary's `laws` table).
    pub all_laws: bool,
}

impl Default for RunOptions {
    /// Every engine built in, without the laws table.
    fn default() -> Self {
        RunOptions { engines: crate::engine::built().to_vec(), engine: EngineOptions::default(), all_laws: false }
    }
}

impl RunOptions {
    /// The exact side only.
    pub fn analytic_only() -> Self {
        RunOptions { engines: Vec::new(), ..RunOptions::default() }
    }
}

/// One engine's run of a scene and its comparison with the reference.
#[derive(Clone, Debug)]
pub struct EngineSide {
    /// The engine.
    pub engine: EngineId,
    /// Its run.
    pub run: EngineRun,
    /// The run against [`RunResult::reference`].
    pub comparison: Comparison,
}

/// Everything one scene produced.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// The scene as loaded.
    pub scene: Scene,
    /// The scene's own law.
    pub analytic: AnalyticRun,
    /// The like-for-like reference every engine is compared with ([`super::reference_law`]).
    pub reference: AnalyticRun,
    /// Every law x friction model on the scene, when asked.
    pub laws: Vec<AnalyticRun>,
    /// Each engine's run and comparison, in [`RunOptions::engines`] order.
    pub engines: Vec<EngineSide>,
    /// The engines asked for that the scene leaves out (its `[engine] engines`), in [`RunOptions::engines`]
    /// order: nothing of the scene is compared in them, which the gate judges as a failure.
    pub not_run: Vec<EngineId>,
}

impl RunResult {
    /// The side of engine `id`, if it ran.
    pub fn engine(&self, id: EngineId) -> Option<&EngineSide> {
        self.engines.iter().find(|e| e.engine == id)
    }
}
