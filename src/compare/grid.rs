//! The reference on the engine's grid: the exact state and energies at each engine sample, computed once for
//! every consumer (trajectory metrics, scales, the difference figure, the MCAP `/diff` channel). Its gaps are
//! computed only when read: only the log reads them, those of the lines it logs (with 100 lines, kept, they were
//! 800 bytes and 100 gap evaluations a step).

use crate::analytic::AnalyticRun;
use crate::engine::EngineRun;
use crate::scene::Scene;
use crate::trace::{GapGeometry, StateSample};

/// Samples the reference at every engine sample up to the reference's end (past an accumulation point it has no
/// motion to compare with) or the comparison's `horizon`, whichever is later; index for index with
/// `engine.samples`.
pub fn on_engine_grid(scene: &Scene, reference: &AnalyticRun, engine: &EngineRun, horizon: f64) -> Vec<StateSample> {
    let geometry = GapGeometry::of(scene);
    engine
        .samples
        .iter()
        .take_while(|s| s.t <= (reference.trajectory.end + 1e-12).max(horizon))
        .map(|s| StateSample::new(scene, Some(&geometry), s.t, reference.trajectory.state_at(s.t)))
        .collect()
}
