//! The reference on the engine's grid: the exact state, energies and gaps at each engine sample, computed once
//! for every consumer (trajectory metrics, scales, the difference figure, the MCAP `/diff` channel).

use crate::analytic::AnalyticRun;
use crate::engine::EngineRun;
use crate::geometry::gap;
use crate::model::BodyState;
use crate::scene::Scene;

/// The reference run at one engine sample's time.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceSample {
    /// Time (s): the engine sample's.
    pub t: f64,
    /// The exact state at `t`.
    pub state: BodyState,
    /// Kinetic energy `1/2 q'^T M q'` (J).
    pub kinetic_energy: f64,
    /// Potential energy `-m g . x` (J).
    pub potential_energy: f64,
    /// Signed gap of the exact shape to each obstacle where it is at `t`, in scene order (m).
    pub gaps: Vec<f64>,
}

/// Samples the reference at every engine sample up to the reference's end (past an accumulation point it has no
/// motion to compare with) or the comparison's `horizon`, whichever is later; index for index with
/// `engine.samples`.
pub fn on_engine_grid(
    scene: &Scene,
    reference: &AnalyticRun,
    engine: &EngineRun,
    horizon: f64,
) -> Vec<ReferenceSample> {
    let body = &scene.body;
    engine
        .samples
        .iter()
        .take_while(|s| s.t <= (reference.trajectory.end + 1e-12).max(horizon))
        .map(|s| {
            let state = reference.trajectory.state_at(s.t);
            ReferenceSample {
                t: s.t,
                kinetic_energy: body.kinetic_energy(&state),
                potential_energy: body.potential_energy(&state, &scene.gravity),
                gaps: scene.obstacles.iter().map(|l| gap(&body.shape, &state, &l.snapshot(s.t))).collect(),
                state,
            }
        })
        .collect()
}
