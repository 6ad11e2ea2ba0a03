//! Accumulation of impacts: bodies bouncing on a floor with `e < 1` must end as
//! [`Termination::Accumulation`], never hang. For a disk dropped from rest from height `h` (gap) the impact times
//! are `t_n = t1 (1 + 2 sum_{k<n} e^k)` with `t1 = sqrt(2 h / g)`, and the accumulation time is
//! `t1 (1 + e) / (1 - e)` exactly; the normal motion of a disk does not depend on friction (`B = 0`), so the
//! same holds for an oblique disk with Coulomb friction under every law.

use std::time::Instant;

use serde::Serialize;

use super::{analytic_checked, build, opt, require};
use crate::model::{FrictionModel, ImpactLaw};
use crate::scene::file::ShapeFile;
use crate::stress::case::reason;
use crate::stress::scene_text;
use crate::stress::violation::Violation;
use crate::trace::Termination;

/// Restitution coefficients of the bouncing disk.
pub const RESTITUTIONS: [f64; 7] = [0.0, 0.2, 0.5, 0.8, 0.9, 0.95, 0.99];
/// Drop height of the disk (gap, m).
pub const DROP: f64 = 5.0;
/// The accumulation time's required relative accuracy. The run extrapolates from the ratio of its last two
/// flights, exactly `e` for a disk, so only round-off of summed impact times remains (~1e-16 per impact, a few
/// thousand impacts): 1e-9 leaves a wide margin.
pub const TIME_REL_TOL: f64 = 1e-9;
/// Wall-clock bound on one analytic run (s). The longest (e = 0.99) has ~1600 impacts at a few microseconds
/// each; 1 s is a bound against hanging, three orders above the expected time.
pub const WALL_LIMIT: f64 = 1.0;

/// One bouncing body.
#[derive(Clone, Debug, Serialize)]
pub struct AccumulationRow {
    /// Unique label (also the scene's name).
    pub label: String,
    /// Coefficient of restitution `e`.
    pub restitution: f64,
    /// How the analytic run ended, as summary.json names it (`duration`, `accumulation`, ...).
    pub termination: String,
    /// The run's end (the accumulation time when it accumulates) (s).
    pub t_end: f64,
    /// The closed-form accumulation time, where there is one (s).
    pub t_exact: Option<f64>,
    /// `(t_end - t_exact) / t_exact`, where there is a closed form.
    pub rel_error: Option<f64>,
    /// Impacts resolved before the run ended.
    pub impacts: usize,
    /// Wall time of the analytic run (s).
    pub wall_seconds: f64,
    /// The scene file that reproduces the row.
    pub toml: String,
    /// Invariant findings and failed requirements.
    pub findings: Vec<Violation>,
}

impl_row!(AccumulationRow, |self| {
    format!(
        // Fixed digits, not `present::number`: a row of the stress report, one case per line, read down its columns.
        "{:<32} e = {:<4}: {:<12} at t = {:.9} s (exact {}, rel. error {}), {} impacts, {:.2e} s wall",
        self.label,
        self.restitution,
        self.termination,
        self.t_end,
        opt(self.t_exact),
        opt(self.rel_error),
        self.impacts,
        self.wall_seconds
    )
});

/// One bouncing-body case.
pub struct Case {
    label: String,
    what: String,
    shape: ShapeFile,
    inertia: f64,
    /// Centre-of-mass height above the floor (m).
    height: f64,
    angle: f64,
    velocity_x: f64,
    law: ImpactLaw,
    friction: FrictionModel,
    e: f64,
    mu: Option<f64>,
    /// Closed-form accumulation time.
    exact: Option<f64>,
}

/// Runs one case.
pub fn run(c: Case) -> AccumulationRow {
    let label = c.label.as_str();
    // Long enough to reach the accumulation (1.5 times the closed form, or 30 s).
    let duration = c.exact.map_or(30.0, |t| 1.5 * t + 1.0);
    let body = scene_text::body(1.0, c.inertia, [0.0, c.height], c.angle, [c.velocity_x, 0.0], 0.0, c.shape);
    let mut file = scene_text::scene_file(label, &c.what, duration, [0.0, -9.81], body);
    file.obstacles.push(scene_text::line("floor", [0.0, 0.0], [1.0, 0.0]));
    file.contact = scene_text::contact(c.law, c.friction, c.e, c.mu);
    let (toml, scene) = build(&file, &c.what);
    let start = Instant::now();
    let (run, check) = analytic_checked(&scene);
    let wall_seconds = start.elapsed().as_secs_f64();
    let t_end = run.termination.time();
    let rel_error = c.exact.map(|t| (t_end - t) / t);
    let mut findings = check.findings;
    let accumulates = matches!(run.termination, Termination::Accumulation { .. });
    if c.exact.is_some() {
        require(&mut findings, label, accumulates, || format!("ended as {}", run.termination));
        require(&mut findings, label, rel_error.is_some_and(|e| e.abs() <= TIME_REL_TOL), || {
            format!("accumulation time {t_end} s vs exact {} s: rel. error {}", opt(c.exact), opt(rel_error))
        });
    }
    require(&mut findings, label, !matches!(run.termination, Termination::SearchFailed { .. }), || {
        run.termination.to_string()
    });
    require(&mut findings, label, wall_seconds <= WALL_LIMIT, || {
        format!("the analytic run took {} (> {WALL_LIMIT} s)", crate::present::number::seconds(wall_seconds))
    });
    AccumulationRow {
        label: label.to_string(),
        restitution: c.e,
        termination: reason(&run.termination).to_string(),
        t_end,
        t_exact: c.exact,
        rel_error,
        impacts: run.impacts.len(),
        wall_seconds,
        toml,
        findings,
    }
}

fn disk_time(e: f64) -> f64 {
    (2.0 * DROP / 9.81f64).sqrt() * (1.0 + e) / (1.0 - e)
}

/// Every case, not yet run.
pub fn cases() -> Vec<Case> {
    let disk = || ShapeFile::Circle { radius: 0.5 };
    let mut rows = Vec::new();
    for e in RESTITUTIONS {
        let label = format!("accumulation-disk-e{e}");
        rows.push(Case {
            label: label.clone(),
            what: format!("disk dropped from {DROP} m, e = {e}"),
            shape: disk(),
            inertia: 0.125,
            height: DROP + 0.5,
            angle: 0.0,
            velocity_x: 0.0,
            law: ImpactLaw::Newton,
            friction: FrictionModel::None,
            e,
            mu: None,
            exact: Some(disk_time(e)),
        });
    }
    for law in ImpactLaw::ALL {
        let label = format!("accumulation-disk-oblique-{}", law.name());
        rows.push(Case {
            label: label.clone(),
            what: format!("disk dropped from {DROP} m moving at 2 m/s, Coulomb mu = 0.3, {} law, e = 0.5", law.name()),
            shape: disk(),
            inertia: 0.125,
            height: DROP + 0.5,
            angle: 0.0,
            velocity_x: 2.0,
            law,
            friction: FrictionModel::Coulomb,
            e: 0.5,
            mu: Some(0.3),
            exact: Some(disk_time(0.5)),
        });
    }
    let boxed = || ShapeFile::Box { half_extents: [0.4, 0.25] };
    for (label, angle, exact, what) in [
        ("accumulation-box-flat", 0.0, Some(disk_time(0.5)), "box landing flat (two corners at once), e = 0.5"),
        ("accumulation-box-tilted", 0.2, None, "box landing on a corner at 0.2 rad, e = 0.5 (rocks on its corners)"),
    ] {
        rows.push(Case {
            label: label.into(),
            what: what.into(),
            shape: boxed(),
            inertia: 0.074,
            height: DROP + 0.25,
            angle,
            velocity_x: 0.0,
            law: ImpactLaw::Newton,
            friction: FrictionModel::None,
            e: 0.5,
            mu: None,
            exact,
        });
    }
    rows.push(Case {
        label: "accumulation-dome-apex".into(),
        what: "dome upside down landing on its apex, e = 0.5".into(),
        shape: ShapeFile::Parabola { p1: 2.0, p2: 0.3, half_width: 0.5 },
        inertia: 0.05,
        height: DROP + 0.3,
        angle: std::f64::consts::PI,
        velocity_x: 0.0,
        law: ImpactLaw::Newton,
        friction: FrictionModel::None,
        e: 0.5,
        mu: None,
        exact: Some(disk_time(0.5)),
    });
    rows
}

/// Every case, as closures.
pub fn closures() -> Vec<Box<dyn FnOnce() -> AccumulationRow + Send>> {
    cases().into_iter().map(|c| Box::new(move || run(c)) as Box<dyn FnOnce() -> AccumulationRow + Send>).collect()
}

/// Every case, run.
pub fn accumulation() -> Vec<AccumulationRow> {
    cases().into_iter().map(run).collect()
}
