//! Grazing impacts: a body rising under a ceiling line, sliding along it at 1 m/s, meets it with a normal
//! approach speed `v` from 1e-1 down to 1e-9 m/s. The contact state is chosen first (the touching point on the
//! line at `T_CONTACT`, approaching at `v`) and the initial state is the exact ballistic motion back from it, so
//! the exact impact time and approach speed are known.
//!
//! Without the impact the body would dip `v^2 / (2 kappa)` beyond the line (`kappa ~ 9.8 m/s^2`): 5e-4 m at
//! 1e-1 m/s, 5e-14 m at 1e-6 m/s, 5e-20 m at 1e-9 m/s. Below ~1e-7 m/s that dip is under the round-off of the
//! positions (~1e-16 m), so whether an impact exists at all is decided by round-off: the numbers are recorded,
//! and the requirements apply from 1e-6 m/s up.

use nalgebra::{Point2, Vector2};
use serde::Serialize;

use super::{analytic_checked, build, opt, require};
use crate::analytic::flight::ballistic;
use crate::geometry::{ParabolicArc, Shape};
use crate::model::BodyState;
use crate::model::{FrictionModel, ImpactLaw};
use crate::scene::file::ShapeFile;
use crate::stress::scene_text;
use crate::stress::violation::Violation;

/// Approach speeds (m/s).
pub const SPEEDS: [f64; 9] = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9];
/// Time of the contact (s).
pub const T_CONTACT: f64 = 0.1;
/// Requirements hold from this approach speed up (m/s).
pub const REQUIRED_FROM: f64 = 1e-6;
/// Required accuracy of the impact time (s). Positions carry round-off `dx ~ 1e-16 m`, so the crossing of a gap
/// closing at `v` is defined to `dx / v` = 1e-10 s at 1e-6 m/s; the bisection itself brackets to 1e-13 s.
/// 1e-8 s leaves a factor 100.
pub const TIME_TOL: f64 = 1e-8;
/// Required relative accuracy of the approach speed: a time error `dt` changes the rate by `kappa dt`, i.e. by
/// 1e-9 m/s = 1e-3 relative at 1e-6 m/s for `dt = 1e-10 s`; 1e-2 leaves a factor 10.
pub const SPEED_REL_TOL: f64 = 1e-2;

/// The grazing bodies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum GrazeShape {
    /// A disk (rim; its gap is a quadratic solved in closed form).
    Disk,
    /// A box spinning at 0.5 rad/s touching with a corner.
    SpinningBox,
    /// A dome spinning at 0.3 rad/s touching with its arc.
    SpinningDome,
}

impl GrazeShape {
    /// Every grazing body, in the order run.
    pub const ALL: [GrazeShape; 3] = [GrazeShape::Disk, GrazeShape::SpinningBox, GrazeShape::SpinningDome];

    fn name(self) -> &'static str {
        match self {
            GrazeShape::Disk => "disk",
            GrazeShape::SpinningBox => "box",
            GrazeShape::SpinningDome => "dome",
        }
    }

    /// `(shape file, shape, inertia, angle at contact, angular velocity)`, mass 1 kg.
    fn body(self) -> (ShapeFile, Shape, f64, f64, f64) {
        match self {
            GrazeShape::Disk => (ShapeFile::Circle { radius: 0.5 }, Shape::Circle { radius: 0.5 }, 0.125, 0.0, 0.0),
            GrazeShape::SpinningBox => (
                ShapeFile::Box { half_extents: [0.4, 0.25] },
                Shape::Box { half_extents: Vector2::new(0.4, 0.25) },
                0.074,
                0.3,
                0.5,
            ),
            GrazeShape::SpinningDome => {
                let arc = ParabolicArc { p1: 2.0, p2: 0.3, half_width: 0.5 };
                (ShapeFile::Parabola { p1: 2.0, p2: 0.3, half_width: 0.5 }, Shape::Parabola(arc), 0.05, 0.2, 0.3)
            }
        }
    }
}

/// One grazing impact.
#[derive(Clone, Debug, Serialize)]
pub struct GrazingRow {
    /// Unique label (also the scene's name).
    pub label: String,
    /// The grazing body.
    pub shape: GrazeShape,
    /// Approach speed at the contact (m/s).
    pub speed: f64,
    /// The impact on the ceiling near `T_CONTACT` was found.
    pub found: bool,
    /// `t_found - T_CONTACT` (s).
    pub time_error: Option<f64>,
    /// The reported `g_na` (m/s; exact: `-speed`).
    pub g_na: Option<f64>,
    /// `g_na / (-speed) - 1`.
    pub speed_rel_error: Option<f64>,
    /// The feature that touched.
    pub feature: Option<String>,
    /// Smallest exact gap of the run (m).
    pub min_gap: f64,
    /// The scene file that reproduces the row.
    pub toml: String,
    /// Invariant findings and failed requirements.
    pub findings: Vec<Violation>,
}

impl_row!(GrazingRow, |self| {
    format!(
            // Fixed digits, not `present::number`: a row of the stress report, one case per line, read down its columns.
            "{:<5} v = {:.0e} m/s: found {:<5} dt = {:>10} s, g_na = {:>11}, rel. error {:>10}, feature {}, min gap {:.3e} m",
            self.shape.name(),
            self.speed,
            self.found,
            opt(self.time_error),
            opt(self.g_na),
            opt(self.speed_rel_error),
            self.feature.as_deref().unwrap_or("-"),
            self.min_gap
        )
});

fn scene(shape: GrazeShape, speed: f64) -> (String, crate::scene::Scene, String) {
    let (shape_file, geometry, inertia, angle, omega) = shape.body();
    let gravity = Vector2::new(0.0, -9.81);
    // At contact: the support point towards the ceiling y = 0 is on it, approaching at `speed`.
    let probe = BodyState { position: Point2::origin(), angle, velocity: Vector2::zeros(), omega };
    let u = probe.rotation().inverse() * Vector2::new(0.0, 1.0);
    let lever = probe.rotation() * geometry.support(u).1.coords;
    let contact = BodyState {
        position: Point2::new(0.0, -lever.y),
        angle,
        velocity: Vector2::new(1.0, speed - omega * lever.x),
        omega,
    };
    let s0 = ballistic(&contact, &gravity, -T_CONTACT);
    // A scene and file name: a power of ten as `{:.0e}` writes it (`1e-3`).
    let label = format!("grazing-{}-{speed:.0e}", shape.name());
    let body = scene_text::body(
        1.0,
        inertia,
        [s0.position.x, s0.position.y],
        s0.angle,
        [s0.velocity.x, s0.velocity.y],
        omega,
        shape_file,
    );
    let mut file = scene_text::scene_file(
        &label,
        // A generated scene's description: the number as the scene file has it (`{:e}`, Rust's shortest round-trip).
        &format!("grazing impact under a ceiling at t = {T_CONTACT} s, approach speed {speed:e} m/s"),
        2.0 * T_CONTACT,
        [gravity.x, gravity.y],
        body,
    );
    file.obstacles.push(scene_text::line("ceiling", [0.0, 0.0], [1.0, 0.0]));
    file.contact = scene_text::contact(ImpactLaw::Newton, FrictionModel::None, 0.5, None);
    // A generated scene's description: the number as the scene file has it (`{:e}`, Rust's shortest round-trip).
    let (toml, scene) = build(&file, &format!("grazing, {} at {speed:e} m/s", shape.name()));
    (toml, scene, label)
}

/// One shape at one approach speed.
pub fn grazing_case(shape: GrazeShape, speed: f64) -> GrazingRow {
    let (toml, scene, label) = scene(shape, speed);
    let (run, check) = analytic_checked(&scene);
    let hit = run.impacts.iter().find(|r| (r.t - T_CONTACT).abs() < 1e-6);
    let mut findings = check.findings;
    let row = |findings| GrazingRow {
        label: label.clone(),
        shape,
        speed,
        found: hit.is_some(),
        time_error: hit.map(|r| r.t - T_CONTACT),
        g_na: hit.map(|r| r.g_na),
        speed_rel_error: hit.map(|r| r.g_na / -speed - 1.0),
        feature: hit.and_then(|r| r.features()),
        min_gap: check.min_gap,
        toml: toml.clone(),
        findings,
    };
    if speed >= REQUIRED_FROM {
        let r = row(Vec::new());
        // A generated scene's description: the number as the scene file has it (`{:e}`, Rust's shortest round-trip).
        require(&mut findings, &label, r.found, || format!("the grazing impact at {speed:e} m/s was not found"));
        require(&mut findings, &label, r.time_error.is_none_or(|e| e.abs() <= TIME_TOL), || {
            format!("impact time off by {} s (> {TIME_TOL} s)", opt(r.time_error))
        });
        require(&mut findings, &label, r.speed_rel_error.is_none_or(|e| e.abs() <= SPEED_REL_TOL), || {
            format!("approach speed off by {} relative (> {SPEED_REL_TOL})", opt(r.speed_rel_error))
        });
    }
    row(findings)
}

/// Every shape at every speed, not yet run.
pub fn cases() -> Vec<Box<dyn FnOnce() -> GrazingRow + Send>> {
    let mut c: Vec<Box<dyn FnOnce() -> GrazingRow + Send>> = Vec::new();
    for s in GrazeShape::ALL {
        for v in SPEEDS {
            c.push(Box::new(move || grazing_case(s, v)));
        }
    }
    c
}

/// Every shape at every speed.
pub fn grazing() -> Vec<GrazingRow> {
    cases().into_iter().map(|f| f()).collect()
}
