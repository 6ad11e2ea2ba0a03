//! One stress case: a scene through every side (the stages of [`crate::sides`], each under `catch_unwind`), its
//! analytic runs checked against the invariants, and each engine's penetration and energy drift measured
//! (measurements, not violations).

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

use serde::Serialize;

use super::invariants::{check_analytic, energy_scale, record_numbers};
use super::violation::{panic_message, Violation, ViolationKind};
use crate::analytic::AnalyticRun;
use crate::engine::{EngineOptions, EngineRun};
use crate::model::{EngineId, Side};
use crate::scene::Scene;
use crate::sides;
use crate::trace::{EngineNote, Termination};

/// What one case measured.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct CaseMeasurements {
    /// The body's shape kind (`parabola`, `circle`, `box`, `polygon`).
    pub shape: String,
    /// The scene's impact law.
    pub law: String,
    /// The scene's friction model.
    pub friction: String,
    /// Impacts of the scene's own law.
    pub analytic_impacts: usize,
    /// `duration`, `accumulation`, `impact-limit`, `search-failed` (empty if the side panicked).
    pub termination: String,
    /// Impacts of the Newton + Coulomb reference.
    pub reference_impacts: usize,
    /// Impacts with an "energy gained" warning, in the scene's law and the reference.
    pub flagged_energy_gains: usize,
    /// Analytic `(E_end - E_0) / E_scale` (`super::invariants::energy_scale`).
    pub analytic_energy_drift_rel: f64,
    /// Smallest exact gap seen by the sweeps (m).
    pub min_gap: f64,
    /// Gap evaluations of the certified sweeps.
    pub gap_evaluations: usize,
    /// Intervals the sweeps left uncertified (neither clear nor penetrating).
    pub uncertified_intervals: usize,
    /// Each engine's run that did not panic, in the order asked.
    pub engines: Vec<EngineCase>,
    /// Wall time of the case (s).
    pub wall_seconds: f64,
}

/// What one engine's run of a case measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EngineCase {
    /// The engine.
    pub engine: EngineId,
    /// Engine impacts.
    pub impacts: usize,
    /// Largest penetration of the exact shape at the engine's pose (m).
    pub max_penetration: f64,
    /// Engine `(E(horizon) - E_0) / E_scale`, horizon as in the comparison (`None` without a reference).
    pub energy_drift_rel: Option<f64>,
    /// Reference `(E(horizon) - E_0) / E_scale`.
    pub reference_energy_drift_rel: Option<f64>,
    /// Reference impacts the engine did not have.
    pub missing_impacts: Option<usize>,
    /// Engine impacts the reference did not have.
    pub extra_impacts: Option<usize>,
}

/// The result of one case.
#[derive(Clone, Debug)]
pub struct CaseOutcome {
    /// The case's name.
    pub name: String,
    /// The case's scene file text (reproduces it).
    pub text: String,
    /// What went wrong, if anything.
    pub findings: Vec<Violation>,
    /// What the case measured.
    pub measurements: CaseMeasurements,
}

/// Runs `f`, turning a panic into a finding on `side`.
pub fn guarded<T>(side: Side, f: impl FnOnce() -> T) -> Result<T, Violation> {
    catch_unwind(AssertUnwindSafe(f))
        .map_err(|p| Violation::new(ViolationKind::Panic, side, format!("panicked: {}", panic_message(p.as_ref()))))
}

/// The termination's reason as in summary.json.
pub fn reason(t: &Termination) -> &'static str {
    match t {
        Termination::Duration { .. } => "duration",
        Termination::Accumulation { .. } => "accumulation",
        Termination::ImpactLimit { .. } => "impact-limit",
        Termination::SearchFailed { .. } => "search-failed",
        Termination::Inadmissible { .. } => "inadmissible",
        Termination::Painleve { .. } => "painleve",
        Termination::BudgetExhausted { .. } => "budget-exhausted",
    }
}

/// Engine outputs that must be finite, and an early stop.
pub fn check_engine(id: EngineId, run: &EngineRun) -> Vec<Violation> {
    let engine = Side::Engine(id);
    let mut out = Vec::new();
    if let Some(r) = run.impacts.iter().find(|r| !record_numbers(r).iter().all(|x| x.is_finite())) {
        out.push(Violation::new(ViolationKind::NonFinite, engine, format!("impact record {r:?}")));
    }
    let fs = &run.final_state;
    let n = [fs.position[0], fs.position[1], fs.angle, fs.velocity[0], fs.velocity[1], fs.angular_velocity];
    if !n.iter().all(|x| x.is_finite()) || !run.max_penetration.is_finite() {
        out.push(Violation::new(
            ViolationKind::NonFinite,
            engine,
            format!("final state {fs:?}, max penetration {}", run.max_penetration),
        ));
    }
    if let Some(s) = run.samples.iter().find(|s| {
        let b = s.state;
        !([b.position.x, b.position.y, b.velocity.x, b.velocity.y, b.omega].iter().all(|x| x.is_finite())
            && b.angle.is_finite()
            && s.kinetic_energy.is_finite())
    }) {
        out.push(Violation::new(ViolationKind::NonFinite, engine, format!("sample {s:?}")));
    }
    // A scene refused before the engine is built is beyond that engine's numbers (`engine::limits`): the declared
    // outcome (engine failed, with the reason), not an engine that broke on a scene it took.
    let stopped = |n: &&EngineNote| {
        matches!(n, EngineNote::Stopped { .. })
            && !matches!(n, EngineNote::Stopped { why: crate::trace::EngineStop::Refused { .. }, .. })
    };
    for w in run.notes.iter().filter(stopped) {
        out.push(Violation::new(ViolationKind::EngineStopped, engine, w.to_string()));
    }
    out
}

/// Runs one scene: the scene's own law and the Newton + Coulomb reference are checked; each of `engines` is run
/// with samples and compared with the reference.
pub fn run_case(name: &str, text: &str, scene: &Scene, engines: &[EngineId]) -> CaseOutcome {
    let start = Instant::now();
    let mut findings = Vec::new();
    let mut m = CaseMeasurements {
        shape: scene.body.shape.kind().to_string(),
        law: scene.contact.law.name().to_string(),
        friction: scene.contact.friction.name().to_string(),
        min_gap: f64::INFINITY,
        ..CaseMeasurements::default()
    };
    let check = |run: &AnalyticRun, side: Side, m: &mut CaseMeasurements, findings: &mut Vec<Violation>| match guarded(
        side,
        || check_analytic(scene, run, side),
    ) {
        Ok(mut c) => {
            m.flagged_energy_gains += c.flagged_impacts;
            m.min_gap = m.min_gap.min(c.min_gap);
            m.gap_evaluations += c.gap_evaluations;
            m.uncertified_intervals += c.uncertified;
            findings.append(&mut c.findings);
            Some(c)
        }
        Err(f) => {
            findings.push(Violation::new(f.kind, side, format!("the invariant check {}", f.detail)));
            None
        }
    };
    let analytic = Side::Analytic;
    let own = guarded(analytic, || sides::analytic(scene));
    if let Ok(run) = &own {
        m.analytic_impacts = run.impacts.len();
        m.termination = reason(&run.termination).to_string();
        if let Some(c) = check(run, analytic, &mut m, &mut findings) {
            m.analytic_energy_drift_rel = c.energy_drift_rel;
        }
    }
    let reference_side = Side::Reference;
    let reference = guarded(reference_side, || sides::reference(scene, own.as_ref().ok()));
    if let Ok(run) = &reference {
        m.reference_impacts = run.impacts.len();
        if own.as_ref().is_ok_and(|own| own.law != run.law) {
            check(run, reference_side, &mut m, &mut findings);
        }
    }
    for r in [&own, &reference] {
        if let Err(f) = r {
            if !findings.contains(f) {
                findings.push(f.clone());
            }
        }
    }
    if let Ok(reference) = &reference {
        let options = EngineOptions::default();
        for &id in engines {
            match guarded(Side::Engine(id), || sides::engine(scene, id, reference, &options)) {
                Ok(side) => {
                    let (e, c) = (&side.run, &side.comparison);
                    findings.extend(check_engine(id, e));
                    let scale = energy_scale(scene);
                    m.engines.push(EngineCase {
                        engine: id,
                        impacts: e.impacts.len(),
                        max_penetration: e.max_penetration,
                        energy_drift_rel: Some(c.run.energy_drift_engine / scale),
                        reference_energy_drift_rel: Some(c.run.energy_drift_reference / scale),
                        missing_impacts: Some(c.missing.len()),
                        extra_impacts: Some(c.extra.len()),
                    });
                }
                Err(f) => findings.push(f),
            }
        }
    }
    m.wall_seconds = start.elapsed().as_secs_f64();
    CaseOutcome { name: name.to_string(), text: text.to_string(), findings, measurements: m }
}
