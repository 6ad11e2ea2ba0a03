//! Very long runs: 10^4 impacts of a body bouncing elastically (`e = 1`, frictionless, no gravity) between two
//! parallel lines, with `analytic.max_impacts` raised. Newton's frictionless law with `e = 1` conserves kinetic
//! energy exactly at every impact (single or simultaneous), so any drift of the exact model is round-off; the
//! engine's drift is recorded.

use std::time::Instant;

use serde::Serialize;

use super::{build, require};
use crate::engine::{self, EngineOptions};
use crate::model::{EngineId, FrictionModel, ImpactLaw, Side};
use crate::scene::file::ShapeFile;
use crate::stress::case::{check_engine, reason};
use crate::stress::invariants::check_analytic;
use crate::stress::scene_text;
use crate::stress::violation::Violation;
use crate::trace::Termination;

/// Impacts of the disk's run.
pub const DISK_IMPACTS: usize = 10_000;
/// Required bound on the exact model's relative energy drift over the run. Each impact reverses the normal
/// velocity with relative round-off ~1e-16; over 10^4 impacts a random walk gives ~1e-14 and a systematic bias
/// at most ~1e-12, so 1e-9 (the bound) holds with a wide margin unless something is wrong.
pub const DRIFT_TOL: f64 = 1e-9;

/// One long run.
#[derive(Clone, Debug, Serialize)]
pub struct LongRunRow {
    /// Unique label (also the scene's name).
    pub label: String,
    /// The engine run beside the exact model.
    pub engine: EngineId,
    /// Analytic impacts.
    pub analytic_impacts: usize,
    /// How the analytic run ended, as summary.json names it (`duration`, `accumulation`, ...).
    pub termination: String,
    /// `(E_end - E_0) / E_0` of the exact model.
    pub analytic_drift_rel: f64,
    /// Largest `|E - E_0| / E_0` after any impact.
    pub analytic_max_drift_rel: f64,
    /// Engine impacts.
    pub engine_impacts: usize,
    /// `(E_end - E_0) / E_0` of the engine.
    pub engine_drift_rel: f64,
    /// Largest penetration of the exact shape at the engine's pose (m).
    pub engine_max_penetration: f64,
    /// Wall time of the analytic run (s).
    pub analytic_seconds: f64,
    /// Wall time of the engine run (s).
    pub engine_seconds: f64,
    /// The scene file that reproduces the row.
    pub toml: String,
    /// Invariant findings and failed requirements.
    pub findings: Vec<Violation>,
}

impl_row!(LongRunRow, |self| {
    format!(
        "{:<14} analytic {} impacts ({}), drift {:+.3e} (max {:.3e}) in {:.3} s; engine {} impacts, drift {:+.3e}, \
             // Fixed digits, not `present::number`: a row of the stress report, one case per line, read down its columns.
             penetration {:.3e} m, in {:.3} s",
        self.label,
        self.analytic_impacts,
        self.termination,
        self.analytic_drift_rel,
        self.analytic_max_drift_rel,
        self.analytic_seconds,
        self.engine_impacts,
        self.engine_drift_rel,
        self.engine_max_penetration,
        self.engine_seconds
    )
});

/// One long run: a body of mass 1 kg starting at `(0, 1)` between the floor `y = 0` and the ceiling `y = 2`,
/// elastic impacts, no gravity.
struct LongRun<'a> {
    /// The scene's name, and the row's label.
    label: &'a str,
    /// The scene's description.
    what: &'a str,
    shape: ShapeFile,
    /// Moment of inertia (kg m^2).
    inertia: f64,
    /// Initial velocity (m/s) and angular velocity (rad/s).
    velocity: [f64; 2],
    omega: f64,
    /// Simulated time (s).
    duration: f64,
    /// The exact impact count, where known (checked with the run ending at its duration).
    expected_impacts: Option<usize>,
}

fn long_run(engine: EngineId, case: LongRun) -> LongRunRow {
    let LongRun { label, what, shape, inertia, velocity, omega, duration, expected_impacts } = case;
    let body = scene_text::body(1.0, inertia, [0.0, 1.0], 0.0, velocity, omega, shape);
    let mut file = scene_text::scene_file(label, what, duration, [0.0, 0.0], body);
    file.obstacles.push(scene_text::line("floor", [0.0, 0.0], [1.0, 0.0]));
    file.obstacles.push(scene_text::line("ceiling", [0.0, 2.0], [1.0, 0.0]));
    file.contact = scene_text::contact(ImpactLaw::Newton, FrictionModel::None, 1.0, None);
    file.analytic.max_impacts = 2 * DISK_IMPACTS;
    let (toml, scene) = build(&file, what);
    let start = Instant::now();
    let run = crate::analytic::simulate(&scene);
    let analytic_seconds = start.elapsed().as_secs_f64();
    let check = check_analytic(&scene, &run, Side::Analytic);
    let body = &scene.body;
    let e0 = body.kinetic_energy(&scene.initial);
    let max_drift =
        run.trajectory.pieces.iter().map(|(_, s)| (body.kinetic_energy(s) - e0).abs() / e0).fold(0.0, f64::max);
    let drift = (run.final_state.kinetic_energy - e0) / e0;
    let mut findings = check.findings;
    require(&mut findings, label, drift.abs() <= DRIFT_TOL && max_drift <= DRIFT_TOL, || {
        // Fixed digits, not `present::number`: a row of the stress report, one case per line, read down its columns.
        format!("analytic energy drift {drift:+.3e} (max {max_drift:.3e}) > {DRIFT_TOL}")
    });
    if let Some(n) = expected_impacts {
        require(&mut findings, label, run.impacts.len() == n, || {
            format!("{} impacts, expected {n}", run.impacts.len())
        });
        require(&mut findings, label, matches!(run.termination, Termination::Duration { .. }), || {
            run.termination.to_string()
        });
    }
    let e = engine::simulate(engine, &scene, &EngineOptions::default());
    let engine_seconds = e.wall_seconds;
    findings.extend(check_engine(engine, &e));
    let engine_e = e.final_state.kinetic_energy;
    LongRunRow {
        label: label.to_string(),
        engine,
        analytic_impacts: run.impacts.len(),
        termination: reason(&run.termination).to_string(),
        analytic_drift_rel: drift,
        analytic_max_drift_rel: max_drift,
        engine_impacts: e.impacts.len(),
        engine_drift_rel: (engine_e - e0) / e0,
        engine_max_penetration: e.max_penetration,
        analytic_seconds,
        engine_seconds,
        toml,
        findings,
    }
}

/// A disk of radius 0.5 m between lines 2 m apart at 50 m/s (a flight of 1 m every 20 ms): its impacts fall at
/// `0.01 + 0.02 k` s, so 200 s hold exactly 10^4.
pub fn disk(engine: EngineId) -> LongRunRow {
    long_run(
        engine,
        LongRun {
            label: &format!("long-run-disk-{engine}"),
            what: "disk bouncing elastically between two parallel lines, 10^4 impacts",
            shape: ShapeFile::Circle { radius: 0.5 },
            inertia: 0.125,
            velocity: [0.3, 50.0],
            omega: 0.0,
            duration: 200.0,
            expected_impacts: Some(DISK_IMPACTS),
        },
    )
}

/// A spinning box between the same lines (corner impacts, occasionally two corners nearly together).
pub fn spinning_box(engine: EngineId) -> LongRunRow {
    long_run(
        engine,
        LongRun {
            label: &format!("long-run-box-{engine}"),
            what: "box spinning and bouncing elastically between two parallel lines",
            shape: ShapeFile::Box { half_extents: [0.3, 0.2] },
            inertia: 0.0433,
            velocity: [0.3, 60.0],
            omega: 2.0,
            duration: 200.0,
            expected_impacts: None,
        },
    )
}

/// Both long runs beside each of `engines`, not yet run.
pub fn cases(engines: &[EngineId]) -> Vec<Box<dyn FnOnce() -> LongRunRow + Send>> {
    let mut c: Vec<Box<dyn FnOnce() -> LongRunRow + Send>> = Vec::new();
    for &e in engines {
        c.push(Box::new(move || disk(e)));
        c.push(Box::new(move || spinning_box(e)));
    }
    c
}
