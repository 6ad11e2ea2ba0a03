//! Which steps need the exact-shape gap: an allocation-free screen for the no-output path.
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
    let d = line.signed_distance(&s.position);
    if d > reach + MARGIN {
        return true;
    }
    let u = Rotation2::new(s.angle).inverse() * (-line.normal);
    d - support_value(shape, u) > MARGIN
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point2, Vector2};

    use super::*;
    use crate::geometry::{proximity, ParabolicArc};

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
