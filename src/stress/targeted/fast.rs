//! Very fast bodies: a small disk and a small box flying at a floor at 1 to 1e4 m/s (no gravity), with the
//! engine's CCD off and on, `dt` = 1 ms. The exact model has one impact at `T_CONTACT`; the engine's tunnelling
//! is recorded: its missing impacts, how deep the exact shape went into the floor, and whether the body ended
//! beyond the floor.

use nalgebra::Vector2;
use serde::Serialize;

use super::{analytic_checked, build, require};
use crate::engine::EngineOptions;
use crate::engine_settings::{Role, Value};
use crate::geometry::Shape;
use crate::model::{EngineId, FrictionModel, ImpactLaw};
use crate::scene::file::ShapeFile;
use crate::sides;
use crate::stress::case::check_engine;
use crate::stress::scene_text;
use crate::stress::violation::Violation;

/// Speeds (m/s).
pub const SPEEDS: [f64; 5] = [1.0, 10.0, 100.0, 1e3, 1e4];
/// Exact contact time (s): 10.5 engine steps of 1 ms.
pub const T_CONTACT: f64 = 0.0105;
/// Required accuracy of the exact impact time (s): the start gap is `speed T_CONTACT` and the flight is a straight
/// line, so the time is exact to the round-off of the gap over the speed (1e-16 relative) and the bisection
/// bracket (1e-13 s).
pub const TIME_TOL: f64 = 1e-12;

/// One fast body.
#[derive(Clone, Debug, Serialize)]
pub struct FastRow {
    /// Unique label (also the scene's name).
    pub label: String,
    /// The engine run.
    pub engine: EngineId,
    /// The body: `disk` or `box`.
    pub shape: String,
    /// Impact speed (m/s).
    pub speed: f64,
    /// Whether the engine's continuous collision detection was on.
    pub ccd: bool,
    /// Analytic impacts (exactly 1 is required).
    pub analytic_impacts: usize,
    /// `t - T_CONTACT` of the analytic impact (s).
    pub analytic_time_error: Option<f64>,
    /// Engine impacts.
    pub engine_impacts: usize,
    /// Reference impacts without an engine impact.
    pub missing: usize,
    /// Deepest penetration of the exact shape into the floor at the engine's pose (m).
    pub max_penetration: f64,
    /// The engine's body ended with its centre of mass beyond the floor.
    pub tunnelled: bool,
    /// The engine's final normal velocity (m/s; exact: +speed, moving away).
    pub engine_final_vy: f64,
    /// Wall time of the engine run (s).
    pub engine_seconds: f64,
    /// The scene file that reproduces the row.
    pub toml: String,
    /// Invariant findings and failed requirements.
    pub findings: Vec<Violation>,
}

impl_row!(FastRow, |self| {
    format!(
        "{:<8} {:<4} {:>7.0e} m/s ccd {:<5}: analytic {} impact(s) (dt {}), engine {} impact(s), missing {}, \
             // Fixed digits, not `present::number`: a row of the stress report, one case per line, read down its columns.
             penetration {:.3e} m, tunnelled {}, final vy {:+.3e} m/s",
        self.engine,
        self.shape,
        self.speed,
        self.ccd,
        self.analytic_impacts,
        super::opt(self.analytic_time_error),
        self.engine_impacts,
        self.missing,
        self.max_penetration,
        self.tunnelled,
        self.engine_final_vy
    )
});

/// One body, speed and CCD setting, in `engine`.
pub fn fast_case(engine: EngineId, disk: bool, speed: f64, ccd: bool) -> FastRow {
    let (name, shape_file, shape, inertia, angle) = if disk {
        ("disk", ShapeFile::Circle { radius: 0.1 }, Shape::Circle { radius: 0.1 }, 0.005, 0.0)
    } else {
        let h = Vector2::new(0.1, 0.1);
        ("box", ShapeFile::Box { half_extents: [0.1, 0.1] }, Shape::Box { half_extents: h }, 0.0067, 0.3)
    };
    // Height of the centre of mass above the lowest point at this angle.
    let down = nalgebra::Rotation2::new(-angle) * Vector2::new(0.0, -1.0);
    let below = shape.support(down).1.coords.dot(&down);
    // A scene and file name: a power of ten as `{:.0e}` writes it (`1e-3`).
    let label = format!("fast-{engine}-{name}-{speed:.0e}-ccd-{}", if ccd { "on" } else { "off" });
    let body = scene_text::body(1.0, inertia, [0.0, below + speed * T_CONTACT], angle, [0.0, -speed], 0.0, shape_file);
    // A generated scene's description: the number as the scene file has it (`{:e}`, Rust's shortest round-trip).
    let what = format!("{name} at {speed:e} m/s onto a floor, CCD {}", if ccd { "on" } else { "off" });
    let mut file = scene_text::scene_file(&label, &what, 3.0 * T_CONTACT, [0.0, 0.0], body);
    file.obstacles.push(scene_text::line("floor", [0.0, 0.0], [1.0, 0.0]));
    file.contact = scene_text::contact(ImpactLaw::Newton, FrictionModel::None, 1.0, None);
    for id in EngineId::ALL {
        file.engine.own.set_role(id, Role::Ccd, Value::Flag(ccd));
    }
    let (toml, scene) = build(&file, &what);
    let (run, check) = analytic_checked(&scene);
    let mut findings = check.findings;
    let time_error = run.impacts.first().map(|r| r.t - T_CONTACT);
    require(&mut findings, &label, run.impacts.len() == 1, || format!("{} analytic impacts, not 1", run.impacts.len()));
    require(&mut findings, &label, time_error.is_some_and(|e| e.abs() <= TIME_TOL), || {
        format!("analytic impact time off by {} s", super::opt(time_error))
    });
    let side = sides::engine(&scene, engine, &sides::reference(&scene, Some(&run)), &EngineOptions::default());
    let (e, c) = (&side.run, &side.comparison);
    findings.extend(check_engine(engine, e));
    FastRow {
        label: label.clone(),
        engine,
        shape: name.into(),
        speed,
        ccd,
        analytic_impacts: run.impacts.len(),
        analytic_time_error: time_error,
        engine_impacts: e.impacts.len(),
        missing: c.missing.len(),
        max_penetration: e.max_penetration,
        tunnelled: e.final_state.position[1] < 0.0,
        engine_final_vy: e.final_state.velocity[1],
        engine_seconds: e.wall_seconds,
        toml,
        findings,
    }
}

/// Both bodies at every speed, CCD off and on, in each of `engines`, not yet run.
pub fn cases(engines: &[EngineId]) -> Vec<Box<dyn FnOnce() -> FastRow + Send>> {
    let mut c: Vec<Box<dyn FnOnce() -> FastRow + Send>> = Vec::new();
    for &engine in engines {
        for disk in [true, false] {
            for speed in SPEEDS {
                for ccd in [false, true] {
                    c.push(Box::new(move || fast_case(engine, disk, speed, ccd)));
                }
            }
        }
    }
    c
}
