//! The comparison: engine impacts paired with the like-for-like analytic impacts, per-impact and per-run
//! error metrics, and the other analytic laws on the same scene for context.
//!
//! The reference is given: which exact run an engine is compared with is chosen where the sides meet
//! ([`crate::sides::reference_law`]).

pub(crate) mod completion;
pub(crate) mod contact;
mod grid;
pub(crate) mod metrics;
pub(crate) mod pairing;
pub(crate) mod scales;

use serde::{Deserialize, Serialize};

use crate::analytic::AnalyticRun;
use crate::engine::EngineRun;
use crate::model::ContactLaw;
use crate::scene::Scene;
pub use completion::RunCompletion;
pub use contact::ContactComparison;
pub use metrics::{ImpactErrors, RunMetrics};
pub use scales::SceneScales;

/// One engine impact matched with one reference impact, and their differences.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImpactPair {
    /// Index into the reference run's impacts.
    pub analytic: usize,
    /// Index into the engine run's impacts.
    pub engine: usize,
    /// Name of the obstacle hit (the reference impact's).
    pub obstacle: String,
    /// Time of the reference impact (s).
    pub t_analytic: f64,
    /// Time of the engine impact (s).
    pub t_engine: f64,
    /// Approach speed of the reference impact, `|(gN_A, gH_A)|` (m/s): the speed scale of this impact.
    pub approach_speed: f64,
    /// The reference impact's `(Lambda_N, Lambda_H)` (N s): the sign of its impulses, so that an error can be
    /// told as "short" or "over" in magnitude.
    pub reference_impulse: [f64; 2],
    /// Engine minus reference, per quantity.
    #[serde(flatten)]
    pub errors: ImpactErrors,
}

/// An impact of one side that the other side does not have.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Unpaired {
    /// Index into that side's impacts.
    pub index: usize,
    /// Time of the impact (s).
    pub t: f64,
    /// Name of the obstacle hit.
    pub obstacle: String,
}

/// The whole comparison of one scene.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Comparison {
    /// The like-for-like reference law.
    pub reference: ContactLaw,
    /// How much of the scene the engine simulated: a run that did not cover it has compared nothing.
    pub completion: RunCompletion,
    /// Impacts are compared up to this time: the scene's duration, or the reference's accumulation point.
    pub horizon: f64,
    /// Paired impacts, in reference order.
    pub pairs: Vec<ImpactPair>,
    /// Reference impacts with no engine impact.
    pub missing: Vec<Unpaired>,
    /// Engine impacts with no reference impact, before the horizon.
    pub extra: Vec<Unpaired>,
    /// Whole-run metrics up to the horizon.
    pub run: RunMetrics,
    /// The worst of each per-impact error over the pairs.
    pub worst: ImpactErrors,
    /// Persistent contact: phases, friction work, normal force and transitions.
    pub contact: ContactComparison,
    /// The scene's time step, body size and energy scale, against which agreement is judged.
    pub scales: SceneScales,
    /// The reference at each engine sample, index for index with the engine's samples: its state and energies,
    /// the gaps left empty (not written to summary.json: it is the reference's trajectory, which the summary has).
    #[serde(skip)]
    pub reference_on_engine_grid: Vec<crate::trace::StateSample>,
}

impl Comparison {
    /// The share of the scene beyond the comparison's horizon, in [0, 1]: `1 - horizon / duration` when the
    /// reference ended before the scene did (nothing after its end can be compared), 0 when it reached the
    /// scene's end (to 1e-12 of the duration: the event loop's own end time).
    pub fn uncovered(&self) -> f64 {
        let duration = self.completion.duration;
        // A NaN duration covers nothing either.
        let positive = duration > 0.0;
        if !positive {
            return 0.0;
        }
        let share = ((duration - self.horizon) / duration).clamp(0.0, 1.0);
        if share <= 1e-12 {
            0.0
        } else {
            share
        }
    }
}

/// Below this approach speed an "impact" is a touch that starts persistent contact (a body set down on a line,
/// a resting contact taking part in another contact's impact): the engine's `stick_speed`, at least the
/// analytic side's `zeno_speed`. Touches are not paired; persistent contact is compared instead.
pub fn touch_speed(scene: &Scene) -> f64 {
    scene.engine.stick_speed.max(scene.analytic.zeno_speed)
}

/// Impacts of `all` faster than [`touch_speed`], as `(index in all, record)`.
fn real_impacts(scene: &Scene, all: &[crate::trace::ImpactRecord]) -> (Vec<usize>, Vec<crate::trace::ImpactRecord>) {
    let v = touch_speed(scene);
    all.iter().enumerate().filter(|(_, r)| r.g_na < -v).map(|(i, r)| (i, r.clone())).unzip()
}

/// Compares an engine run with the reference analytic run of the same scene.
pub fn compare(scene: &Scene, reference: &AnalyticRun, engine: &EngineRun) -> Comparison {
    let horizon = reference.termination.time().min(scene.duration);
    let window = pairing::match_window(scene);
    let (ref_index, ref_impacts) = real_impacts(scene, &reference.impacts);
    let (eng_index, eng_impacts) = real_impacts(scene, &engine.impacts);
    let mut matched = pairing::pair(&ref_impacts, &eng_impacts, horizon, window);
    // Back to indices into the full impact lists.
    for p in &mut matched.pairs {
        *p = (ref_index[p.0], eng_index[p.1]);
    }
    matched.missing.iter_mut().for_each(|i| *i = ref_index[*i]);
    matched.extra.iter_mut().for_each(|i| *i = eng_index[*i]);
    let pairs: Vec<ImpactPair> = matched
        .pairs
        .iter()
        .map(|&(a, e)| {
            let (ra, re) = (&reference.impacts[a], &engine.impacts[e]);
            ImpactPair {
                analytic: a,
                engine: e,
                obstacle: ra.obstacle.clone(),
                t_analytic: ra.t,
                t_engine: re.t,
                approach_speed: ra.g_na.hypot(ra.g_ha),
                reference_impulse: [ra.lambda_n, ra.lambda_h],
                errors: ImpactErrors::between(ra, re),
            }
        })
        .collect();
    let worst = ImpactErrors::worst(pairs.iter().map(|p| &p.errors));
    let unpaired = |side: &[crate::trace::ImpactRecord], idx: &[usize]| -> Vec<Unpaired> {
        idx.iter().map(|&i| Unpaired { index: i, t: side[i].t, obstacle: side[i].obstacle.clone() }).collect()
    };
    let on_grid = grid::on_engine_grid(scene, reference, engine, horizon);
    Comparison {
        reference: reference.law,
        completion: RunCompletion::measure(scene, engine),
        horizon,
        missing: unpaired(&reference.impacts, &matched.missing),
        extra: unpaired(&engine.impacts, &matched.extra),
        run: RunMetrics::measure(scene, engine, &on_grid, horizon),
        contact: contact::compare(scene, &reference.contact, &engine.contact, horizon),
        scales: SceneScales::measure(scene, reference, &on_grid, horizon),
        pairs,
        worst,
        reference_on_engine_grid: on_grid,
    }
}
