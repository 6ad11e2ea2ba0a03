//! The public pipeline: a scene in, every side's result out.
//!
//! `scene -> (analytic model | engine run) -> comparison`; outputs (summary, tables, logs, reports, gate) read
//! a [`RunResult`].

use rayon::prelude::*;

use crate::analytic::{self, AnalyticRun};
use crate::compare::{self, Comparison};
use crate::engine::{self, EngineOptions, EngineRun};
use crate::model::{ContactLaw, FrictionModel, ImpactLaw};
use crate::scene::Scene;
use crate::trace::StateSample;

/// What to run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Skip the engine side (and the comparison).
    pub analytic_only: bool,
    /// Engine-side options (samples, test-only overrides).
    pub engine: EngineOptions,
    /// Also run every law and friction model on the scene (for the summary's `laws` table).
    pub all_laws: bool,
    /// Also sample the scene's own run for the figures ([`RunResult::exact_curve`]).
    pub figures: bool,
}

/// Everything one scene produced.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// The scene as loaded.
    pub scene: Scene,
    /// The scene's own law.
    pub analytic: AnalyticRun,
    /// The like-for-like reference for the engine (Newton with Coulomb friction).
    pub reference: AnalyticRun,
    /// Every law x friction model on the scene, when asked.
    pub laws: Vec<AnalyticRun>,
    /// The engine's run, unless analytic only.
    pub engine: Option<EngineRun>,
    /// The engine against the reference, unless analytic only.
    pub comparison: Option<Comparison>,
    /// The scene's own run sampled for the figures (empty unless [`RunOptions::figures`]): `CURVE_POINTS` (600) even steps to the later end of it and the
    /// reference, and every impact time of both (curves have corners there).
    pub exact_curve: Vec<StateSample>,
}

/// Even steps of [`RunResult::exact_curve`].
pub const CURVE_POINTS: usize = 600;

/// The times of [`RunResult::exact_curve`].
fn curve_times(scene: &Scene, analytic: &AnalyticRun, reference: &AnalyticRun) -> Vec<f64> {
    let end = analytic.termination.time().min(scene.duration).max(reference.termination.time().min(scene.duration));
    let mut t: Vec<f64> = (0..=CURVE_POINTS).map(|i| end * i as f64 / CURVE_POINTS as f64).collect();
    t.extend(analytic.impacts.iter().chain(&reference.impacts).map(|i| i.t).filter(|&x| x <= end));
    t.sort_by(f64::total_cmp);
    t
}

/// The scene under its like-for-like reference law ([`compare::reference_law`]): the exact run the engine is
/// compared with.
pub fn reference_run(scene: &Scene) -> AnalyticRun {
    analytic::simulate_with(scene, &compare::reference_law(scene))
}

/// Runs one scene.
pub fn run_scene(scene: &Scene, options: &RunOptions) -> RunResult {
    let analytic = analytic::simulate(scene);
    let reference_law = compare::reference_law(scene);
    let reference =
        if reference_law == scene.contact { analytic.clone() } else { analytic::simulate_with(scene, &reference_law) };
    let laws = if options.all_laws { every_law(scene, &analytic, &reference) } else { Vec::new() };
    let (engine, comparison) = if options.analytic_only {
        (None, None)
    } else {
        let mut opts = options.engine.clone();
        opts.record_samples = true; // the trajectory metrics need them
        let e = engine::simulate(scene, &opts);
        let c = compare::compare(scene, &reference, &e);
        (Some(e), Some(c))
    };
    let exact_curve = if options.figures {
        curve_times(scene, &analytic, &reference).into_iter().map(|t| analytic.trajectory.sample(scene, t)).collect()
    } else {
        Vec::new()
    };
    RunResult { scene: scene.clone(), analytic, reference, laws, engine, comparison, exact_curve }
}

/// The scene under every law and friction model (the summary's `laws`, the impulse figures, the findings), in
/// parallel. A variant equal to a run already made is that run (the model is deterministic), and so is a
/// variant under which a run is the same ([`AnalyticRun::same_under`]: no impact, same persistent friction).
pub fn every_law(scene: &Scene, analytic: &AnalyticRun, reference: &AnalyticRun) -> Vec<AnalyticRun> {
    let variants: Vec<ContactLaw> = ImpactLaw::ALL
        .iter()
        .flat_map(|&law| FrictionModel::ALL.iter().map(move |&friction| ContactLaw { law, friction, ..scene.contact }))
        .collect();
    let mu = scene.contact.mu;
    // Without impacts, the frictionless variants share one run, which neither made run may be.
    let frictionless = ContactLaw { friction: FrictionModel::None, ..scene.contact };
    let base = (analytic.impacts.is_empty()
        && !analytic.same_under(&frictionless, mu)
        && !reference.same_under(&frictionless, mu))
    .then(|| analytic::simulate_with(scene, &frictionless));
    let made: Vec<&AnalyticRun> = [analytic, reference].into_iter().chain(base.as_ref()).collect();
    variants
        .par_iter()
        .map(|law| match made.iter().find(|r| r.law == *law) {
            Some(run) => (*run).clone(),
            None => match made.iter().find(|r| r.same_under(law, mu)) {
                Some(run) => AnalyticRun { law: *law, ..(*run).clone() },
                None => analytic::simulate_with(scene, law),
            },
        })
        .collect()
}
