//! The invariants of an analytic run, checked from its outputs alone (never from the model's internals):
//!
//! - every number is finite;
//! - kinetic energy never rises at an impact unless the impact carries an "energy gained" warning (Newton's law
//!   with friction may gain energy), mechanical energy never rises in flight, and each impact's energy change
//!   agrees with the body velocities';
//! - the exact gap to every line is `>= -GAP_TOL` at every impact and everywhere between impacts, which is also
//!   the proof that no impact was skipped: between impacts the trajectory is swept by a certified
//!   (Lipschitz-bound) bisection, not just sampled;
//! - impacts are reported where the body touches the line and approaches it.
//!
//! After an accumulation of impacts the trajectory ends at the extrapolated accumulation time, in free flight
//! from the last impact; a penetration there is reported as its own kind
//! ([`ViolationKind::AccumulationTail`]).

use crate::analytic::AnalyticRun;
use crate::geometry::{proximity, Shape};
use crate::model::{BodyState, Side};
use crate::scene::Scene;
use crate::trace::{ImpactRecord, Termination};

use super::violation::{Violation, ViolationKind};

/// Penetration tolerance (m). The model brackets impact times to 1e-13 s, so at the speeds used here (up to
/// 1e4 m/s in the targeted cases, ~100 m/s at random) its gap at an impact is below 1e-9 m; positions of order
/// 10 m carry round-off of ~1e-15 m. 1e-9 m is therefore what the exact model must achieve, and still six
/// orders below the engine's allowed error (5 mm).
pub const GAP_TOL: f64 = 1e-9;
/// Relative tolerance on an unflagged energy rise: kinetic energies are sums of squares of velocities carrying
/// relative round-off of a few 1e-16, amplified by the impact map's 2x2 solves (condition numbers up to ~1e6
/// with inertia ratios over six decades), so 1e-9 leaves a margin of ~10 above round-off.
pub const ENERGY_REL_TOL: f64 = 1e-9;
/// Relative tolerance of the impulse identity `1/2 Lambda . (g'_A + g'_E)` against `T_E - T_A`: the two differ by
/// round-off of the impact map (see [`ENERGY_REL_TOL`]); 1e-6 flags a wrong formula, not round-off.
pub const IDENTITY_REL_TOL: f64 = 1e-6;
/// A reported impact must approach: `g_na` below this (m/s). The event search accepts contacts closing faster
/// than 1e-12 m/s and grazes stepped over in 1e-9 s nudges (where the rate is at most ~1e-9 |kappa| m/s).
pub const APPROACH_TOL: f64 = 1e-6;
/// Gap evaluations allowed for one run's sweep; beyond it the rest is counted as uncertified.
pub const MAX_EVALUATIONS: usize = 4_000_000;
/// Intervals narrower than this (s, relative to the time) are not split further.
const MIN_WIDTH_REL: f64 = 1e-15;
/// First split of every flight piece.
const INITIAL_SPLITS: usize = 16;
/// At most this many findings of one kind per run are listed (the rest are counted in the last one).
const MAX_FINDINGS_PER_KIND: usize = 3;

/// What the checks found and measured on one analytic run.
#[derive(Clone, Debug, Default)]
pub struct AnalyticCheck {
    /// Invariant violations found.
    pub findings: Vec<Violation>,
    /// Gap evaluations of the sweep.
    pub gap_evaluations: usize,
    /// Intervals neither certified clear nor shown to penetrate (at the width limit or beyond the budget).
    pub uncertified: usize,
    /// Smallest gap seen (m) over all lines, impacts and sweep points.
    pub min_gap: f64,
    /// Sum of the flagged energy gains (J).
    pub flagged_gain: f64,
    /// Impacts with an "energy gained" warning.
    pub flagged_impacts: usize,
    /// `(E_end - E_0) / E_scale`, see [`energy_scale`].
    pub energy_drift_rel: f64,
}

/// Energy scale of a scene (J): initial kinetic energy plus the potential energy of lifting the body by its
/// bounding radius (so that a body dropped from rest has a scale too).
pub fn energy_scale(scene: &Scene) -> f64 {
    let b = &scene.body;
    (b.kinetic_energy(&scene.initial) + b.mass * scene.gravity.norm() * b.shape.bounding_radius()).max(1e-300)
}

fn energy(scene: &Scene, s: &BodyState) -> f64 {
    scene.body.kinetic_energy(s) + scene.body.potential_energy(s, &scene.gravity)
}

/// Every number of an impact record.
pub fn record_numbers(r: &ImpactRecord) -> Vec<f64> {
    let mut v = vec![r.t, r.g_na, r.g_ha, r.lambda_n, r.lambda_h, r.g_ne, r.g_he, r.delta_energy];
    v.push(r.delta_energy_velocities);
    v.extend(r.point.iter().chain(&r.normal).chain(&r.tangent));
    v.extend([r.lambda_nc, r.lambda_hc, r.lambda_ne, r.lambda_he].into_iter().flatten());
    v.extend(r.abc.iter().flatten());
    v
}

fn state_finite(s: &BodyState) -> bool {
    [s.position.x, s.position.y, s.angle, s.velocity.x, s.velocity.y, s.omega].iter().all(|x| x.is_finite())
}

fn gained(r: &ImpactRecord) -> bool {
    r.notes.iter().any(|n| matches!(n, crate::trace::ImpactNote::EnergyGained { .. }))
}

fn simultaneous(r: &ImpactRecord) -> bool {
    r.notes.iter().any(crate::trace::ImpactNote::is_simultaneous)
}

struct Findings {
    list: Vec<Violation>,
    side: Side,
}

impl Findings {
    fn push(&mut self, kind: ViolationKind, detail: String) {
        let n = self.list.iter().filter(|f| f.kind == kind).count();
        if n < MAX_FINDINGS_PER_KIND {
            self.list.push(Violation::new(kind, self.side, detail));
        } else if n == MAX_FINDINGS_PER_KIND {
            self.list.push(Violation::new(kind, self.side, "(further findings of this kind not listed)"));
        }
    }
}

/// Checks one analytic run of `scene`; `side` names it in the findings.
pub fn check_analytic(scene: &Scene, run: &AnalyticRun, side: Side) -> AnalyticCheck {
    let mut f = Findings { list: Vec::new(), side };
    let mut out = AnalyticCheck { min_gap: f64::INFINITY, ..AnalyticCheck::default() };
    let traj = &run.trajectory;
    let end = traj.end;

    // Finite outputs.
    for (i, r) in run.impacts.iter().enumerate() {
        if !record_numbers(r).iter().all(|x| x.is_finite()) {
            // All the digits, not `present::number`: a violation locates its event in the scene file that reproduces it.
            f.push(ViolationKind::NonFinite, format!("impact {i} at t = {:e} has a non-finite field: {r:?}", r.t));
        }
    }
    let fs = &run.final_state;
    let final_numbers = [fs.t, fs.position[0], fs.position[1], fs.angle, fs.velocity[0], fs.velocity[1]];
    if !final_numbers.iter().chain(&[fs.angular_velocity, fs.total_energy]).all(|x| x.is_finite()) {
        f.push(ViolationKind::NonFinite, format!("final state {fs:?}"));
    }
    if let Some((t, s)) = traj.pieces.iter().find(|(t, s)| !t.is_finite() || !state_finite(s)) {
        // All the digits, not `present::number`: a violation locates its event in the scene file that reproduces it.
        f.push(ViolationKind::NonFinite, format!("trajectory piece at t = {t:e}: {s:?}"));
    }
    if !end.is_finite() {
        f.push(ViolationKind::NonFinite, format!("the run ends at t = {end}"));
    }
    if let Termination::SearchFailed { t, detail } = &run.termination {
        // All the digits, not `present::number`: a violation locates its event in the scene file that reproduces it.
        f.push(ViolationKind::SearchFailed, format!("at t = {t:.9e} s: {detail}"));
    }
    if !f.list.is_empty() && f.list.iter().any(|x| x.kind == ViolationKind::NonFinite) {
        out.findings = f.list;
        return out; // the geometric checks below would only repeat the NaN
    }

    // Order.
    if traj.pieces.windows(2).any(|w| w[1].0 < w[0].0) || traj.pieces.last().is_some_and(|p| p.0 > end) {
        f.push(ViolationKind::Inconsistent, "trajectory pieces out of time order".into());
    }
    if run.impacts.windows(2).any(|w| w[1].t < w[0].t) || run.impacts.iter().any(|r| r.t < 0.0 || r.t > end) {
        f.push(ViolationKind::Inconsistent, "impacts out of time order or outside the run".into());
    }
    if let Some(r) = run.impacts.iter().find(|r| r.t > scene.duration) {
        f.push(
            ViolationKind::Inconsistent,
            // All the digits, not `present::number`: a violation locates its event in the scene file that reproduces it.
            format!("an impact at t = {:e} s, after the scene's duration {} s", r.t, scene.duration),
        );
    }

    // Energy at impacts (piece boundaries) and in flight.
    let e0 = energy(scene, &scene.initial);
    let scale = energy_scale(scene);
    for k in 0..traj.pieces.len() {
        let (t0, s0) = traj.pieces[k];
        let t1 = traj.flight_end(k);
        let s1 = crate::analytic::flight::ballistic(&s0, &traj.gravity, t1 - t0);
        let (e_start, e_end) = (energy(scene, &s0), energy(scene, &s1));
        let pe = scene.body.potential_energy(&s0, &scene.gravity).abs();
        if e_end - e_start > ENERGY_REL_TOL * (scene.body.kinetic_energy(&s0) + pe) + 1e-300 {
            f.push(
                ViolationKind::EnergyRise,
                // All the digits, not `present::number`: a violation locates its event in the scene file that reproduces it.
                format!("in flight from t = {t0:.9e} to {t1:.9e} s: E rises by {:+.3e} J", e_end - e_start),
            );
        }
        if let Some(&(_, after)) = traj.pieces.get(k + 1).filter(|p| p.0 == t1) {
            let (ta, te) = (scene.body.kinetic_energy(&s1), scene.body.kinetic_energy(&after));
            let at_t: Vec<&ImpactRecord> = run.impacts.iter().filter(|r| (r.t - t1).abs() <= 1e-12).collect();
            let flagged = at_t.iter().any(|r| gained(r));
            // A moving line does work on the body at an impact: its kinetic energy may rise without any gain of
            // the law's.
            let driven = at_t.iter().any(|r| !scene.obstacles[r.obstacle_index].motion.is_fixed());
            if te - ta > ENERGY_REL_TOL * ta.max(te) + 1e-300 && !flagged && !driven {
                f.push(
                    ViolationKind::EnergyRise,
                    format!(
                        // All the digits, not `present::number`: a violation locates its event in the scene file that reproduces it.
                        "impact at t = {t1:.12e} s ({}): T rises from {ta:.9e} to {te:.9e} J ({:+.3e} relative) \
                         with no \"energy gained\" warning",
                        at_t.iter().map(|r| r.features().unwrap_or_default()).collect::<Vec<_>>().join(", "),
                        (te - ta) / ta.max(1e-300)
                    ),
                );
            }
        }
    }
    for r in run.impacts.iter() {
        if gained(r) {
            out.flagged_impacts += 1;
            out.flagged_gain += r.delta_energy_velocities.max(0.0);
        }
        let s = traj.state_at(r.t);
        let t_scale = scene.body.kinetic_energy(&s) + r.delta_energy_velocities.abs();
        if !simultaneous(r) && (r.delta_energy - r.delta_energy_velocities).abs() > IDENTITY_REL_TOL * t_scale + 1e-300
        {
            f.push(
                ViolationKind::EnergyIdentity,
                format!(
                    // All the digits, not `present::number`: a violation locates its event in the scene file that reproduces it.
                    "impact at t = {:.12e} s: delta_energy {:.9e} J vs delta_energy_velocities {:.9e} J",
                    r.t, r.delta_energy, r.delta_energy_velocities
                ),
            );
        }
        // An impact touches its line and approaches it.
        let line = &scene.obstacles[r.obstacle_index];
        // Where the line is at the impact (a moving line is not where the scene file puts it).
        let g = proximity::gap(&scene.body.shape, &s, &line.snapshot(r.t));
        if g.abs() > GAP_TOL || (!simultaneous(r) && r.g_na > APPROACH_TOL) {
            f.push(
                ViolationKind::PhantomImpact,
                format!(
                    // All the digits, not `present::number`: a violation locates its event in the scene file that reproduces it.
                    "impact on '{}' at t = {:.12e} s with gap {g:.3e} m and g_na = {:.3e} m/s ({})",
                    line.name,
                    r.t,
                    r.g_na,
                    r.features().unwrap_or_default()
                ),
            );
        }
    }
    let e_end = energy(scene, &traj.state_at(end));
    out.energy_drift_rel = (e_end - e0) / scale;

    // Gaps: at every impact time and swept between impacts.
    sweep(scene, run, &mut f, &mut out);
    out.findings = f.list;
    out
}

/// The certified sweep. The gap to a line is `g(t) = n . x(t) - c - h(phi(t))` with `h` the shape's support
/// value towards the line, whose derivative in the angle is the support point's coordinate along the line, at
/// most the bounding radius `R` (zero for a disk). So `|g'| <= L = max |n . v| + |omega| R` over an interval
/// (`n . v` is linear in time: its largest magnitude is at an end), and
/// `min over [a, b] >= (g(a) + g(b)) / 2 - L (b - a) / 2`. Intervals where that bound is below `-GAP_TOL` are
/// bisected until they are certified or a point below `-GAP_TOL` is found.
fn sweep(scene: &Scene, run: &AnalyticRun, f: &mut Findings, out: &mut AnalyticCheck) {
    let traj = &run.trajectory;
    let shape = &scene.body.shape;
    let reach = if matches!(shape, Shape::Circle { .. }) { 0.0 } else { shape.bounding_radius() };
    let impact_times: Vec<f64> = run.impacts.iter().map(|r| r.t).collect();
    let accumulates = matches!(run.termination, Termination::Accumulation { .. }) && !run.impacts.is_empty();
    for k in 0..traj.pieces.len() {
        let tail = accumulates && k + 1 == traj.pieces.len();
        let (t0, s0) = traj.pieces[k];
        let t1 = traj.flight_end(k);
        if t1 <= t0 {
            continue;
        }
        for line in &scene.obstacles {
            let speed = |t: f64| line.normal.dot(&(s0.velocity + traj.gravity * (t - t0))).abs();
            let lipschitz = |a: f64, b: f64| speed(a).max(speed(b)) + s0.omega.abs() * reach;
            let gap = |t: f64| proximity::gap(shape, &traj.state_at(t), line);
            let mut evals = 0usize;
            let mut worst: Option<(f64, f64)> = None; // (gap, t)
            let knots: Vec<f64> =
                (0..=INITIAL_SPLITS).map(|i| t0 + (t1 - t0) * i as f64 / INITIAL_SPLITS as f64).collect();
            let gk: Vec<f64> = knots.iter().map(|&t| gap(t)).collect();
            evals += gk.len();
            let mut stack: Vec<(f64, f64, f64, f64)> =
                (0..INITIAL_SPLITS).map(|i| (knots[i], gk[i], knots[i + 1], gk[i + 1])).collect();
            for (&t, &g) in knots.iter().zip(&gk) {
                out.min_gap = out.min_gap.min(g);
                if g < -GAP_TOL && worst.is_none_or(|(w, _)| g < w) {
                    worst = Some((g, t));
                }
            }
            while let Some((a, ga, b, gb)) = stack.pop() {
                if worst.is_some() {
                    break;
                }
                if (ga + gb) / 2.0 - lipschitz(a, b) * (b - a) / 2.0 >= -GAP_TOL {
                    continue;
                }
                if b - a <= MIN_WIDTH_REL * b.abs().max(1.0) || out.gap_evaluations + evals >= MAX_EVALUATIONS {
                    out.uncertified += 1;
                    continue;
                }
                let m = 0.5 * (a + b);
                let gm = gap(m);
                evals += 1;
                out.min_gap = out.min_gap.min(gm);
                if gm < -GAP_TOL {
                    worst = Some((gm, m));
                    break;
                }
                stack.push((a, ga, m, gm));
                stack.push((m, gm, b, gb));
            }
            out.gap_evaluations += evals;
            if let Some((g, t)) = worst {
                let at_impact = impact_times.iter().any(|&ti| (ti - t).abs() <= 1e-12);
                let (kind, what) = if at_impact {
                    (ViolationKind::Penetration, "at an impact")
                } else if tail {
                    (ViolationKind::AccumulationTail, "after the last impact, before the accumulation time")
                } else {
                    (ViolationKind::MissedImpact, "between impacts (an impact was not reported)")
                };
                let s = traj.state_at(t);
                f.push(
                    kind,
                    format!(
                        // All the digits, not `present::number`: a violation locates its event in the scene file that reproduces it.
                        "gap {g:.3e} m to '{}' at t = {t:.12e} s {what}; flight piece {k} from t = {t0:.12e} s \
                         (after {} impacts), state {s:?}",
                        line.name,
                        run.impacts.iter().filter(|r| r.t <= t0).count()
                    ),
                );
            }
        }
    }
}
