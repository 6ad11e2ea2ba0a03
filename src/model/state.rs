//! The moving body's state: pose and velocity at one instant.

use nalgebra::{Point2, Rotation2, Vector2, Vector3};

/// Pose and velocity of the body at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyState {
    /// Centre of mass, world frame.
    pub position: Point2<f64>,
    /// Rotation angle `phi` (rad, counter-clockwise).
    pub angle: f64,
    /// Centre-of-mass velocity.
    pub velocity: Vector2<f64>,
    /// Angular velocity `phi'`.
    pub omega: f64,
}

impl BodyState {
    /// Generalized coordinates `q = (x, y, phi)`.
    pub fn q(&self) -> Vector3<f64> {
        Vector3::new(self.position.x, self.position.y, self.angle)
    }

    /// Generalized velocity `q' = (vx, vy, omega)`.
    pub fn qdot(&self) -> Vector3<f64> {
        Vector3::new(self.velocity.x, self.velocity.y, self.omega)
    }

    /// Replaces the velocity by generalized velocity `qdot`.
    pub fn with_qdot(mut self, qdot: &Vector3<f64>) -> Self {
        self.velocity = Vector2::new(qdot.x, qdot.y);
        self.omega = qdot.z;
        self
    }

    /// Rotation from body to world frame.
    pub fn rotation(&self) -> Rotation2<f64> {
        Rotation2::new(self.angle)
    }

    /// World position of body-frame point `s`.
    pub fn to_world(&self, s: &Point2<f64>) -> Point2<f64> {
        self.position + self.rotation() * s.coords
    }

    /// World velocity of the material point at lever arm `r` (world frame) from the centre of mass:
    /// `v + omega x r`.
    pub fn point_velocity(&self, r: &Vector2<f64>) -> Vector2<f64> {
        self.velocity + self.omega * Vector2::new(-r.y, r.x)
    }
}
