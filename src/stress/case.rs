//! One stress case: a scene through both sides, each under `catch_unwind`, its analytic runs checked against
//! the invariants, and the engine's penetration and energy drift measured (measurements, not violations).

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

use serde::Serialize;

use super::invariants::{check_analytic, energy_scale, record_numbers};
use super::violation::{panic_message, Finding, ViolationKind};
use crate::analytic::{self, AnalyticRun};
use crate::compare;
use crate::engine::{self, EngineOptions, EngineRun};
use crate::scene::Scene;
use crate::trace::Termination;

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
    /// Analytic `(E_end - E_0) / E_scale` ([`super::invariants::energy_scale`]).
    pub analytic_energy_drift_rel: f64,
    /// Smallest exact gap seen by the sweeps (m).
    pub min_gap: f64,
    /// Gap evaluations of the certified sweeps.
    pub gap_evaluations: usize,
    /// Intervals the sweeps left uncertified (neither clear nor penetrating).
    pub uncertified_intervals: usize,
    /// Engine impacts (`None` without the engine side, or if it panicked).
    pub engine_impacts: Option<usize>,
    /// Largest penetration of the exact shape at the engine's pose (m).
    pub engine_max_penetration: Option<f64>,
    /// Engine `(E(horizon) - E_0) / E_scale`, horizon as in the comparison.
    pub engine_energy_drift_rel: Option<f64>,
    /// Reference `(E(horizon) - E_0) / E_scale`.
    pub reference_energy_drift_rel: Option<f64>,
    /// Reference impacts the engine did not have.
    pub missing_impacts: Option<usize>,
    /// Engine impacts the reference did not have.
    pub extra_impacts: Option<usize>,
    /// Wall time of the case (s).
    pub wall_seconds: f64,
}

/// The result of one case.
#[derive(Clone, Debug)]
pub struct CaseOutcome {
    /// The case's name.
    pub name: String,
    /// The case's scene file text (reproduces it).
    pub text: String,
    /// What went wrong, if anything.
    pub findings: Vec<Finding>,
    /// What the case measured.
    pub measurements: CaseMeasurements,
}

/// Runs `f`, turning a panic into a finding on `side`.
pub fn guarded<T>(side: &str, f: impl FnOnce() -> T) -> Result<T, Finding> {
    catch_unwind(AssertUnwindSafe(f))
        .map_err(|p| Finding::new(ViolationKind::Panic, side, format!("panicked: {}", panic_message(p.as_ref()))))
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
    }
}

/// Engine outputs that must be finite, and an early stop.
pub fn check_engine(run: &EngineRun) -> Vec<Finding> {
    let mut out = Vec::new();
    if let Some(r) = run.impacts.iter().find(|r| !record_numbers(r).iter().all(|x| x.is_finite())) {
        out.push(Finding::new(ViolationKind::NonFinite, "engine", format!("impact record {r:?}")));
    }
    let fs = &run.final_state;
    let n = [fs.position[0], fs.position[1], fs.angle, fs.velocity[0], fs.velocity[1], fs.angular_velocity];
    if !n.iter().all(|x| x.is_finite()) || !run.max_penetration.is_finite() {
        out.push(Finding::new(
            ViolationKind::NonFinite,
            "engine",
            format!("final state {fs:?}, max penetration {}", run.max_penetration),
        ));
    }
    if let Some(s) = run.samples.iter().find(|s| {
        !(s.position.iter().chain(&s.velocity).all(|x| x.is_finite())
            && s.angle.is_finite()
            && s.kinetic_energy.is_finite())
    }) {
        out.push(Finding::new(ViolationKind::NonFinite, "engine", format!("sample {s:?}")));
    }
    for w in run.warnings.iter().filter(|w| w.starts_with("stopped after")) {
        out.push(Finding::new(ViolationKind::EngineStopped, "engine", w.clone()));
    }
    out
}

/// Runs one scene: the scene's own law and the Newton + Coulomb reference are checked; the engine (if `engine`)
/// is run with samples and compared with the reference.
pub fn run_case(name: &str, text: &str, scene: &Scene, engine: bool) -> CaseOutcome {
    let start = Instant::now();
    let mut findings = Vec::new();
    let mut m = CaseMeasurements {
        shape: scene.body.shape.kind().to_string(),
        law: scene.contact.law.name().to_string(),
        friction: scene.contact.friction.name().to_string(),
        min_gap: f64::INFINITY,
        ..CaseMeasurements::default()
    };
    let check = |run: &AnalyticRun, side: &str, m: &mut CaseMeasurements, findings: &mut Vec<Finding>| match guarded(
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
            findings.push(Finding::new(f.kind, side, format!("the invariant check {}", f.detail)));
            None
        }
    };
    let own = guarded("analytic", || analytic::simulate(scene));
    if let Ok(run) = &own {
        m.analytic_impacts = run.impacts.len();
        m.termination = reason(&run.termination).to_string();
        if let Some(c) = check(run, "analytic", &mut m, &mut findings) {
            m.analytic_energy_drift_rel = c.energy_drift_rel;
        }
    }
    let reference_law = compare::reference_law(scene);
    let reference = match &own {
        Ok(run) if reference_law == scene.contact => Ok(run.clone()),
        _ => guarded("reference", || crate::pipeline::reference_run(scene)),
    };
    if let Ok(run) = &reference {
        m.reference_impacts = run.impacts.len();
        if reference_law != scene.contact {
            check(run, "reference", &mut m, &mut findings);
        }
    }
    for r in [&own, &reference] {
        if let Err(f) = r {
            if !findings.contains(f) {
                findings.push(f.clone());
            }
        }
    }
    if engine {
        let options = EngineOptions { record_samples: true, ..EngineOptions::default() };
        match guarded("engine", || engine::simulate(scene, &options)) {
            Ok(e) => {
                findings.extend(check_engine(&e));
                m.engine_impacts = Some(e.impacts.len());
                m.engine_max_penetration = Some(e.max_penetration);
                if let Ok(reference) = &reference {
                    match guarded("comparison", || compare::compare(scene, reference, &e)) {
                        Ok(c) => {
                            let scale = energy_scale(scene);
                            m.engine_energy_drift_rel = Some(c.run.energy_drift_engine / scale);
                            m.reference_energy_drift_rel = Some(c.run.energy_drift_reference / scale);
                            m.missing_impacts = Some(c.missing.len());
                            m.extra_impacts = Some(c.extra.len());
                        }
                        Err(f) => findings.push(f),
                    }
                }
            }
            Err(f) => findings.push(f),
        }
    }
    m.wall_seconds = start.elapsed().as_secs_f64();
    CaseOutcome { name: name.to_string(), text: text.to_string(), findings, measurements: m }
}
