//! One combination of contact states solved by SVD, for any problem: prescribed normal forces, degenerate
//! geometry, any number of contacts. The closed forms of [`super::closed_form`] take the well-conditioned cases
//! and agree with this to round-off (tested there).
//!
//! Unknowns `x`, forces `lambda = L x + l0`, contact quantities `y = G lambda + b` with `G = W^T M^-1 W`; the
//! equalities of the states are solved in the least-squares, minimum-norm sense (singular values below
//! `1e-10 s_max` are dropped), and when exactly one force combination is free the forces are moved along it to
//! the max-min slack point ([`super::best_shift`]).

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::{best_shift, ContactForces, ContactRow, ModeOutcome, Normal, Scale, State, Tangential};

/// Forces, contact quantities (into `out`, one per row) and margin of the combination `states`, or `None` if
/// its equalities have no solution.
pub(super) fn solve(
    m_inv: &Matrix3<f64>,
    rows: &[ContactRow],
    states: &[State],
    scale: Scale,
    out: &mut [ContactForces],
) -> Option<ModeOutcome> {
    let n = rows.len();
    // Unknowns x; forces lambda = L x + l0 (rows 2i: normal, 2i+1: tangential of contact i).
    let mut k = 0;
    let mut cols: Vec<(usize, f64, usize)> = Vec::new(); // (force index, coefficient, unknown)
    let mut l0 = DVector::zeros(2 * n);
    for (i, (row, st)) in rows.iter().zip(states).enumerate() {
        let normal_unknown = match (st, row.normal) {
            (State::Open, _) => None,
            (_, Normal::Fixed(v)) => {
                l0[2 * i] = v;
                None
            }
            (_, Normal::Unilateral) => {
                k += 1;
                Some(k - 1)
            }
        };
        match *st {
            State::Open => {}
            State::Stick => {
                cols.push((2 * i + 1, 1.0, k));
                k += 1;
            }
            State::Slip(s) => {
                let c = -s * row.mu;
                match normal_unknown {
                    Some(u) => cols.push((2 * i + 1, c, u)),
                    None => l0[2 * i + 1] = c * l0[2 * i],
                }
            }
        }
        if let Some(u) = normal_unknown {
            cols.push((2 * i, 1.0, u));
        }
    }
    let mut l = DMatrix::zeros(2 * n, k);
    for &(f, c, u) in &cols {
        l[(f, u)] += c;
    }
    let w = DMatrix::from_fn(3, 2 * n, |r, c| if c % 2 == 0 { rows[c / 2].w_n[r] } else { rows[c / 2].w_h[r] });
    let b = DVector::from_fn(2 * n, |c, _| if c % 2 == 0 { rows[c / 2].b_n } else { rows[c / 2].b_h });
    let minv = DMatrix::from_fn(3, 3, |r, c| m_inv[(r, c)]);
    let g = w.transpose() * &minv * &w;
    // y = Y x + y0.
    let ym = &g * &l;
    let y0 = &g * &l0 + &b;
    // Equalities: y_N = 0 for closed contacts with an unknown normal force, y_H = 0 for sticking ones.
    let mut eq: Vec<usize> = Vec::new();
    for (i, (row, st)) in rows.iter().zip(states).enumerate() {
        if *st != State::Open && row.normal == Normal::Unilateral {
            eq.push(2 * i);
        }
        if *st == State::Stick {
            eq.push(2 * i + 1);
        }
    }
    let (x, null) = if k == 0 {
        (DVector::zeros(0), DMatrix::zeros(0, 0))
    } else {
        let a = DMatrix::from_fn(eq.len(), k, |r, c| ym[(eq[r], c)]);
        let rhs = DVector::from_fn(eq.len(), |r, _| -y0[eq[r]]);
        let svd = a.clone().svd(true, true);
        let smax = svd.singular_values.amax();
        let eps = 1e-10 * smax.max(f64::MIN_POSITIVE);
        let x = svd.solve(&rhs, eps).ok()?;
        let residual = (&a * &x - &rhs).amax();
        if residual > 1e-9 * (1.0 + rhs.amax()) {
            return None;
        }
        let v_t = svd.v_t.as_ref()?;
        let rank = svd.singular_values.iter().filter(|&&s| s > eps).count();
        // Rows of V^T past the rank span the null space (nalgebra's thin SVD has min(eq, k) rows: complete it).
        let null = if v_t.nrows() < k { complete_null_space(&a, eps) } else { v_t.rows(rank, k - rank).transpose() };
        (x, null)
    };
    // Inequalities as slack(x) = a . x + c >= 0, in force units.
    let mut ineq: Vec<(DVector<f64>, f64)> = Vec::new();
    let force_row = |idx: usize| (l.row(idx).transpose(), l0[idx]);
    let y_row = |idx: usize, s: f64| ((ym.row(idx).transpose()) * (s * scale.mass), y0[idx] * s * scale.mass);
    for (i, (row, st)) in rows.iter().zip(states).enumerate() {
        match *st {
            State::Open => ineq.push(y_row(2 * i, 1.0)),
            State::Stick => {
                let (ln, cn) = force_row(2 * i);
                let (lh, ch) = force_row(2 * i + 1);
                if row.normal == Normal::Unilateral {
                    ineq.push((ln.clone(), cn));
                }
                ineq.push((&ln * row.mu - &lh, row.mu * cn - ch));
                ineq.push((&ln * row.mu + &lh, row.mu * cn + ch));
            }
            State::Slip(s) => {
                if row.normal == Normal::Unilateral {
                    ineq.push(force_row(2 * i));
                }
                if row.tangential == Tangential::Free && s != 0.0 {
                    ineq.push(y_row(2 * i + 1, s));
                }
            }
        }
    }
    let slack_at = |x: &DVector<f64>| ineq.iter().map(|(a, c)| a.dot(x) + c).fold(f64::INFINITY, f64::min);
    let redundant = null.ncols() > 0;
    let x = if null.ncols() == 1 {
        let v = null.column(0).into_owned();
        let lines: Vec<(f64, f64)> = ineq.iter().map(|(a, c)| (a.dot(&v), a.dot(&x) + c)).collect();
        &x + v * best_shift(&lines)
    } else {
        x // no freedom, or more than one: the minimum-norm forces
    };
    let margin = if ineq.is_empty() { f64::INFINITY } else { slack_at(&x) };
    let lambda = &l * &x + &l0;
    let y = &ym * &x + &y0;
    let delta3 = &minv * (&w * &lambda);
    for (i, o) in out.iter_mut().enumerate().take(n) {
        *o = ContactForces { lambda_n: lambda[2 * i], lambda_h: lambda[2 * i + 1], y_n: y[2 * i], y_h: y[2 * i + 1] };
    }
    Some(ModeOutcome { delta: Vector3::new(delta3[0], delta3[1], delta3[2]), margin, redundant })
}

/// Null space of `a` (columns), from the SVD of `a^T a` (square, so every right singular vector is there).
fn complete_null_space(a: &DMatrix<f64>, eps: f64) -> DMatrix<f64> {
    let ata = a.transpose() * a;
    let svd = ata.svd(false, true);
    let v_t = svd.v_t.expect("requested");
    let idx: Vec<usize> = (0..v_t.nrows()).filter(|&r| svd.singular_values[r] <= eps * eps.max(1.0)).collect();
    DMatrix::from_fn(a.ncols(), idx.len(), |r, c| v_t[(idx[c], r)])
}
