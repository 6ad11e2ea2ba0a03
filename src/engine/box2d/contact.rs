//! A step's contact impulses read out of Box2D into [`StepContact`], per obstacle.
//!
//! After each step the body's touching contacts are read once (`b2Body_GetContactData`, body.c: every contact
//! whose manifold has points, speculative ones included). A contact's shapes are the body's (one of its
//! pieces) and an obstacle's segment; its manifold normal points from shape A to shape B, and the solver pushes
//! B along `+normal` and A along `-normal`, with the friction impulse along `rightPerp(normal) = (n_y, -n_x)`
//! (`b2SolveContactsTask`, contact_solver.c). Contact ids expire at the next step, so nothing is kept.
//!
//! # What each manifold point gives, and what it does not
//!
//! - `totalNormalImpulse`: the normal impulse the point applied over the whole step: warm start, solve and
//!   relax of every sub-step and the restitution pass (`b2WarmStartContactsTask`, `b2SolveContactsTask`,
//!   `b2ApplyRestitutionTask` each add their increment to it). It is the normal impulse used here (the trigger
//!   and `lambda_n`), exact up to `f32` round-off.
//! - `tangentImpulse`: the accumulated friction impulse of the **last sub-step** only (each sub-step applies
//!   its accumulated impulse again, `b2WarmStartContactsTask`): the step's total is not stored. It is
//!   recovered from the body's momentum: with `P = m (v1 - v0) - m g dt` (Box2D adds `h g` per sub-step,
//!   `b2IntegrateVelocitiesTask`, solver.c; nothing else but contacts acts on the body) and `N` the normal
//!   impulses summed as vectors, `P - N = sum_i tau_i t_i` over the obstacles `i` in contact, `t_i` the line's
//!   tangent. One obstacle: `tau = (P - N) . t` (the normal component of `P - N` is round-off). Two obstacles
//!   whose lines are not parallel: the 2x2 system, exactly. More, or parallel lines (degenerate): the
//!   least-norm correction of the prior `tau_i^0 = substeps x (last sub-step's tangent impulses)` that
//!   satisfies the balance (`A^T (A A^T)^+ (r - A tau^0)`, pseudo-inverse on the 2x2 `A A^T`). Without
//!   friction (`mu = 0`) Box2D applies none (the clamp is `mu` times the normal impulse) and `tau = 0`.
//! - An obstacle's tangential total is shared among its points for the per-point friction work in proportion
//!   to their last-sub-step tangent impulses when these have one sign, else to their normal impulses.
//! - `anchorA` / `anchorB`: the point relative to each body's centre at the step's **start**, world axes (the
//!   manifold is computed before the solve, `b2Collide`). The body's material point is followed from the start
//!   pose to the end pose as in the rapier adapter.
//!
//! # Pieces that share a vertex
//!
//! Two fan pieces of a compound body both report a manifold point where their common vertex touches. Box2D
//! solves them as two constraints on the same point (Gauss-Seidel: the second sees what the first left), so
//! their impulses add, and so they do here. The contact point and the slip are normal-impulse-weighted means,
//! `sum_p lambda_p x_p / sum_p lambda_p`: two coincident points `x` with `lambda_1`, `lambda_2` give exactly the
//! same mean as one point with `lambda_1 + lambda_2`, so no merging is needed and none is done.

use nalgebra::{Matrix2, Vector2};

use boxdd::{ContactData, ShapeId};

use crate::engine::detect::StepContact;
use crate::engine::EngineOptions;
use crate::geometry::Line;
use crate::model::BodyState;
use crate::scene::Scene;

/// One manifold point on the body.
#[derive(Clone, Copy, Debug)]
struct Point {
    /// Contact point relative to the body's centre at the step's start, world axes (m).
    anchor: Vector2<f64>,
    /// The normal impulse on the body over the step (N s), as a vector.
    normal: Vector2<f64>,
    /// Its magnitude (`totalNormalImpulse`).
    lambda: f64,
    /// Last sub-step's tangent impulse on the body along the line's tangent (N s).
    tangent_last: f64,
    /// The step's tangential impulse on the body along the line's tangent (N s), once solved.
    tau: f64,
}

/// The last step's contact points, grouped by obstacle.
pub struct Readout {
    points: Vec<Vec<Point>>,
    /// The obstacles' tangents.
    tangents: Vec<Vector2<f64>>,
    inv_mass: f64,
    /// `m g dt` as Box2D adds it (`n` sub-steps of `h g` in `f32`), per unit mass.
    gravity_step: Vector2<f64>,
    substeps: f64,
    frictionless: bool,
}

impl Readout {
    /// An empty read-out for the scene's world, with Box2D's step `dt` and `substeps`.
    pub fn new(scene: &Scene, options: &EngineOptions, dt: f32, substeps: i32) -> Self {
        let h = dt / substeps as f32;
        let g = Vector2::new(scene.gravity.x as f32 as f64, scene.gravity.y as f32 as f64);
        Readout {
            points: vec![Vec::new(); scene.obstacles.len()],
            tangents: scene.obstacles.iter().map(|l| l.tangent).collect(),
            // Box2D applies impulses times its f32 inverse mass (`b2Body_SetMassData`).
            inv_mass: (1.0 / scene.body.mass as f32) as f64,
            gravity_step: g * (substeps as f64 * h as f64),
            substeps: substeps as f64,
            frictionless: options.override_mu.unwrap_or(scene.contact.mu) == 0.0,
        }
    }

    /// Forgets the last step's points: a step with no contact (what [`Readout::update`] would read from an
    /// empty list).
    pub fn clear(&mut self) {
        for p in &mut self.points {
            p.clear();
        }
    }

    /// Reads the step from `pre` to `post`: `contacts` are the body's, `body` its shapes, `obstacles` the
    /// segment of each obstacle.
    pub fn update(
        &mut self,
        contacts: &[ContactData],
        body: &[ShapeId],
        obstacles: &[ShapeId],
        pre: &BodyState,
        post: &BodyState,
    ) {
        self.clear();
        let mut normal_sum = Vector2::zeros();
        for c in contacts {
            let (body_is_b, other) =
                if body.contains(&c.shape_id_b) { (true, c.shape_id_a) } else { (false, c.shape_id_b) };
            let Some(i) = obstacles.iter().position(|s| *s == other) else { continue };
            let m = &c.manifold;
            let sign = if body_is_b { 1.0 } else { -1.0 };
            let n = Vector2::new(m.normal.x as f64, m.normal.y as f64) * sign;
            let t = Vector2::new(n.y, -n.x);
            for mp in m.points() {
                let lambda = mp.total_normal_impulse as f64;
                if lambda == 0.0 && mp.tangent_impulse == 0.0 {
                    continue;
                }
                let a = if body_is_b { mp.anchor_b } else { mp.anchor_a };
                normal_sum += n * lambda;
                self.points[i].push(Point {
                    anchor: Vector2::new(a.x as f64, a.y as f64),
                    normal: n * lambda,
                    lambda,
                    tangent_last: mp.tangent_impulse as f64 * t.dot(&self.tangents[i]),
                    tau: 0.0,
                });
            }
        }
        if !self.frictionless {
            let momentum = (post.velocity - pre.velocity - self.gravity_step) / self.inv_mass;
            self.solve_tangential(momentum - normal_sum);
        }
    }

    /// Solves the obstacles' tangential totals from the residual `r = P - N` and shares them among points.
    fn solve_tangential(&mut self, r: Vector2<f64>) {
        let active: Vec<usize> =
            (0..self.points.len()).filter(|&i| self.points[i].iter().any(|p| p.lambda > 0.0)).collect();
        if active.is_empty() {
            return;
        }
        let prior: Vec<f64> = active
            .iter()
            .map(|&i| self.substeps * self.points[i].iter().map(|p| p.tangent_last).sum::<f64>())
            .collect();
        let mut a_a = Matrix2::zeros();
        let mut a_prior = Vector2::zeros();
        for (k, &i) in active.iter().enumerate() {
            let t = self.tangents[i];
            a_a += t * t.transpose();
            a_prior += t * prior[k];
        }
        let y = pseudo_inverse(&a_a) * (r - a_prior);
        for (k, &i) in active.iter().enumerate() {
            let tau = prior[k] + self.tangents[i].dot(&y);
            share(&mut self.points[i], tau);
        }
    }

    /// Obstacle `i`'s contact over the last step (`pre`, `post` the states it went between, `u`, `u0` the
    /// line's velocity over that step and the one before).
    pub fn contact(
        &self,
        i: usize,
        line: &Line,
        pre: &BodyState,
        post: &BodyState,
        u: Vector2<f64>,
        u0: Vector2<f64>,
    ) -> StepContact {
        let mut out = StepContact { line_velocity: u, line_velocity_pre: u0, ..Default::default() };
        let points = &self.points[i];
        if points.is_empty() {
            return out;
        }
        // The rotation from the start pose to the end pose carries the anchor (world axes) along.
        let turn = nalgebra::Rotation2::new(post.angle - pre.angle);
        for p in points {
            let impulse = p.normal + line.tangent * p.tau;
            let lambda_h = impulse.dot(&line.tangent);
            out.impulse += p.lambda;
            out.lambda_n += impulse.dot(&line.normal);
            out.lambda_h += lambda_h;
            let (lever0, lever1) = (p.anchor, turn * p.anchor);
            out.weighted_point += (pre.position.coords + lever0) * p.lambda;
            let slip0 = line.tangent.dot(&(pre.point_velocity(&lever0) - u0));
            let slip1 = line.tangent.dot(&(post.point_velocity(&lever1) - u));
            out.weighted_slip += slip1 * p.lambda;
            // Trapezoid over the step (see `engine::contact`).
            out.friction_work += lambda_h * 0.5 * (slip0 + slip1);
        }
        out
    }
}

/// Shares an obstacle's tangential total `tau` among its points: in proportion to their last-sub-step
/// tangent impulses when these have one sign and a non-zero sum, else to their normal impulses.
fn share(points: &mut [Point], tau: f64) {
    let last: f64 = points.iter().map(|p| p.tangent_last).sum();
    let one_sign = points.iter().all(|p| p.tangent_last >= 0.0) || points.iter().all(|p| p.tangent_last <= 0.0);
    let lambda: f64 = points.iter().map(|p| p.lambda).sum();
    for p in points.iter_mut() {
        p.tau = if one_sign && last != 0.0 {
            tau * p.tangent_last / last
        } else if lambda > 0.0 {
            tau * p.lambda / lambda
        } else {
            0.0
        };
    }
}

/// Moore-Penrose pseudo-inverse of a symmetric positive semi-definite 2x2 matrix (eigenvalues below `1e-9`
/// of the largest count as zero: parallel tangents).
fn pseudo_inverse(m: &Matrix2<f64>) -> Matrix2<f64> {
    let e = m.symmetric_eigen();
    let top = e.eigenvalues.amax();
    let mut out = Matrix2::zeros();
    if top == 0.0 {
        return out;
    }
    for k in 0..2 {
        let l = e.eigenvalues[k];
        if l > 1e-9 * top {
            let v = e.eigenvectors.column(k);
            out += v * v.transpose() / l;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(tangent_last: f64, lambda: f64) -> Point {
        Point { anchor: Vector2::zeros(), normal: Vector2::zeros(), lambda, tangent_last, tau: 0.0 }
    }

    #[test]
    fn two_lines_are_solved_exactly_and_parallel_ones_least_norm() {
        let t1 = Vector2::new(1.0, 0.0);
        let t2 = Vector2::new(0.6, 0.8);
        let r = t1 * 2.0 + t2 * -3.0;
        let m = t1 * t1.transpose() + t2 * t2.transpose();
        let y = pseudo_inverse(&m) * r;
        println!("tau = {}, {}", t1.dot(&y), t2.dot(&y));
        assert!((t1.dot(&y) - 2.0).abs() < 1e-12 && (t2.dot(&y) + 3.0).abs() < 1e-12);
        // Parallel: the balance holds, the prior's difference is split evenly.
        let m = 2.0 * t1 * t1.transpose();
        let y = pseudo_inverse(&m) * (t1 * 4.0 - t1 * (1.0 + 1.0));
        let (a, b) = (1.0 + t1.dot(&y), 1.0 + t1.dot(&y));
        println!("parallel: {a}, {b}");
        assert!((a + b - 4.0).abs() < 1e-12);
    }

    #[test]
    fn sharing_follows_the_last_substep_or_the_normal_impulses() {
        let mut p = [point(1.0, 1.0), point(3.0, 1.0)];
        share(&mut p, 8.0);
        assert_eq!((p[0].tau, p[1].tau), (2.0, 6.0));
        let mut p = [point(1.0, 1.0), point(-1.0, 3.0)];
        share(&mut p, 8.0);
        assert_eq!((p[0].tau, p[1].tau), (2.0, 6.0));
    }
}
