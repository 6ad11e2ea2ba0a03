//! Near-degenerate geometry: a very flat parabola (`p1 = 1e-4`, half width 1 m: 0.1 mm high, radius of
//! curvature 5 km at its apex) and a very sharp one (`p1 = 1e3`, 1 m high, 6 cm wide), spinning and dropped on
//! a floor, frictionless and with Coulomb friction. The exact model must not penetrate and its search must not
//! give up; the engine's collision polygon and penetration are recorded.

use std::time::Instant;

use serde::Serialize;

use super::{analytic_checked, build, require};
use crate::engine::{self, EngineOptions};
use crate::model::{EngineId, FrictionModel, ImpactLaw};
use crate::scene::file::ShapeFile;
use crate::stress::case::{check_engine, reason};
use crate::stress::scene_text;
use crate::stress::violation::Violation;
use crate::trace::Termination;

/// One degenerate dome.
#[derive(Clone, Debug, Serialize)]
pub struct DegenerateRow {
    /// Unique label (also the scene's name).
    pub label: String,
    /// The engine run beside the exact model.
    pub engine: EngineId,
    /// Curvature coefficient `p1` of the dome (1/m).
    pub p1: f64,
    /// Half width of the dome (m).
    pub half_width: f64,
    /// Friction model (`none` or `coulomb`).
    pub friction: String,
    /// Analytic impacts.
    pub impacts: usize,
    /// How the analytic run ended, as summary.json names it (`duration`, `accumulation`, ...).
    pub termination: String,
    /// Smallest exact gap the certified sweep saw (m).
    pub min_gap: f64,
    /// Event searches (flight segments) of the analytic run.
    pub searches: usize,
    /// Wall time of the analytic run (s).
    pub analytic_seconds: f64,
    /// Engine impacts.
    pub engine_impacts: usize,
    /// Largest penetration of the exact shape at the engine's pose (m).
    pub engine_max_penetration: f64,
    /// Relative area error of the engine's collision polygon.
    pub engine_area_error: f64,
    /// The scene file that reproduces the row.
    pub toml: String,
    /// Invariant findings and failed requirements.
    pub findings: Vec<Violation>,
}

impl_row!(DegenerateRow, |self| {
    format!(
        "{:<26} p1 = {:.0e}, w = {:.3}: {} impacts, {}, min gap {:.3e} m, {} searches in {:.2e} s; engine {} impacts, \
             // Fixed digits, not `present::number`: a row of the stress report, one case per line, read down its columns.
             penetration {:.3e} m, polygon area error {:+.2e}",
        self.label,
        self.p1,
        self.half_width,
        self.impacts,
        self.termination,
        self.min_gap,
        self.searches,
        self.analytic_seconds,
        self.engine_impacts,
        self.engine_max_penetration,
        self.engine_area_error
    )
});

/// A dome `p1`, half width `w` (height `p1 w^2`, centre of mass half way up), spinning at 2 rad/s.
pub fn dome(engine: EngineId, label: &str, p1: f64, w: f64, mu: Option<f64>) -> DegenerateRow {
    let label = &format!("{label}-{engine}");
    let height = p1 * w * w;
    let reach = (w * w + height * height).sqrt();
    let shape = ShapeFile::Parabola { p1, p2: 0.5 * height, half_width: w };
    let body = scene_text::body(1.0, reach * reach / 3.0, [0.0, 1.0 + reach], 2.5, [0.5, 0.0], 2.0, shape);
    let friction = if mu.is_some() { FrictionModel::Coulomb } else { FrictionModel::None };
    let what =
        // A generated scene's description: the number as the scene file has it (`{:e}`, Rust's shortest round-trip).
        format!("dome p1 = {p1:e}, half width {w} m, spinning, dropped on a floor, friction {}", friction.name());
    let mut file = scene_text::scene_file(label, &what, 2.0, [0.0, -9.81], body);
    file.obstacles.push(scene_text::line("floor", [0.0, 0.0], [1.0, 0.0]));
    file.contact = scene_text::contact(ImpactLaw::Newton, friction, 0.5, mu);
    let (toml, scene) = build(&file, &what);
    let start = Instant::now();
    let (run, check) = analytic_checked(&scene);
    let analytic_seconds = start.elapsed().as_secs_f64();
    let mut findings = check.findings;
    require(&mut findings, label, !matches!(run.termination, Termination::SearchFailed { .. }), || {
        run.termination.to_string()
    });
    let e = engine::simulate(engine, &scene, &EngineOptions::default());
    findings.extend(check_engine(engine, &e));
    DegenerateRow {
        label: label.to_string(),
        engine,
        p1,
        half_width: w,
        friction: friction.name().into(),
        impacts: run.impacts.len(),
        termination: reason(&run.termination).to_string(),
        min_gap: check.min_gap,
        searches: run.stats.searches,
        analytic_seconds,
        engine_impacts: e.impacts.len(),
        engine_max_penetration: e.max_penetration,
        engine_area_error: e.shape.area_error,
        toml,
        findings,
    }
}

/// The flat and the sharp dome, frictionless and with Coulomb friction, beside each of `engines`, not yet run.
pub fn cases(engines: &[EngineId]) -> Vec<Box<dyn FnOnce() -> DegenerateRow + Send>> {
    // Half width of the sharp dome, 1 m high.
    let sharp = (1e-3f64).sqrt();
    let mut c: Vec<Box<dyn FnOnce() -> DegenerateRow + Send>> = Vec::new();
    for &e in engines {
        c.push(Box::new(move || dome(e, "degenerate-flat", 1e-4, 1.0, None)));
        c.push(Box::new(move || dome(e, "degenerate-flat-coulomb", 1e-4, 1.0, Some(0.3))));
        c.push(Box::new(move || dome(e, "degenerate-sharp", 1e3, sharp, None)));
        c.push(Box::new(move || dome(e, "degenerate-sharp-coulomb", 1e3, sharp, Some(0.3))));
    }
    c
}
