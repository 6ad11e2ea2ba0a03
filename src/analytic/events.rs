//! Impact events: the first time the body's gap to a line reaches zero while closing.
//!
//! The gap `g_N(t) = min_f g_f(t)` is the minimum over the shape's features (vertices, the arc's tangent point,
//! a disk's rim), each a smooth function of time in free flight. For a feature at body point `s`,
//!
//! ```text
//! g_f'' = n . gravity - omega^2 n . (R s)   >=   kappa_f = n . gravity - omega^2 r_f
//! ```
//!
//! with `r_f = |s|` for a vertex and `r_f = rho_max + r_max` for the arc's sliding tangent point (support
//! function identity `h'' + h = rho`). So `g_f(t0 + h) >= g_f(t0) + g_f'(t0) h + kappa_f h^2 / 2`, and the
//! first root of that quadratic is a step that cannot jump over a contact. Repeating the step converges to the
//! root from the safe side (quadratically at a transversal crossing) and walks past near-misses; a grazing
//! touch (`g = 0`, `g' = 0`) is recognised and stepped over. The last bracket is refined by bisection to
//! [`TIME_TOL`]. A disk's rim is a quadratic in `t` and is solved in closed form.
//!
//! A moving line (prescribed translation `d(t)`) adds `-n . d(t)` to every gap: its rate enters `g_f'` and the
//! bound `max |n . d''|` is taken off `kappa_f`, so the steps stay safe; the disk's closed form then no longer
//! holds and the rim is stepped like any other feature.

use nalgebra::Vector2;

use crate::body::RigidBody;
use crate::geometry::proximity::feature_gap_at;
use crate::geometry::{Line, Shape};
use crate::model::BodyState;
use crate::model::Feature;

use super::flight::ballistic;

/// Width of the final bracket around an impact time (s).
pub const TIME_TOL: f64 = 1e-13;
/// A gap at or below this is a touch (m).
pub const GAP_TOL: f64 = 1e-12;
/// A closing speed above this is an approach; below it a touch is a graze (m/s).
pub const RATE_TOL: f64 = 1e-12;
/// Upper bound on bound-steps for one feature before the search gives up.
const MAX_STEPS: usize = 200_000;

/// The first contact of one feature with one line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Time after the search start (s).
    pub tau: f64,
    pub line: usize,
    pub feature: Feature,
}

/// Why a search could not answer.
#[derive(Clone, Debug, PartialEq)]
pub enum SearchError {
    /// The bound-stepping did not reach a decision within its step budget.
    NoConvergence { line: usize, feature: Feature, tau: f64 },
}

/// Searches every (line, feature) pair for the first approach to contact within `horizon` seconds of `start`.
///
/// `t0` is the absolute time of `start` (moving lines are where they are at `t0 + tau`). `anchors` are the
/// pairs that were just resolved by an impact at `start`: its gap there is zero by construction (round-off
/// aside), and they are separating.
pub fn first_contacts(
    body: &RigidBody,
    lines: &[Line],
    t0: f64,
    start: &BodyState,
    gravity: &Vector2<f64>,
    horizon: f64,
    anchors: &[(usize, Feature)],
) -> Result<Vec<Contact>, SearchError> {
    let mut found = Vec::new();
    let reach = body.shape.bounding_radius();
    for (li, line) in lines.iter().enumerate() {
        // No point of the body is farther than `reach` from its centre of mass: until the centre's distance
        // (an exact quadratic in time) falls to `reach`, nothing can touch this line.
        let Some(entry) = reach_entry(line, t0, start, gravity, reach, horizon) else { continue };
        for f in body.shape.features() {
            let anchored = anchors.contains(&(li, f)) && entry == 0.0;
            let flight = Flight { t0, start, gravity };
            if let Some(tau) = feature_root(&body.shape, f, line, flight, entry, horizon, anchored)
                .map_err(|tau| SearchError::NoConvergence { line: li, feature: f, tau })?
            {
                found.push(Contact { tau, line: li, feature: f });
            }
        }
    }
    found.sort_by(|a, b| a.tau.total_cmp(&b.tau));
    Ok(found)
}

/// First time within `horizon` at which the centre of mass comes within `reach` of the line (0 if it is
/// already), or `None` if it never does.
fn reach_entry(line: &Line, t0: f64, s: &BodyState, gravity: &Vector2<f64>, reach: f64, horizon: f64) -> Option<f64> {
    let d = line.snapshot(t0).signed_distance(&s.position) - reach;
    if d <= 0.0 {
        return Some(0.0);
    }
    let n = &line.normal;
    let rate = n.dot(&(s.velocity - line.velocity_at(t0)));
    let t = bound_step(d, rate, n.dot(gravity) - line.motion.max_acceleration_along(n));
    (t <= horizon).then_some(t)
}

/// Smallest `h > 0` with `g + r h + k h^2 / 2 = 0` for `g >= 0`, or infinity.
fn bound_step(g: f64, r: f64, k: f64) -> f64 {
    if k < 0.0 {
        let d = (r * r - 2.0 * k * g).sqrt();
        if r < 0.0 {
            2.0 * g / (d - r)
        } else {
            (r + d) / (-k)
        }
    } else if k == 0.0 {
        if r < 0.0 {
            -g / r
        } else {
            f64::INFINITY
        }
    } else {
        let disc = r * r - 2.0 * k * g;
        if r < 0.0 && disc >= 0.0 {
            2.0 * g / (disc.sqrt() - r)
        } else {
            f64::INFINITY
        }
    }
}

/// Lower bound `kappa_f` on the feature's gap acceleration.
fn curvature_bound(shape: &Shape, f: Feature, line: &Line, s: &BodyState, gravity: &Vector2<f64>) -> f64 {
    let reach = match f {
        Feature::Vertex(i) => shape.vertex(i).map_or(0.0, |v| v.coords.norm()),
        Feature::Arc => shape.max_radius_of_curvature() + shape.bounding_radius(),
        Feature::Rim => 0.0,
    };
    line.normal.dot(gravity) - s.omega * s.omega * reach - line.motion.max_acceleration_along(&line.normal)
}

/// Time until the arc feature can next be the touching point (its normal cone turns towards the line).
fn arc_entry_time(shape: &Shape, line: &Line, s: &BodyState) -> f64 {
    let Shape::Parabola(arc) = shape else {
        return f64::INFINITY;
    };
    if s.omega == 0.0 {
        return f64::INFINITY;
    }
    let two_pi = std::f64::consts::TAU;
    let half_cone = (2.0 * arc.p1 * arc.half_width).atan();
    // The body-frame direction to the line, -R^T n, has angle theta_n + pi - phi; the arc answers while that
    // angle is within half_cone of +y, i.e. psi = theta_n + pi/2 - phi in [-half_cone, half_cone].
    let psi = line.normal.y.atan2(line.normal.x) + std::f64::consts::FRAC_PI_2 - s.angle;
    let t = if s.omega > 0.0 {
        (psi - half_cone).rem_euclid(two_pi) / s.omega
    } else {
        (-half_cone - psi).rem_euclid(two_pi) / (-s.omega)
    };
    // Step just inside the cone so the feature answers.
    t + 1e-12 / s.omega.abs().max(1e-300) + 1e-15
}

/// The free flight a search follows: the body leaves `start` at absolute time `t0` under `gravity`; a time `tau`
/// of the search is `t0 + tau` for the lines.
#[derive(Clone, Copy, Debug)]
struct Flight<'a> {
    t0: f64,
    start: &'a BodyState,
    gravity: &'a Vector2<f64>,
}

/// First approach time of feature `f` to `line` in `[from, horizon]` of `flight`, `Ok(None)` if none, `Err(tau)`
/// if the search ran out of steps at `tau`.
fn feature_root(
    shape: &Shape,
    f: Feature,
    line: &Line,
    flight: Flight,
    from: f64,
    horizon: f64,
    anchored: bool,
) -> Result<Option<f64>, f64> {
    let Flight { t0, start, gravity } = flight;
    // Against a fixed line a disk's rim, and any vertex of a body that does not turn, moves on a parabola: its
    // gap is exactly quadratic in time, so its root is closed-form (and, from an anchored impact, exactly
    // `-2 g' / (n . gravity)`: the bounce is symmetric to the last float).
    let translating_vertex = matches!(f, Feature::Vertex(_)) && start.omega == 0.0;
    if (f == Feature::Rim || translating_vertex) && !line.is_moving() {
        return Ok(parabola_root(shape, f, line, start, gravity, horizon, anchored));
    }
    let kappa = curvature_bound(shape, f, line, start, gravity);
    let gap_at = |tau: f64| feature_gap_at(shape, f, &ballistic(start, gravity, tau), line, t0 + tau);
    let mut tau = from;
    for _ in 0..MAX_STEPS {
        if tau > horizon {
            return Ok(None);
        }
        let Some(fg) = gap_at(tau) else {
            tau += arc_entry_time(shape, line, &ballistic(start, gravity, tau));
            continue;
        };
        let (mut g, r) = (fg.gap, fg.rate);
        if anchored && tau == 0.0 {
            g = 0.0; // the impact just resolved left this pair exactly in contact
        }
        if g <= GAP_TOL {
            if r < -RATE_TOL && !(anchored && tau == 0.0) {
                let width = 2.0 * g.max(0.0) / (-r) + TIME_TOL;
                match refine(&gap_at, tau, (tau + width).min(horizon), horizon) {
                    Some(t) => return Ok(Some(t)),
                    // Closing within round-off yet never below zero before the horizon: a graze.
                    None => {
                        tau += width.max(1e-9);
                        continue;
                    }
                }
            }
            // Touching but not closing: a graze, or the separating pair of the last impact.
            g = g.max(0.0);
            let h = bound_step(g, r.max(0.0), kappa);
            if h > 1e-9 || kappa >= 0.0 {
                tau += h;
                continue;
            }
            // A graze with g = g' = 0: nudge past it. If the gap went negative inside the nudge, the crossing
            // there is an impact only if the feature is closing at it.
            let nudge = 1e-9;
            if let Some(n) = gap_at(tau + nudge) {
                if n.gap < -GAP_TOL {
                    if let Some(t) = refine(&gap_at, tau, tau + nudge, horizon) {
                        if gap_at(t).is_some_and(|c| c.rate < -RATE_TOL) {
                            return Ok(Some(t));
                        }
                    }
                }
            }
            tau += nudge;
            continue;
        }
        tau += bound_step(g, r, kappa);
    }
    Err(tau)
}

/// The first crossing at or after `lo` (where the gap is >= 0): grows `[lo, hi]` until the gap is negative at
/// its upper end (never past `horizon`), then bisects it to [`TIME_TOL`] or to adjacent floats. `None` if the
/// gap stays non-negative up to the horizon.
fn refine(
    gap_at: &impl Fn(f64) -> Option<crate::geometry::proximity::FeatureGap>,
    lo: f64,
    hi: f64,
    horizon: f64,
) -> Option<f64> {
    let mut lo = lo;
    let mut hi = hi.max(lo);
    let below = |t: f64| gap_at(t).is_some_and(|h| h.gap < 0.0);
    let mut width = (hi - lo).max(TIME_TOL);
    while !below(hi) {
        if hi >= horizon {
            return None;
        }
        width *= 2.0;
        hi = (lo + width).min(horizon);
    }
    // Bisect to TIME_TOL and, for fast bodies, on until the gap at the safe end is within GAP_TOL; return the
    // safe end, where the gap is still >= 0, so an impact never starts in penetration.
    let gap_lo = |t: f64| gap_at(t).map_or(f64::INFINITY, |h| h.gap);
    loop {
        let mid = 0.5 * (lo + hi);
        if (hi - lo <= TIME_TOL && gap_lo(lo) <= GAP_TOL) || mid <= lo || mid >= hi {
            break;
        }
        if below(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(polish(&gap_lo, lo, hi))
}

/// Narrows a bracket `[lo, hi]` of a crossing (gap `>= 0` at `lo`, `< 0` at `hi`) towards adjacent floats by
/// the Illinois variant of regula falsi, keeping the safe end. An absolute [`TIME_TOL`] is not enough for slow
/// approaches: the approach speed is off by `|g| dt` for a time `dt` off, so a bounce at 2e-6 m/s located to
/// 1e-13 s has its impulse off by 5e-7 relative (box-flat-landing's late bounces were 1e-9 to 1.3e-8 off); `tau`
/// counts from the search's start, so it resolves such a root to far below 1e-13 s.
fn polish(gap: &impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let (mut g_lo, mut g_hi) = (gap(lo), gap(hi));
    if !(g_lo >= 0.0 && g_hi < 0.0) {
        return lo;
    }
    // The side kept twice in a row has its value halved (Illinois), so the bracket shrinks from both ends.
    let mut kept = 0i8;
    for _ in 0..60 {
        if g_lo == 0.0 {
            break;
        }
        let t = lo + (hi - lo) * (g_lo / (g_lo - g_hi));
        let t = if t > lo && t < hi { t } else { 0.5 * (lo + hi) };
        if t <= lo || t >= hi {
            break;
        }
        let g = gap(t);
        if g >= 0.0 {
            (lo, g_lo) = (t, g);
            if kept == 1 {
                g_hi *= 0.5;
            }
            kept = 1;
        } else {
            (hi, g_hi) = (t, g);
            if kept == -1 {
                g_lo *= 0.5;
            }
            kept = -1;
        }
    }
    lo
}

/// Closed-form first contact of a feature whose gap to a fixed line is `g(t) = g0 + g0' t + (n . gravity) t^2 / 2`
/// exactly: a disk's rim, or a vertex of a body that does not turn.
fn parabola_root(
    shape: &Shape,
    f: Feature,
    line: &Line,
    start: &BodyState,
    gravity: &Vector2<f64>,
    horizon: f64,
    anchored: bool,
) -> Option<f64> {
    let fg = crate::geometry::proximity::feature_gap(shape, f, start, line)?;
    let g0 = if anchored { 0.0 } else { fg.gap.max(0.0) };
    let (r, a) = (fg.rate, line.normal.dot(gravity));
    let tau = if g0 == 0.0 {
        if r < -RATE_TOL {
            0.0
        } else if a < 0.0 {
            // Returns to the line after the ballistic arc: g = r t + a t^2 / 2 = 0.
            -2.0 * r / a
        } else {
            return None;
        }
    } else {
        bound_step(g0, r, a)
    };
    (tau.is_finite() && tau <= horizon).then_some(tau)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;

    #[test]
    fn bound_step_is_the_first_root() {
        for &(g, r, k) in &[(1.0, -1.0, -1.0), (1.0, 1.0, -2.0), (0.5, -3.0, 1.0), (2.0, -1.0, 0.0)] {
            let h = bound_step(g, r, k);
            println!("g={g} r={r} k={k}: h={h}");
            assert!((g + r * h + 0.5 * k * h * h).abs() < 1e-12);
        }
        assert_eq!(bound_step(1.0, -0.1, 1.0), f64::INFINITY);
    }

    #[test]
    fn a_spinning_square_is_not_missed_near_a_line() {
        // A square spinning at 40 rad/s whose corner dips 0.2 mm below a line for under 1 ms per pass.
        let body = RigidBody { mass: 1.0, inertia: 1.0, shape: Shape::Box { half_extents: Vector2::new(1.0, 1.0) } };
        let depth = 1.414;
        let line = Line::new("floor", Point2::new(0.0, -depth), Vector2::new(1.0, 0.0), Point2::origin()).unwrap();
        let s = BodyState { position: Point2::origin(), angle: 0.0, velocity: Vector2::zeros(), omega: 40.0 };
        let c = first_contacts(&body, &[line], 0.0, &s, &Vector2::zeros(), 1.0, &[]).unwrap();
        // The corner at -135 deg turns towards -90 deg and reaches y = -depth at -90 deg - acos(depth / sqrt 2).
        let delta = (depth / 2f64.sqrt()).acos();
        let exact = (std::f64::consts::FRAC_PI_4 - delta) / 40.0;
        println!("found {:?}, exact {exact}", c.first());
        assert_eq!(c[0].feature, Feature::Vertex(0));
        assert!((c[0].tau - exact).abs() < 1e-12);
    }
}
