//! The rigid body: its constant parameters and its state (pose and velocity).

use nalgebra::{Matrix3, Point2, Rotation2, Vector2, Vector3};

use crate::geometry::Shape;

/// Mass properties and shape of the moving body. The centre of mass is the body-frame origin.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidBody {
    pub mass: f64,
    /// Moment of inertia about the centre of mass.
    pub inertia: f64,
    pub shape: Shape,
}

impl RigidBody {
    /// The mass matrix `M = diag(m, m, I)` of eq. (8), for `q = (x, y, phi)`.
    pub fn mass_matrix(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&Vector3::new(self.mass, self.mass, self.inertia))
    }

    /// `M^-1`.
    pub fn inverse_mass_matrix(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&Vector3::new(1.0 / self.mass, 1.0 / self.mass, 1.0 / self.inertia))
    }

    /// Kinetic energy `1/2 q'^T M q'`.
    pub fn kinetic_energy(&self, s: &BodyState) -> f64 {
        0.5 * self.mass * s.velocity.norm_squared() + 0.5 * self.inertia * s.omega * s.omega
    }

    /// Potential energy `-m g . x` (zero at the world origin).
    pub fn potential_energy(&self, s: &BodyState, gravity: &Vector2<f64>) -> f64 {
        -self.mass * gravity.dot(&s.position.coords)
    }
}

/// Pose and velocity of the body at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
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

    /// World velocity of the material point at lever arm `r` (world frame) from the centre of mass.
    pub fn point_velocity(&self, r: &Vector2<f64>) -> Vector2<f64> {
        self.velocity + self.omega * Vector2::new(-r.y, r.x)
    }
}
