//! The rigid body's constant parameters: mass, inertia and shape (its state is [`BodyState`]).

use nalgebra::{Matrix3, Vector2, Vector3};

use crate::geometry::Shape;
use crate::model::BodyState;

/// Mass properties and shape of the moving body. The centre of mass is the body-frame origin.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidBody {
    /// Mass `m` (kg).
    pub mass: f64,
    /// Moment of inertia about the centre of mass.
    pub inertia: f64,
    /// Outline in the body frame, the centre of mass at its origin.
    pub shape: Shape,
}

impl RigidBody {
    /// `M^-1`, the inverse of the mass matrix `M = diag(m, m, I)` of eq. (8), for `q = (x, y, phi)`.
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
