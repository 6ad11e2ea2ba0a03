//! Which steps need the exact-shape gap (and, for Box2D, its contacts read): an allocation-free screen.
//!
//! `geometry::proximity::gap` is the reference (and what samples and impacts use), but it allocates; the step
//! loop asks it only where the exact shape may be within [`MARGIN`] of a line. The screen evaluates the exact
//! support value `h(u) = max_s u . s` of the shape in the body-frame direction `u = R^T (-n)` in closed form,
//! so `gap = n . (x - p) - h(u)` up to round-off, far below the margin.

use nalgebra::{Rotation2, Vector2};

use crate::geometry::{Line, Shape};
use crate::model::BodyState;

/// Gaps above this (m) are certainly positive: the step needs no exact gap.
pub const MARGIN: f64 = 1e-9;

/// Support value of the exact shape in body-frame unit direction `u`.
fn support_value(shape: &Shape, u: Vector2<f64>) -> f64 {
    match shape {
        Shape::Circle { radius } => *radius,
        Shape::Box { half_extents: h } => h.x * u.x.abs() + h.y * u.y.abs(),
        Shape::Polygon { vertices } => vertices.iter().map(|v| u.dot(&v.coords)).fold(f64::NEG_INFINITY, f64::max),
        Shape::Parabola(arc) => {
            // Along the arc `u . p(x)` is concave where `u_y > 0` (its maximum is the tangent point when that
            // lies on the arc) and convex otherwise; the chord adds nothing beyond its end points.
            let w = arc.half_width;
            let ends = u.dot(&arc.point(-w).coords).max(u.dot(&arc.point(w).coords));
            arc.tangent_parameter(u).map_or(ends, |x| ends.max(u.dot(&arc.point(x).coords)))
        }
    }
}

/// Whether the exact shape in state `s` is certainly more than [`MARGIN`] clear of `line`; `reach` is the
/// shape's bounding radius. `line` is where the line is at the state's time (a [`Line::at`] snapshot for a
/// moving line).
pub fn clear_of(shape: &Shape, reach: f64, s: &BodyState, line: &Line) -> bool {
    clear_by(shape, reach, s, line, MARGIN)
}

/// Whether the exact shape in state `s` is certainly more than `margin` clear of `line` (as [`clear_of`]).
pub fn clear_by(shape: &Shape, reach: f64, s: &BodyState, line: &Line, margin: f64) -> bool {
    let d = line.signed_distance(&s.position);
    if d > reach + margin {
        return true;
    }
    let u = Rotation2::new(s.angle).inverse() * (-line.normal);
    d - support_value(shape, u) > margin
}

/// A line's largest speed (m/s): its drift plus its oscillation's peak.
pub fn peak_speed(line: &Line) -> f64 {
    let m = &line.motion;
    if m.is_fixed() {
        return 0.0;
    }
    m.velocity.norm() + m.amplitude.norm() * std::f64::consts::TAU * m.frequency
}

/// How many steps after state `s` the body surely ends farther than `margin` from every line of `lines` (each
/// where it is at the state's time) in free flight: its centre moves at most `|v| T + |g| T^2 / 2 + |g| dt T` in
/// a time `T` (the last term for the sub-steps' semi-implicit Euler), plus `f32` rounding of its position per
/// step, every line at most its peak speed `peak` times `T`, and the shape is within `reach` of its centre. At
/// most as many steps as keep its turn below a radian (the angle is unwrapped from one read to the next).
pub fn free_steps(s: &BodyState, lines: &[Line], reach: f64, g: f64, peak: f64, dt: f64, margin: f64) -> usize {
    let clear = lines.iter().map(|l| l.signed_distance(&s.position)).fold(f64::INFINITY, f64::min) - reach - margin;
    if clear.is_nan() || clear <= 0.0 {
        return 0;
    }
    let rounding = crate::engine::limits::spacing(s.position.coords.amax(), crate::model::Precision::F32) / dt;
    let (a, b) = (0.5 * g, s.velocity.norm() + g * dt + peak + rounding);
    // The time T at which a T^2 + b T reaches `clear`.
    let t = if a > 0.0 { 2.0 * clear / (b + (b * b + 4.0 * a * clear).sqrt()) } else { clear / b };
    let t = if s.omega != 0.0 { t.min(1.0 / s.omega.abs()) } else { t };
    // One step less: the bound holds at the ends of the steps strictly before `t`.
    ((t / dt).floor() - 1.0).clamp(0.0, 1e9) as usize
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point2, Vector2};

    use super::*;
    use crate::geometry::{proximity, ParabolicArc};

    /// Over the steps `free_steps` gives, the ballistic body stays clear of the floor by the margin; a few steps
    /// later it is not, so the bound is not idle either; a fast spin shortens it.
    #[test]
    fn free_steps_end_clear_of_every_line() {
        let floor = Line::new("floor", Point2::origin(), Vector2::x(), Point2::new(0.0, 1.0)).unwrap();
        let (g, dt, margin, reach) = (9.81, 1e-3, 0.04, 0.5);
        let s =
            BodyState { position: Point2::new(0.0, 10.0), angle: 0.0, velocity: Vector2::new(3.0, -5.0), omega: 0.5 };
        let m = free_steps(&s, std::slice::from_ref(&floor), reach, g, 0.0, dt, margin);
        let height = |k: usize| {
            let t = k as f64 * dt;
            s.position.y + s.velocity.y * t - 0.5 * g * t * t - reach
        };
        println!(
            "{m} free steps; clearance then {:.4} m, at the impact step {}",
            height(m),
            (1..).find(|&k| height(k) <= margin).unwrap()
        );
        assert!((1..=m).all(|k| height(k) > margin));
        assert!(m > 500 && height(m + 200) < margin);
        // A turn of at most a radian between reads: 1 / omega.
        let spinning = BodyState { omega: 100.0, ..s };
        assert!(free_steps(&spinning, std::slice::from_ref(&floor), reach, g, 0.0, dt, margin) <= 10);
    }

    #[test]
    fn screen_value_is_the_exact_gap() {
        let shapes = [
            Shape::Parabola(ParabolicArc { p1: 2.0, p2: 2.0, half_width: 1.0 }),
            Shape::Parabola(ParabolicArc { p1: 0.3, p2: -0.5, half_width: 2.0 }),
            Shape::Circle { radius: 0.5 },
            Shape::Box { half_extents: Vector2::new(0.5, 0.1) },
            Shape::Polygon { vertices: vec![Point2::new(0.0, -1.0), Point2::new(1.0, 0.5), Point2::new(-0.5, 0.7)] },
        ];
        let line = Line::new("l", Point2::new(0.3, -4.0), Vector2::new(1.0, 0.4), Point2::new(0.0, 10.0)).unwrap();
        for shape in &shapes {
            for k in 0..200 {
                let s = BodyState {
                    position: Point2::new(0.1 * k as f64, 0.05 * k as f64),
                    angle: 0.37 * k as f64 - 20.0,
                    velocity: Vector2::zeros(),
                    omega: 0.0,
                };
                let exact = proximity::gap(shape, &s, &line);
                let u = Rotation2::new(s.angle).inverse() * (-line.normal);
                let screened = line.signed_distance(&s.position) - support_value(shape, u);
                assert!((exact - screened).abs() < 1e-12, "{shape:?} at {s:?}: {exact} vs {screened}");
            }
        }
    }
}
