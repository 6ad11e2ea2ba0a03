//! Impacts at shape features: a triangle landing on a vertex, the dome landing on the end points of its arc
//! (where the arc's interior and the chord's end meet), and a box landing almost flat (two corners a vanishing
//! time apart: separate impacts or one simultaneous impact).

use std::f64::consts::PI;

use serde::Serialize;

use super::{analytic_checked, build, require};
use crate::model::{FrictionModel, ImpactLaw};
use crate::scene::file::ShapeFile;
use crate::stress::case::reason;
use crate::stress::scene_text;
use crate::stress::violation::Violation;
use crate::trace::Termination;

/// Tilts of the almost flat box (rad).
pub const BOX_TILTS: [f64; 7] = [1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 0.0];
/// Offsets of the dome's tilt from the arc's end (rad): inside the arc's normal cone (negative), on its edge, and
/// beyond it (the chord end point touches).
pub const ARC_END_OFFSETS: [f64; 5] = [-1e-3, -1e-9, 0.0, 1e-9, 1e-3];

/// The first contact of one feature case.
#[derive(Clone, Debug, Serialize)]
pub struct FeatureRow {
    /// Unique label (also the scene's name).
    pub label: String,
    /// Analytic impacts.
    pub impacts: usize,
    /// How the analytic run ended, as summary.json names it (`duration`, `accumulation`, ...).
    pub termination: String,
    /// `(t, feature, g_na, g_ne)` of the first impact.
    pub first: Option<(f64, String, f64, f64)>,
    /// Impact records within 1 ms of the first one.
    pub first_group: usize,
    /// The first impact was resolved as a simultaneous impact.
    pub simultaneous: bool,
    /// Angular velocity 1 ms after the first impact (rad/s).
    pub omega_after: Option<f64>,
    /// Smallest exact gap the certified sweep saw (m).
    pub min_gap: f64,
    /// The scene file that reproduces the row.
    pub toml: String,
    /// Invariant findings and failed requirements.
    pub findings: Vec<Violation>,
}

impl_row!(FeatureRow, |self| {
    let first = self
        .first
        .as_ref()
        // Fixed digits, not `present::number`: a row of the stress report, one case per line, read down its columns.
        .map_or("-".into(), |(t, f, a, e)| format!("t = {t:.9} s, {f}, g_na = {a:+.4e}, g_ne = {e:+.4e}"));
    format!(
        "{:<28} first: {first}; {} record(s) in 1 ms{}, omega after {}, {} impacts, {}, min gap {:.2e} m",
        self.label,
        self.first_group,
        if self.simultaneous { " (simultaneous)" } else { "" },
        self.omega_after.map_or("-".into(), |w| format!("{w:+.4e} rad/s")),
        self.impacts,
        self.termination,
        self.min_gap
    )
});

/// A signed small number as a name part: `m1e-3`, `0e0`, `p1e-9`.
pub(crate) fn tag(x: f64) -> String {
    let sign = if x < 0.0 {
        "m"
    } else if x > 0.0 {
        "p"
    } else {
        ""
    };
    // A scene and file name: a power of ten as `{:.0e}` writes it (`1e-3`).
    format!("{sign}{:.0e}", x.abs())
}

/// A body over a floor `y = 0`, Newton's law, `e = 0.5`, frictionless unless `mu` is given (Coulomb).
fn floor_case(
    label: &str,
    what: &str,
    shape: ShapeFile,
    inertia: f64,
    height: f64,
    angle: f64,
    mu: Option<f64>,
) -> FeatureRow {
    let body = scene_text::body(1.0, inertia, [0.0, height], angle, [0.0, 0.0], 0.0, shape);
    let mut file = scene_text::scene_file(label, what, 1.0, [0.0, -9.81], body);
    file.obstacles.push(scene_text::line("floor", [0.0, 0.0], [1.0, 0.0]));
    let friction = if mu.is_some() { FrictionModel::Coulomb } else { FrictionModel::None };
    file.contact = scene_text::contact(ImpactLaw::Newton, friction, 0.5, mu);
    let (toml, scene) = build(&file, what);
    let (run, check) = analytic_checked(&scene);
    let mut findings = check.findings;
    require(&mut findings, label, !run.impacts.is_empty(), || "no impact".into());
    require(&mut findings, label, !matches!(run.termination, Termination::SearchFailed { .. }), || {
        run.termination.to_string()
    });
    let first = run.impacts.first();
    let t1 = first.map(|r| r.t);
    FeatureRow {
        label: label.to_string(),
        impacts: run.impacts.len(),
        termination: reason(&run.termination).to_string(),
        first: first.map(|r| (r.t, r.features().unwrap_or_default(), r.g_na, r.g_ne)),
        first_group: t1.map_or(0, |t| run.impacts.iter().filter(|r| r.t - t < 1e-3).count()),
        simultaneous: first.is_some_and(|r| r.notes.iter().any(crate::trace::ImpactNote::is_simultaneous)),
        omega_after: t1.filter(|t| t + 1e-3 <= run.trajectory.end).map(|t| run.trajectory.state_at(t + 1e-3).omega),
        min_gap: check.min_gap,
        toml,
        findings,
    }
}

/// A triangle landing on its lower vertex, frictionless (`mu = None`) or with Coulomb friction.
pub fn triangle_vertex(mu: Option<f64>) -> FeatureRow {
    let tri = ShapeFile::Polygon { points: vec![[0.0, -0.6], [0.5, 0.3], [-0.5, 0.3]] };
    let (label, what) = match mu {
        None => ("feature-triangle-vertex", "triangle on its vertex"),
        Some(_) => ("feature-triangle-vertex-mu", "triangle on its vertex, Coulomb friction"),
    };
    floor_case(label, what, tri, 0.05, 1.5, 0.01, mu)
}

/// The dome upside down, tilted so that the floor's direction meets the arc at (or near) its end point
/// `x = +w` (`right`) or `x = -w`: the tilt `pi +- atan(2 p1 w)` puts that direction on the edge of the arc's
/// normal cone; `offset` moves it inside (negative) or beyond (positive).
pub fn arc_end(right: bool, offset: f64) -> FeatureRow {
    let (p1, p2, w) = (2.0f64, 0.3, 0.5);
    let edge = (2.0 * p1 * w).atan();
    let (end, sign) = if right { ("right", 1.0) } else { ("left", -1.0) };
    let angle = PI + sign * (edge + offset);
    let label = format!("feature-arc-{end}-end-{}", tag(offset));
    let shape = ShapeFile::Parabola { p1, p2, half_width: w };
    // A generated scene's description: the number as the scene file has it (`{:e}`, Rust's shortest round-trip).
    let what = format!("dome on the {end} end of its arc, tilt offset {offset:e} rad");
    floor_case(&label, &what, shape, 0.05, 1.5, angle, None)
}

/// A box dropped almost flat.
pub fn box_near_flat(tilt: f64) -> FeatureRow {
    let label = format!("feature-box-tilt-{}", tag(tilt));
    let shape = ShapeFile::Box { half_extents: [0.4, 0.25] };
    // A generated scene's description: the number as the scene file has it (`{:e}`, Rust's shortest round-trip).
    floor_case(&label, &format!("box landing flat but for a tilt of {tilt:e} rad"), shape, 0.074, 1.5, tilt, None)
}

/// Every feature case's parameters: `(label, run)`.
pub fn cases() -> Vec<Box<dyn FnOnce() -> FeatureRow + Send>> {
    let mut c: Vec<Box<dyn FnOnce() -> FeatureRow + Send>> = Vec::new();
    for mu in [None, Some(0.3)] {
        c.push(Box::new(move || triangle_vertex(mu)));
    }
    for right in [true, false] {
        for d in ARC_END_OFFSETS {
            c.push(Box::new(move || arc_end(right, d)));
        }
    }
    for tilt in BOX_TILTS {
        c.push(Box::new(move || box_near_flat(tilt)));
    }
    c
}

/// All feature cases.
pub fn features() -> Vec<FeatureRow> {
    cases().into_iter().map(|f| f()).collect()
}
