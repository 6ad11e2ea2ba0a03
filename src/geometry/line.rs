//! Fixed straight lines: the blade platforms of the paper's example.

use nalgebra::{Point2, Vector2};

/// An infinite fixed line. `normal` points to the side the body starts on (the free side), so the signed
/// distance [`Line::signed_distance`] is positive while the body is clear of the line, as `g_N` in eq. (4).
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    pub name: String,
    /// A point on the line.
    pub point: Point2<f64>,
    /// Unit tangent: the scene's `direction`, normalised. The paper's tangential direction `H` (eq. (10)).
    pub tangent: Vector2<f64>,
    /// Unit normal towards the free side.
    pub normal: Vector2<f64>,
}

impl Line {
    /// Builds the line through `point` along `direction`, its normal chosen towards `free_side`.
    /// Returns `None` if the direction is zero or `free_side` lies on the line.
    pub fn new(name: &str, point: Point2<f64>, direction: Vector2<f64>, free_side: Point2<f64>) -> Option<Line> {
        let len = direction.norm();
        if !(len > 0.0) || !len.is_finite() {
            return None;
        }
        let tangent = direction / len;
        let mut normal = Vector2::new(tangent.y, -tangent.x);
        let side = normal.dot(&(free_side - point));
        if side == 0.0 {
            return None;
        }
        if side < 0.0 {
            normal = -normal;
        }
        Some(Line { name: name.to_string(), point, tangent, normal })
    }

    /// Signed distance of a world point from the line, positive on the free side.
    pub fn signed_distance(&self, p: &Point2<f64>) -> f64 {
        self.normal.dot(&(p - self.point))
    }
}
