//! Distance between the body and a line: per feature and overall (eq. (1)-(4) for a convex contour and a line).

use nalgebra::{Point2, Rotation2, Vector2};

use super::{ContactFrame, Line, LineAt, Shape};
use crate::model::{BodyState, Feature};

/// Gap, gap rate and contact point of one feature against one line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeatureGap {
    /// Signed distance of the feature from the line, `g_N`.
    pub gap: f64,
    /// `d g_N / dt`: the normal velocity of the material point where the feature touches (by the envelope
    /// theorem this is the derivative of the feature's distance function also for the sliding tangent point
    /// of the arc).
    pub rate: f64,
    /// The touching material point, body frame.
    pub body_point: Point2<f64>,
}

/// The body-frame direction in which a line sees the shape: `R^T (-n)`.
fn direction_to_line(state: &BodyState, line: &Line) -> Vector2<f64> {
    state.rotation().inverse() * (-line.normal)
}

/// Gap of feature `f` against `line`, or `None` where the feature cannot be the touching point (the arc
/// interior facing away).
pub fn feature_gap(shape: &Shape, f: Feature, state: &BodyState, line: &Line) -> Option<FeatureGap> {
    let at = LineAt { line, origin: line.point, velocity: Vector2::zeros(), acceleration: Vector2::zeros() };
    feature_gap_on(shape, f, state, &state.rotation(), &at)
}

/// [`feature_gap`] against a line that may move: the line where it is at time `t`, and the gap rate relative to
/// its velocity.
pub fn feature_gap_at(shape: &Shape, f: Feature, state: &BodyState, line: &Line, t: f64) -> Option<FeatureGap> {
    feature_gap_on(shape, f, state, &state.rotation(), &line.at_time(t))
}

/// [`feature_gap_at`] with the body's rotation `rot` and the line's instant `at` given, so that one evaluation
/// of many features does the trigonometry once.
pub fn feature_gap_on(
    shape: &Shape,
    f: Feature,
    state: &BodyState,
    rot: &Rotation2<f64>,
    at: &LineAt,
) -> Option<FeatureGap> {
    let normal = at.line.normal;
    let s = shape.feature_point(f, rot.inverse() * (-normal))?;
    let r = rot * s.coords;
    let p = state.position + r;
    let rate = normal.dot(&state.point_velocity(&r)) - normal.dot(&at.velocity);
    Some(FeatureGap { gap: at.signed_distance(&p), rate, body_point: s })
}

/// [`contact_frame`] against a line that may move, at time `t`.
pub fn contact_frame_at(shape: &Shape, state: &BodyState, line: &Line, t: f64) -> (Feature, ContactFrame) {
    let (f, s) = shape.support(direction_to_line(state, line));
    (f, frame_at_time(state, line, &s, t))
}

/// [`frame_at`] against a line that may move, at time `t` (with the platform velocity).
pub fn frame_at_time(state: &BodyState, line: &Line, s: &Point2<f64>, t: f64) -> ContactFrame {
    frame_on(state, &state.rotation(), &line.at_time(t), s)
}

/// [`frame_at_time`] with the body's rotation `rot` and the line's instant `at` given.
#[inline]
pub fn frame_on(state: &BodyState, rot: &Rotation2<f64>, at: &LineAt, s: &Point2<f64>) -> ContactFrame {
    let lever = rot * s.coords;
    let point = state.position + lever;
    ContactFrame {
        point,
        normal: at.line.normal,
        tangent: at.line.tangent,
        lever,
        gap: at.signed_distance(&point),
        platform_velocity: at.velocity,
    }
}

/// The contact frame at the closest point of the shape to the line (the support point towards the line).
pub fn contact_frame(shape: &Shape, state: &BodyState, line: &Line) -> (Feature, ContactFrame) {
    let (f, s) = shape.support(direction_to_line(state, line));
    (f, frame_at(state, line, &s))
}

/// The contact frame at body-frame point `s`.
pub fn frame_at(state: &BodyState, line: &Line, s: &Point2<f64>) -> ContactFrame {
    let lever = state.rotation() * s.coords;
    let point = state.position + lever;
    ContactFrame {
        point,
        normal: line.normal,
        tangent: line.tangent,
        lever,
        gap: line.signed_distance(&point),
        platform_velocity: Vector2::zeros(),
    }
}

/// Minimum signed distance of the shape from the line.
pub fn gap(shape: &Shape, state: &BodyState, line: &Line) -> f64 {
    contact_frame(shape, state, line).1.gap
}
