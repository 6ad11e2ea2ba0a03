//! Unilateral contacts with Coulomb friction as a small complementarity problem, solved exactly by trying
//! every combination of contact states (Pfeiffer and Glocker 1996, "Multibody Dynamics with Unilateral
//! Contacts", ch. 6-7: the same structure serves the acceleration level of eq. (7) and the impulse level).
//!
//! For closed contacts `i` with force directions `W_N,i`, `W_H,i` (eq. (10)) and forces `lambda = (lambda_N,
//! lambda_H)`, the contact quantities are affine in the forces:
//!
//! ```text
//! y = W^T M^-1 W lambda + b      (y_N, y_H per contact; accelerations, or velocities for impulses)
//! ```
//!
//! Each contact takes one state, with its equalities and inequalities:
//!
//! | state      | forces                           | holds                          | must hold                    |
//! |------------|----------------------------------|--------------------------------|------------------------------|
//! | open       | `lambda = 0`                     |                                | `y_N >= 0`                   |
//! | stick      | unknown                          | `y_N = 0`, `y_H = 0`           | `lambda_N >= 0`, `|lambda_H| <= mu lambda_N` |
//! | slip `s`   | `lambda_H = -s mu lambda_N`      | `y_N = 0`                      | `lambda_N >= 0`; `s y_H >= 0` unless already sliding |
//!
//! A contact already sliding (`gH' != 0` at the acceleration level) can only be open or slip in its direction;
//! a contact with a prescribed normal force (Poisson's expansion phase) cannot open. The problem is solved for
//! every combination; each combination is a linear system, solved by SVD so that redundant contacts (a box
//! lying flat: two corners, three degrees of freedom) are handled: when one force combination is undetermined
//! the forces are chosen inside the cone as far as possible from its faces (max-min slack), which keeps
//! symmetric cases symmetric. Solutions are compared by the motion they give (`M^-1 W lambda`), not by their
//! forces. None means a Painleve-type inconsistency, several with a positive margin an indeterminacy.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// What one contact can do tangentially in this problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tangential {
    /// No slip now: stick, or start slipping either way (`s y_H >= 0`).
    Free,
    /// Sliding now in direction `s` (+1 or -1): the friction force opposes it.
    Sliding(f64),
}

/// The normal force of one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Normal {
    /// Unknown, `>= 0`; the contact may open.
    Unilateral,
    /// Prescribed (Poisson's expansion impulse `e Lambda_NC`); the contact cannot open.
    Fixed(f64),
}

/// One closed contact of the problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactRow {
    pub w_n: Vector3<f64>,
    pub w_h: Vector3<f64>,
    /// `b_N`, `b_H`: the contact quantities with no contact force.
    pub b_n: f64,
    pub b_h: f64,
    pub mu: f64,
    pub tangential: Tangential,
    pub normal: Normal,
}

/// The state a solution gives one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum State {
    Open,
    Stick,
    /// Slipping in direction `s` (also used for frictionless closed contacts, with `mu = 0`).
    Slip(f64),
}

/// One solution of the problem.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    pub states: Vec<State>,
    pub lambda_n: Vec<f64>,
    pub lambda_h: Vec<f64>,
    /// `y_N`, `y_H` at the solution.
    pub y_n: Vec<f64>,
    pub y_h: Vec<f64>,
    /// `M^-1 W lambda`: the change of generalized acceleration (or velocity) the forces cause.
    pub delta: Vector3<f64>,
    /// Smallest slack of the state's inequalities, in force units (negative: not admissible).
    pub margin: f64,
    /// The forces are not unique (redundant contacts); the margin-maximising choice was taken.
    pub redundant: bool,
}

/// The answer of [`solve`].
#[derive(Clone, Debug, PartialEq)]
pub enum Answer {
    /// One motion (possibly from several force distributions).
    Unique(Solution),
    /// No admissible combination: a Painleve-type inconsistency.
    Inconsistent,
    /// Several admissible combinations give different motions.
    Indeterminate(Vec<Solution>),
}

/// Scales of the problem, to compare slacks of forces and of contact quantities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    /// A typical force (or impulse) magnitude.
    pub force: f64,
    /// Converts a slack in `y` to force units (an effective mass).
    pub mass: f64,
}

/// The choices each contact has.
fn choices(row: &ContactRow) -> Vec<State> {
    let mut c = Vec::with_capacity(4);
    if row.normal == Normal::Unilateral {
        c.push(State::Open);
    }
    match row.tangential {
        Tangential::Sliding(s) => c.push(State::Slip(s)),
        Tangential::Free if row.mu == 0.0 => c.push(State::Slip(0.0)),
        Tangential::Free => c.extend([State::Stick, State::Slip(1.0), State::Slip(-1.0)]),
    }
    c
}

/// Solves every combination and classifies the admissible ones.
pub fn solve(m_inv: &Matrix3<f64>, rows: &[ContactRow], scale: Scale) -> Answer {
    let options: Vec<Vec<State>> = rows.iter().map(choices).collect();
    let total: usize = options.iter().map(Vec::len).product();
    let tol = 1e-9 * scale.force;
    let mut found: Vec<Solution> = Vec::new();
    for mut code in 0..total {
        let states: Vec<State> = options
            .iter()
            .map(|o| {
                let s = o[code % o.len()];
                code /= o.len();
                s
            })
            .collect();
        let Some(sol) = solve_states(m_inv, rows, &states, scale) else { continue };
        if sol.margin < -tol {
            continue;
        }
        let same = |a: &Solution| (a.delta - sol.delta).amax() <= 1e-9 * (1.0 + sol.delta.amax());
        match found.iter_mut().find(|f| same(f)) {
            Some(f) if f.margin < sol.margin => *f = sol,
            Some(_) => {}
            None => found.push(sol),
        }
    }
    found.sort_by(|a, b| b.margin.total_cmp(&a.margin));
    // Two motions both strictly admissible are an indeterminacy; one at the boundary of its state (margin ~ 0,
    // as at a transition) is the state being left.
    let strict = 1e-6 * scale.force;
    match found.len() {
        0 => Answer::Inconsistent,
        1 => Answer::Unique(found.remove(0)),
        _ if found[1].margin > strict => Answer::Indeterminate(found),
        _ => Answer::Unique(found.remove(0)),
    }
}

/// Forces, contact quantities and margin for one combination of states, or `None` if its equalities have no
/// solution.
pub fn solve_states(m_inv: &Matrix3<f64>, rows: &[ContactRow], states: &[State], scale: Scale) -> Option<Solution> {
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
        best_along(&x, &null.column(0).into_owned(), &ineq)
    } else {
        x // no freedom, or more than one: the minimum-norm forces
    };
    let margin = if ineq.is_empty() { f64::INFINITY } else { slack_at(&x) };
    let lambda = &l * &x + &l0;
    let y = &ym * &x + &y0;
    let delta3 = &minv * (&w * &lambda);
    Some(Solution {
        states: states.to_vec(),
        lambda_n: (0..n).map(|i| lambda[2 * i]).collect(),
        lambda_h: (0..n).map(|i| lambda[2 * i + 1]).collect(),
        y_n: (0..n).map(|i| y[2 * i]).collect(),
        y_h: (0..n).map(|i| y[2 * i + 1]).collect(),
        delta: Vector3::new(delta3[0], delta3[1], delta3[2]),
        margin,
        redundant,
    })
}

/// Null space of `a` (columns), from the SVD of `a^T a` (square, so every right singular vector is there).
fn complete_null_space(a: &DMatrix<f64>, eps: f64) -> DMatrix<f64> {
    let ata = a.transpose() * a;
    let svd = ata.svd(false, true);
    let v_t = svd.v_t.expect("requested");
    let idx: Vec<usize> = (0..v_t.nrows()).filter(|&r| svd.singular_values[r] <= eps * eps.max(1.0)).collect();
    DMatrix::from_fn(a.ncols(), idx.len(), |r, c| v_t[(idx[c], r)])
}

/// `x0 + z v` maximising the smallest slack over `z`: the maximum of a concave piecewise-linear function lies
/// where two of its lines cross (or at `z = 0` if none bounds it).
fn best_along(x0: &DVector<f64>, v: &DVector<f64>, ineq: &[(DVector<f64>, f64)]) -> DVector<f64> {
    let lines: Vec<(f64, f64)> = ineq.iter().map(|(a, c)| (a.dot(v), a.dot(x0) + c)).collect();
    let min_at = |z: f64| lines.iter().map(|(al, be)| al * z + be).fold(f64::INFINITY, f64::min);
    let mut best = (0.0, min_at(0.0));
    for (i, &(a1, b1)) in lines.iter().enumerate() {
        for &(a2, b2) in &lines[i + 1..] {
            if (a1 - a2).abs() > 1e-300 {
                let z = (b2 - b1) / (a1 - a2);
                let m = min_at(z);
                if m > best.1 + 1e-15 * m.abs().max(1.0) {
                    best = (z, m);
                }
            }
        }
    }
    x0 + v * best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn box_rows(mu: f64, b: [f64; 4], tangential: Tangential) -> (Matrix3<f64>, Vec<ContactRow>) {
        // A 2 x 1 box (m = 1, I = 5/12) lying flat on y = 0: corners at lever (-1, -0.5), (1, -0.5).
        let m_inv = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 12.0 / 5.0));
        let row = |rx: f64, bn: f64, bh: f64| ContactRow {
            w_n: Vector3::new(0.0, 1.0, rx),
            w_h: Vector3::new(1.0, 0.0, 0.5),
            b_n: bn,
            b_h: bh,
            mu,
            tangential,
            normal: Normal::Unilateral,
        };
        (m_inv, vec![row(-1.0, b[0], b[1]), row(1.0, b[2], b[3])])
    }

    #[test]
    fn a_box_resting_flat_shares_its_weight() {
        let (m_inv, rows) = box_rows(0.5, [-9.81, 0.0, -9.81, 0.0], Tangential::Free);
        let Answer::Unique(s) = solve(&m_inv, &rows, Scale { force: 9.81, mass: 1.0 }) else { panic!() };
        println!("{s:?}");
        assert_eq!(s.states, [State::Stick, State::Stick]);
        assert!((s.lambda_n[0] - 4.905).abs() < 1e-12 && (s.lambda_n[1] - 4.905).abs() < 1e-12);
        assert!(s.lambda_h[0].abs() < 1e-12 && s.lambda_h[1].abs() < 1e-12);
        assert!(s.delta.amax() > 0.0 && (s.delta.y - 9.81).abs() < 1e-12);
    }

    #[test]
    fn a_sliding_box_decelerates_at_mu_g() {
        let (m_inv, rows) = box_rows(0.3, [-9.81, 0.0, -9.81, 0.0], Tangential::Sliding(1.0));
        let Answer::Unique(s) = solve(&m_inv, &rows, Scale { force: 9.81, mass: 1.0 }) else { panic!() };
        println!("{s:?}");
        assert!((s.delta.x + 0.3 * 9.81).abs() < 1e-12, "a_x = {}", s.delta.x);
        assert!(s.delta.z.abs() < 1e-12);
        // The front corner carries more: friction at the bottom face tips the box forward.
        assert!(s.lambda_n[1] > s.lambda_n[0]);
    }

    #[test]
    fn a_pushed_box_sticks_below_the_friction_limit_and_slips_above() {
        // A tangential pull f shifts b_H by f/m; it sticks for f <= mu m g.
        for (f, sticks) in [(2.0, true), (8.0, false)] {
            let (m_inv, rows) = box_rows(0.5, [-9.81, f, -9.81, f], Tangential::Free);
            let Answer::Unique(s) = solve(&m_inv, &rows, Scale { force: 9.81, mass: 1.0 }) else { panic!() };
            println!("f = {f}: {:?} redundant {} margin {:.3e}", s.states, s.redundant, s.margin);
            assert_eq!(s.states[0] == State::Stick, sticks);
            if sticks {
                assert!((s.lambda_h[0] + s.lambda_h[1] + f).abs() < 1e-12);
            } else {
                assert!((s.delta.x + 0.5 * 9.81).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn painleve_rod_has_no_or_two_solutions() {
        // A rod leaning at 30 deg sliding towards its foot with mu large: A - s mu B < 0.
        let (len, th): (f64, f64) = (1.0, 30f64.to_radians());
        let m_inv = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 12.0 / (len * len)));
        let r = nalgebra::Vector2::new(-0.5 * len * th.cos(), -0.5 * len * th.sin());
        let w_n = Vector3::new(0.0, 1.0, r.x);
        let w_h = Vector3::new(1.0, 0.0, -r.y);
        let a = w_n.dot(&(m_inv * w_n));
        let bb = w_n.dot(&(m_inv * w_h));
        for (s, bn) in [(1.0, -9.81), (1.0, 9.81)] {
            let mu = 2.0 * a / bb.abs();
            let rows = [ContactRow {
                w_n,
                w_h,
                b_n: bn,
                b_h: 0.0,
                mu,
                tangential: Tangential::Sliding(s * bb.signum()),
                normal: Normal::Unilateral,
            }];
            let ans = solve(&m_inv, &rows, Scale { force: 9.81, mass: 1.0 });
            println!("A = {a:.4}, B = {bb:.4}, mu = {mu:.3}, b_N = {bn}: {ans:?}");
            match bn < 0.0 {
                true => assert_eq!(ans, Answer::Inconsistent),
                false => assert!(matches!(ans, Answer::Indeterminate(ref v) if v.len() == 2)),
            }
        }
    }
}
