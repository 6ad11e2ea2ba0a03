//! One combination of contact states solved by closed forms on fixed-size matrices, without allocating: the
//! path every right-hand side of a persistent-contact phase takes.
//!
//! Each unknown force `x_j` has a constrained direction `p_j` (the `W_N` or `W_H` whose contact quantity it holds
//! at zero) and a force direction `q_j` (`W_N`, `W_H`, or `W_N - s mu W_H` for the normal force of a contact
//! slipping in direction `s`). The equalities of the states are then
//!
//! ```text
//! P^T M^-1 Q x = -b      (k unknowns, k equations, rank <= 3: the body's degrees of freedom)
//! ```
//!
//! In the kinetic-energy metric, `S = M^-1/2`, `P~ = S P`, `Q~ = S Q`, the matrix is `P~^T Q~`, and:
//! - `k <= 3`: the `k x k` system is solved directly (LU) when its conditioning guarantees that the SVD of
//!   [`super::general`] would find it of full rank (the bound is at [`direct_is_safe`]);
//! - `k > 3` with `P~` and `Q~` of rank 3 (the body held in all three degrees of freedom: a box lying flat and
//!   sticking, the damper sticking on both platforms): the motion comes first, `d~ = -(P~ P~^T)^-1 P~ b` (the
//!   least-squares solution of `P~^T d~ = -b`, exact when the states are consistent), then the minimum-norm
//!   forces `x = Q~^T (Q~ Q~^T)^-1 d~` (the pseudo-inverse solution, as the SVD gives: `null(P~^T Q~) =
//!   null(Q~)` here), and for `k = 4` the one free force combination `v` with `Q~ v = 0`, the generalized cross
//!   product of the columns of `Q~`, along which the forces move to the max-min slack point.
//!
//! Anything else (prescribed normal forces, a non-diagonal mass matrix, degenerate geometry, more than four
//! contacts) is [`ClosedForm::Degenerate`] and left to the SVD.

use nalgebra::{Matrix3, Vector3};

use super::{best_shift, ContactForces, ContactRow, ModeOutcome, Normal, Scale, State, Tangential};

/// Most contacts the closed forms take (two on each of two lines: the damper in its V, a box on a floor).
const MAX_CONTACTS: usize = 4;
const MAX_UNKNOWNS: usize = 2 * MAX_CONTACTS;
/// At most three inequalities per contact (stick: `lambda_N >= 0` and both cone faces).
const MAX_SLACKS: usize = 3 * MAX_CONTACTS;
/// No unknown holds this force.
const NONE: usize = usize::MAX;

/// What the closed forms made of one combination.
pub(super) enum ClosedForm {
    Solved(ModeOutcome),
    /// The equalities have no solution (the SVD would find the same residual).
    Inconsistent,
    /// Not a case the closed forms take: use the SVD.
    Degenerate,
}

/// What one unknown force is: the normal force of a contact (whose tangential force is then its own unknown if
/// it sticks, `slip_c lambda_N` if it slips), or the tangential force of a sticking contact.
#[derive(Clone, Copy, Debug)]
enum Role {
    Normal { contact: usize },
    Tangent { contact: usize },
}

/// The part of one combination that does not change while its states last: which unknown holds which force, and
/// the metric `S = M^-1/2`. Built once per phase of persistent contact ([`super::ModePlan`]); the right-hand
/// sides then only do arithmetic on fixed-size arrays.
#[derive(Clone, Debug)]
pub(super) struct Plan {
    /// Diagonal of `S`.
    s: Vector3<f64>,
    n: usize,
    roles: [Role; MAX_UNKNOWNS],
    k: usize,
    /// Which unknown holds contact i's normal and tangential force; the friction factor of a slip.
    normal_of: [usize; MAX_CONTACTS],
    tangent_of: [usize; MAX_CONTACTS],
    slip_c: [f64; MAX_CONTACTS],
    /// Per contact: its state, `mu`, and whether a slip must not reverse (`s y_H >= 0`: it starts from rest).
    slacks: [(State, f64, bool); MAX_CONTACTS],
    scale: Scale,
}

impl Plan {
    /// The plan of combination `states` of rows like `rows` (only their `mu`, `tangential` and `normal` are
    /// read), or `None` if the closed forms do not take it (more than four contacts, a non-diagonal mass matrix,
    /// a prescribed normal force).
    pub(super) fn new(m_inv: &Matrix3<f64>, rows: &[ContactRow], states: &[State], scale: Scale) -> Option<Plan> {
        let n = rows.len();
        let diagonal = (0..3).all(|r| (0..3).all(|c| r == c || m_inv[(r, c)] == 0.0));
        if n > MAX_CONTACTS || !diagonal || rows.iter().any(|r| r.normal != Normal::Unilateral) {
            return None;
        }
        let mut plan = Plan {
            s: m_inv.diagonal().map(f64::sqrt),
            n,
            roles: [Role::Tangent { contact: 0 }; MAX_UNKNOWNS],
            k: 0,
            normal_of: [NONE; MAX_CONTACTS],
            tangent_of: [NONE; MAX_CONTACTS],
            slip_c: [0.0; MAX_CONTACTS],
            slacks: [(State::Open, 0.0, false); MAX_CONTACTS],
            scale,
        };
        let push = |plan: &mut Plan, role: Role| {
            plan.roles[plan.k] = role;
            plan.k += 1;
            plan.k - 1
        };
        for (i, (row, st)) in rows.iter().zip(states).enumerate() {
            match *st {
                State::Open => {}
                State::Stick => {
                    plan.normal_of[i] = push(&mut plan, Role::Normal { contact: i });
                    plan.tangent_of[i] = push(&mut plan, Role::Tangent { contact: i });
                }
                State::Slip(sd) => {
                    plan.slip_c[i] = -sd * row.mu;
                    plan.normal_of[i] = push(&mut plan, Role::Normal { contact: i });
                }
            }
            let reversal = matches!(*st, State::Slip(sd) if sd != 0.0) && row.tangential == Tangential::Free;
            plan.slacks[i] = (*st, row.mu, reversal);
        }
        Some(plan)
    }

    /// Solves the plan's combination for `rows` (the rows it was planned for, at another instant); per-contact
    /// results go to `out`.
    pub(super) fn solve(&self, rows: &[ContactRow], out: &mut [ContactForces]) -> ClosedForm {
        debug_assert_eq!(rows.len(), self.n);
        // The unknowns and the motion in scaled coordinates, d~ = S^-1 M^-1 Q x.
        let solved = match self.k {
            0 => Ok(([0.0; MAX_UNKNOWNS], Vector3::zeros())),
            1 => self.direct::<1>(rows),
            2 => self.direct::<2>(rows),
            3 => self.direct::<3>(rows),
            _ => self.redundant(rows),
        };
        let (mut x, motion) = match solved {
            Ok(solved) => solved,
            Err(answer) => return answer,
        };
        let delta = motion.component_mul(&self.s);
        if self.k == 4 {
            // The one free force combination v (Q~ v = 0): the forces move along it to the max-min slack point.
            let q: [Vector3<f64>; 4] = std::array::from_fn(|j| self.direction(rows, j).1);
            let v = null_of_four(&q);
            // The motion the free combination causes (zero up to round-off).
            let dv = q.iter().zip(&v).fold(Vector3::zeros(), |m, (qj, vj)| m + qj * *vj).component_mul(&self.s);
            let mut lines = [(0.0, 0.0); MAX_SLACKS];
            let m = self.slack_lines(rows, &x, &v, &dv, &delta, &mut lines);
            let z = best_shift(&lines[..m]);
            for (xj, vj) in x.iter_mut().zip(&v) {
                *xj += z * vj;
            }
        }
        let margin = self.margin(rows, &x, &delta);
        for (i, (row, o)) in rows.iter().zip(out.iter_mut()).enumerate() {
            let (lambda_n, lambda_h) = self.forces(i, &x);
            *o = ContactForces {
                lambda_n,
                lambda_h,
                y_n: row.w_n.dot(&delta) + row.b_n,
                y_h: row.w_h.dot(&delta) + row.b_h,
            };
        }
        ClosedForm::Solved(ModeOutcome { delta, margin, redundant: self.k > 3 })
    }

    /// Unknown `j`'s scaled constrained direction `p~_j`, force direction `q~_j` and the `b` of its equality.
    #[inline(always)]
    fn direction(&self, rows: &[ContactRow], j: usize) -> (Vector3<f64>, Vector3<f64>, f64) {
        match self.roles[j] {
            Role::Normal { contact } => {
                let wn = rows[contact].w_n.component_mul(&self.s);
                // A slip's friction force acts along with its normal force; a stick's is an unknown of its own.
                let qn = if self.tangent_of[contact] == NONE {
                    wn + rows[contact].w_h.component_mul(&self.s) * self.slip_c[contact]
                } else {
                    wn
                };
                (wn, qn, rows[contact].b_n)
            }
            Role::Tangent { contact } => {
                let wh = rows[contact].w_h.component_mul(&self.s);
                (wh, wh, rows[contact].b_h)
            }
        }
    }

    /// `K <= 3` unknowns: the `K x K` system `P~^T Q~ x = -b` solved directly.
    #[inline(always)]
    fn direct<const K: usize>(&self, rows: &[ContactRow]) -> Result<([f64; MAX_UNKNOWNS], Vector3<f64>), ClosedForm> {
        let d: [_; K] = std::array::from_fn(|j| self.direction(rows, j));
        let mut a = Matrix3::identity();
        let mut rhs = Vector3::zeros();
        for r in 0..K {
            rhs[r] = -d[r].2;
            for c in 0..K {
                a[(r, c)] = d[r].0.dot(&d[c].1);
            }
        }
        let sol = direct_solve(&a, &rhs, K).ok_or(ClosedForm::Degenerate)?;
        let residual = (a * sol - rhs).amax();
        if residual > 1e-9 * (1.0 + rhs.amax()) {
            return Err(ClosedForm::Inconsistent);
        }
        let mut x = [0.0; MAX_UNKNOWNS];
        x[..3].copy_from_slice(sol.as_slice());
        Ok((x, d.iter().zip(&x).fold(Vector3::zeros(), |m, (dc, xc)| m + dc.1 * *xc)))
    }

    /// More than three unknowns with `P~` and `Q~` of rank 3: the motion from the least-squares equalities, then
    /// the minimum-norm forces.
    fn redundant(&self, rows: &[ContactRow]) -> Result<([f64; MAX_UNKNOWNS], Vector3<f64>), ClosedForm> {
        let k = self.k;
        let (mut p, mut q, mut b) =
            ([Vector3::zeros(); MAX_UNKNOWNS], [Vector3::zeros(); MAX_UNKNOWNS], [0.0; MAX_UNKNOWNS]);
        for j in 0..k {
            (p[j], q[j], b[j]) = self.direction(rows, j);
        }
        let (p, q, b) = (&p[..k], &q[..k], &b[..k]);
        let gram = |a: &[Vector3<f64>]| a.iter().fold(Matrix3::zeros(), |g, v| g + v * v.transpose());
        let (Some(gp), Some(gq)) = (well_conditioned_cholesky(gram(p)), well_conditioned_cholesky(gram(q))) else {
            return Err(ClosedForm::Degenerate);
        };
        let pb = p.iter().zip(b).fold(Vector3::zeros(), |m, (pj, bj)| m + pj * *bj);
        let motion = -gp.solve(&pb);
        let residual = p.iter().zip(b).map(|(pj, bj)| (pj.dot(&motion) + bj).abs()).fold(0.0, f64::max);
        if residual > 1e-9 * (1.0 + b.iter().fold(0.0_f64, |m, v| m.max(v.abs()))) {
            return Err(ClosedForm::Inconsistent);
        }
        let y = gq.solve(&motion);
        let mut x = [0.0; MAX_UNKNOWNS];
        for (xj, qj) in x.iter_mut().zip(q) {
            *xj = qj.dot(&y);
        }
        Ok((x, motion))
    }

    /// Forces of contact `i` at unknowns `x` (linear: also the change along a free combination).
    #[inline]
    fn forces(&self, i: usize, x: &[f64; MAX_UNKNOWNS]) -> (f64, f64) {
        let ln = if self.normal_of[i] == NONE { 0.0 } else { x[self.normal_of[i]] };
        let lh = if self.tangent_of[i] == NONE { self.slip_c[i] * ln } else { x[self.tangent_of[i]] };
        (ln, lh)
    }

    /// Slacks (in force units) of the states' inequalities at `x` as `(change along v, value)` into `lines`, for
    /// motion `delta`; `dv` is the motion `v` causes. Returns how many.
    fn slack_lines(
        &self,
        rows: &[ContactRow],
        x: &[f64; MAX_UNKNOWNS],
        v: &[f64; MAX_UNKNOWNS],
        dv: &Vector3<f64>,
        delta: &Vector3<f64>,
        lines: &mut [(f64, f64)],
    ) -> usize {
        let mass = self.scale.mass;
        let mut m = 0;
        let mut push = |slope: f64, value: f64| {
            lines[m] = (slope, value);
            m += 1;
        };
        for (i, (row, &(st, mu, reversal))) in rows.iter().zip(&self.slacks).enumerate() {
            let ((ln, lh), (vn, vh)) = (self.forces(i, x), self.forces(i, v));
            match st {
                State::Open => push(mass * row.w_n.dot(dv), mass * (row.w_n.dot(delta) + row.b_n)),
                State::Stick => {
                    push(vn, ln);
                    push(mu * vn - vh, mu * ln - lh);
                    push(mu * vn + vh, mu * ln + lh);
                }
                State::Slip(sd) => {
                    push(vn, ln);
                    if reversal {
                        let sm = sd * mass;
                        push(sm * row.w_h.dot(dv), sm * (row.w_h.dot(delta) + row.b_h));
                    }
                }
            }
        }
        m
    }

    /// The smallest slack of the states' inequalities at `x` and motion `delta` (force units; `inf` if none).
    fn margin(&self, rows: &[ContactRow], x: &[f64; MAX_UNKNOWNS], delta: &Vector3<f64>) -> f64 {
        let mass = self.scale.mass;
        let mut margin = f64::INFINITY;
        for (i, (row, &(st, mu, reversal))) in rows.iter().zip(&self.slacks).enumerate() {
            let (ln, lh) = self.forces(i, x);
            match st {
                State::Open => margin = margin.min(mass * (row.w_n.dot(delta) + row.b_n)),
                State::Stick => margin = margin.min(ln).min(mu * ln - lh).min(mu * ln + lh),
                State::Slip(sd) => {
                    margin = margin.min(ln);
                    if reversal {
                        margin = margin.min(sd * mass * (row.w_h.dot(delta) + row.b_h));
                    }
                }
            }
        }
        margin
    }
}

/// Solves combination `states` of `rows`; per-contact results go to `out`.
#[cfg(test)]
pub(super) fn solve(
    m_inv: &Matrix3<f64>,
    rows: &[ContactRow],
    states: &[State],
    scale: Scale,
    out: &mut [ContactForces],
) -> ClosedForm {
    match Plan::new(m_inv, rows, states, scale) {
        Some(plan) => plan.solve(rows, out),
        None => ClosedForm::Degenerate,
    }
}

/// Solves `a x = rhs` for the `k x k` block of `a` (identity beyond it) by Cramer's rule, if the SVD of
/// [`super::general`] would keep every singular value of the block (`s_min > 1e-10 s_max`), else `None`. With
/// column norms `c_j` (largest `c`), `rho = min c_j / c >= 1e-2` and the Hadamard ratio `h = |det| / prod c_j >=
/// 1e-3`: `s_min >= |det| / s_max^(k-1)` and `s_max <= sqrt(k) c` give `s_min / s_max >= h rho^(k-1) / k^(k/2) >=
/// 1.9e-8` for `k <= 3`.
fn direct_solve(a: &Matrix3<f64>, rhs: &Vector3<f64>, k: usize) -> Option<Vector3<f64>> {
    // Beyond the block `a` is the identity: a column of the block is zero below it, and its determinant and
    // Cramer's rule are those of the block (written out for one and two unknowns, the phases' usual cases).
    // The bounds are compared squared (no square roots on the path of every right-hand side).
    let norms2 = (0..k).map(|j| a.column(j).norm_squared());
    let (lo2, hi2, product2) = norms2.fold((f64::INFINITY, 0.0_f64, 1.0), |(l, h, p), c| (l.min(c), h.max(c), p * c));
    let safe = |det: f64| hi2 > 0.0 && lo2 >= 1e-4 * hi2 && det * det >= 1e-6 * product2;
    match k {
        1 => safe(a[(0, 0)]).then(|| Vector3::new(rhs[0] / a[(0, 0)], 0.0, 0.0)),
        2 => {
            let det = a[(0, 0)] * a[(1, 1)] - a[(1, 0)] * a[(0, 1)];
            safe(det).then(|| {
                let x0 = rhs[0] * a[(1, 1)] - rhs[1] * a[(0, 1)];
                let x1 = a[(0, 0)] * rhs[1] - a[(1, 0)] * rhs[0];
                Vector3::new(x0 / det, x1 / det, 0.0)
            })
        }
        _ => {
            let (c0, c1, c2) = (a.column(0).into_owned(), a.column(1).into_owned(), a.column(2).into_owned());
            let c12 = c1.cross(&c2);
            let det = c0.dot(&c12);
            safe(det).then(|| Vector3::new(rhs.dot(&c12), c0.dot(&rhs.cross(&c2)), c0.dot(&c1.cross(rhs))) / det)
        }
    }
}

/// The Cholesky factor of the Gram matrix `g = A A^T` of a `3 x k` matrix, if `A` has a condition number below
/// 1e3: with pivots `d_i = L_ii^2 >= 1e-2 tr g`, `l_min >= prod d_i / l_max^2 >= 1e-6 l_max`. Two such
/// factors bound the condition of `P~^T Q~` by 1e6, far from the SVD's 1e10 cut.
fn well_conditioned_cholesky(g: Matrix3<f64>) -> Option<nalgebra::Cholesky<f64, nalgebra::U3>> {
    let trace = g.trace();
    let c = g.cholesky()?;
    let l = c.l_dirty();
    (0..3).all(|i| l[(i, i)] * l[(i, i)] >= 1e-2 * trace).then_some(c)
}

/// The unit vector `v` with `Q v = 0` for the four columns `q` of a rank-3 `Q`: `v_j = (-1)^j det(Q without
/// column j)`, the Laplace expansion of a determinant with a repeated row.
fn null_of_four(q: &[Vector3<f64>; 4]) -> [f64; MAX_UNKNOWNS] {
    let det = |a: usize, b: usize, d: usize| q[a].dot(&q[b].cross(&q[d]));
    let v = [det(1, 2, 3), -det(0, 2, 3), det(0, 1, 3), -det(0, 1, 2)];
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut out = [0.0; MAX_UNKNOWNS];
    for (o, x) in out.iter_mut().zip(v) {
        *o = x / norm;
    }
    out
}
