//! The kinematics of one closed contact at one instant: its frame, its row of the acceleration-level problem
//! (eq. (7) with the support-function identity for `gN''`, see [`super`]), and its relative velocities.

use nalgebra::{Rotation2, Vector3};

use super::Closed;
use crate::analytic::laws::complementarity::{ContactRow, Normal, Tangential};
use crate::geometry::proximity::frame_on;
use crate::geometry::{ContactFrame, LineAt, Shape};
use crate::model::BodyState;
use crate::model::Feature;
use crate::scene::Scene;

/// Radius of curvature of the contour at body point `s` of feature `f`.
#[inline]
fn curvature_radius(shape: &Shape, f: Feature, s: &nalgebra::Point2<f64>) -> f64 {
    match (shape, f) {
        (Shape::Parabola(arc), Feature::Arc) => arc.radius_of_curvature(s.x),
        (Shape::Circle { radius }, Feature::Rim) => *radius,
        _ => 0.0,
    }
}

/// One closed contact at one instant: its frame, its row of the complementarity problem, and its velocities.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics {
    /// The contact frame at the feature's point.
    pub frame: ContactFrame,
    /// The contact's row of the acceleration-level problem.
    pub row: ContactRow,
    /// `(gN', gH')` relative to the line.
    pub velocity: nalgebra::Vector2<f64>,
}

/// The kinematics of contact `c` at `(t, s)`, or `None` where its feature no longer faces the line.
pub fn kinematics(scene: &Scene, t: f64, s: &BodyState, c: Closed, tangential: Tangential) -> Option<Kinematics> {
    kinematics_on(scene, s, &s.rotation(), &scene.obstacles[c.line].at_time(t), c.feature, tangential)
}

/// [`kinematics`] of feature `feature` on the line at its instant `line`, with the body's rotation `rot`.
#[inline(always)]
pub(super) fn kinematics_on(
    scene: &Scene,
    s: &BodyState,
    rot: &Rotation2<f64>,
    line: &LineAt,
    feature: Feature,
    tangential: Tangential,
) -> Option<Kinematics> {
    let (normal, tangent) = (line.line.normal, line.line.tangent);
    let p = scene.body.shape.feature_point(feature, rot.inverse() * (-normal))?;
    let frame = frame_on(s, rot, line, &p);
    let rho = curvature_radius(&scene.body.shape, feature, &p);
    let free = Vector3::new(scene.gravity.x, scene.gravity.y, 0.0);
    let (w_n, w_h) = (frame.w_n(), frame.w_h());
    let z2 = line.acceleration;
    let w2 = s.omega * s.omega;
    let r = frame.lever;
    let row = ContactRow {
        w_n,
        w_h,
        b_n: w_n.dot(&free) - w2 * (normal.dot(&r) + rho) - normal.dot(&z2),
        b_h: w_h.dot(&free) - w2 * tangent.dot(&r) - tangent.dot(&z2),
        mu: scene.contact.mu,
        tangential,
        normal: Normal::Unilateral,
    };
    Some(Kinematics { frame, row, velocity: frame.relative_velocity(&s.qdot()) })
}
