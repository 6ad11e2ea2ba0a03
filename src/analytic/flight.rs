//! Free flight between impacts under constant gravity (eq. (8) with no contact force).
//!
//! Closed form is exact: `x(t) = x0 + v0 t + g t^2 / 2`, `phi(t) = phi0 + omega t`. The paper integrated the
//! same equations with the classical fourth-order Runge-Kutta method; [`rk4_step`] is kept for comparing cost
//! and error. For this right-hand side (constant acceleration) RK4 reproduces the polynomial solution up to
//! round-off, so its only error in this harness comes from detecting impacts on its step grid.

use crate::model::BodyState;
use nalgebra::{Point2, Vector2};

/// Exact ballistic state after `tau` seconds.
pub fn ballistic(s: &BodyState, gravity: &Vector2<f64>, tau: f64) -> BodyState {
    BodyState {
        position: s.position + s.velocity * tau + gravity * (0.5 * tau * tau),
        angle: s.angle + s.omega * tau,
        velocity: s.velocity + gravity * tau,
        omega: s.omega,
    }
}

/// One classical RK4 step of length `h` for `x' = v, v' = g, phi' = omega, omega' = 0`.
pub fn rk4_step(s: &BodyState, gravity: &Vector2<f64>, h: f64) -> BodyState {
    // y = (x, v); f(y) = (v, g). Written out so the four stages are visible.
    let k1x = s.velocity;
    let k2x = s.velocity + gravity * (h / 2.0);
    let k3x = s.velocity + gravity * (h / 2.0);
    let k4x = s.velocity + gravity * h;
    let dx = (k1x + k2x * 2.0 + k3x * 2.0 + k4x) * (h / 6.0);
    let dv = gravity * h; // (g + 2g + 2g + g) h / 6
    BodyState {
        position: Point2::from(s.position.coords + dx),
        angle: s.angle + s.omega * h,
        velocity: s.velocity + dv,
        omega: s.omega,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_matches_closed_form_for_constant_gravity() {
        let s =
            BodyState { position: Point2::new(5.0, 8.0), angle: 0.3, velocity: Vector2::new(-4.0, 12.0), omega: 1.5 };
        let g = Vector2::new(0.0, -9.81);
        let mut r = s;
        for _ in 0..100 {
            r = rk4_step(&r, &g, 0.01);
        }
        let c = ballistic(&s, &g, 1.0);
        println!("rk4 {:?}\nexact {:?}", r, c);
        assert!((r.position - c.position).norm() < 1e-12);
        assert!((r.velocity - c.velocity).norm() < 1e-12);
    }
}
