//! The contact frame between a body and a line, and the generalized force directions `W_N`, `W_H`.
//!
//! Generalized coordinates of the body are `q = (x, y, phi)` (the paper's eq. (8) orders them
//! `(z, phi, x, y)` with the platform position `z` first; the platforms are fixed here, so `z` drops out).
//! For a contact point at lever arm `r` from the centre of mass, normal `n` and tangent `t`, the relative
//! velocities of eq. (10) are `gN' = W_N^T q'`, `gH' = W_H^T q'` with
//!
//! ```text
//! W_N = (n_x, n_y, r x n),   W_H = (t_x, t_y, r x t),   r x v = r_x v_y - r_y v_x
//! ```
//!
//! and `omega_N = omega_H = 0` for a fixed straight line, as the paper states below eq. (10).

use nalgebra::{Matrix2, Matrix3, Point2, Vector2, Vector3};

/// Where and how a body touches a line at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactFrame {
    /// Contact point on the body, world frame.
    pub point: Point2<f64>,
    /// Unit normal of the line towards the body.
    pub normal: Vector2<f64>,
    /// Unit tangent of the line (the scene's direction).
    pub tangent: Vector2<f64>,
    /// Lever arm `r`: contact point minus centre of mass.
    pub lever: Vector2<f64>,
    /// Signed normal distance `g_N` (eq. (4)).
    pub gap: f64,
    /// Velocity of the line (the platform's `z'`, zero for a fixed line).
    pub platform_velocity: Vector2<f64>,
}

impl ContactFrame {
    /// `W_N`: the generalized direction of the normal contact force.
    #[inline]
    pub fn w_n(&self) -> Vector3<f64> {
        Vector3::new(self.normal.x, self.normal.y, self.lever.perp(&self.normal))
    }

    /// `W_H`: the generalized direction of the tangential contact force.
    #[inline]
    pub fn w_h(&self) -> Vector3<f64> {
        Vector3::new(self.tangent.x, self.tangent.y, self.lever.perp(&self.tangent))
    }

    /// Relative velocities `(gN', gH')` of eq. (10) for generalized velocity `qdot = (vx, vy, omega)`: the
    /// body's `W^T q'` minus the platform's velocity along `n` and `t` (the paper's `z'` terms).
    #[inline]
    pub fn relative_velocity(&self, qdot: &Vector3<f64>) -> Vector2<f64> {
        Vector2::new(
            self.w_n().dot(qdot) - self.normal.dot(&self.platform_velocity),
            self.w_h().dot(qdot) - self.tangent.dot(&self.platform_velocity),
        )
    }

    /// The effective inverse mass `G = [[A, B], [B, C]]` of eq. (19) for inverse mass matrix `m_inv`.
    pub fn delassus(&self, m_inv: &Matrix3<f64>) -> Matrix2<f64> {
        delassus(m_inv, &self.w_n(), &self.w_h())
    }
}

/// `G = [W_N W_H]^T M^-1 [W_N W_H]`: `A = W_N' M^-1 W_N`, `B = W_N' M^-1 W_H`, `C = W_H' M^-1 W_H` (eq. (19);
/// the paper writes the omega symbols there, meaning the W columns of eq. (10)).
pub fn delassus(m_inv: &Matrix3<f64>, w_n: &Vector3<f64>, w_h: &Vector3<f64>) -> Matrix2<f64> {
    let a = w_n.dot(&(m_inv * w_n));
    let b = w_n.dot(&(m_inv * w_h));
    let c = w_h.dot(&(m_inv * w_h));
    Matrix2::new(a, b, b, c)
}
