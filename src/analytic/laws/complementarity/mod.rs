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
//! every combination; each combination is a linear system of rank at most 3, solved by closed forms on
//! fixed-size matrices where it is well conditioned ([`closed_form`], no allocation: the path of every
//! right-hand side in persistent contact) and by SVD otherwise ([`general`]), so that redundant contacts (a box
//! lying flat: two corners, three degrees of freedom) are handled: when one force combination is undetermined
//! the forces are chosen inside the cone as far as possible from its faces (max-min slack), which keeps
//! symmetric cases symmetric. Solutions are compared by the motion they give (`M^-1 W lambda`), not by their
//! forces. None means a Painleve-type inconsistency, several with a positive margin an indeterminacy.

mod closed_form;
mod general;

use nalgebra::{Matrix3, Vector3};

/// Most contacts closed at once in persistent contact (fixed-size buffers there; the closed forms take up to four,
/// the SVD the rest).
pub const MAX_CONTACTS: usize = 8;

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

impl Default for ContactRow {
    /// A placeholder row (no direction, frictionless, free), for fixed-size buffers.
    fn default() -> Self {
        ContactRow {
            w_n: Vector3::zeros(),
            w_h: Vector3::zeros(),
            b_n: 0.0,
            b_h: 0.0,
            mu: 0.0,
            tangential: Tangential::Free,
            normal: Normal::Unilateral,
        }
    }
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

impl Solution {
    fn new(states: &[State], forces: &[ContactForces], o: ModeOutcome) -> Solution {
        Solution {
            states: states.to_vec(),
            lambda_n: forces.iter().map(|f| f.lambda_n).collect(),
            lambda_h: forces.iter().map(|f| f.lambda_h).collect(),
            y_n: forces.iter().map(|f| f.y_n).collect(),
            y_h: forces.iter().map(|f| f.y_h).collect(),
            delta: o.delta,
            margin: o.margin,
            redundant: o.redundant,
        }
    }
}

/// Forces and contact quantities of one contact in a solution.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForces {
    pub lambda_n: f64,
    pub lambda_h: f64,
    pub y_n: f64,
    pub y_h: f64,
}

/// What one combination of states gives besides its per-contact forces (see [`Solution`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeOutcome {
    /// `M^-1 W lambda`.
    pub delta: Vector3<f64>,
    /// Smallest slack of the state's inequalities, in force units.
    pub margin: f64,
    /// The forces are not unique.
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
    let mut states = vec![State::Open; rows.len()];
    let combination = |mut code: usize, states: &mut [State]| {
        for (s, o) in states.iter_mut().zip(&options) {
            *s = o[code % o.len()];
            code /= o.len();
        }
    };
    let mut forces = vec![ContactForces::default(); rows.len()];
    // Per distinct motion, the admissible combination with the largest margin (its code and outcome); the
    // solutions are built for these alone.
    let mut found: Vec<(usize, ModeOutcome)> = Vec::new();
    for code in 0..total {
        combination(code, &mut states);
        let Some(sol) = solve_mode(m_inv, rows, &states, scale, &mut forces) else { continue };
        if sol.margin < -tol {
            continue;
        }
        let same = |a: &ModeOutcome| (a.delta - sol.delta).amax() <= 1e-9 * (1.0 + sol.delta.amax());
        match found.iter_mut().find(|(_, f)| same(f)) {
            Some(f) if f.1.margin < sol.margin => *f = (code, sol),
            Some(_) => {}
            None => found.push((code, sol)),
        }
    }
    found.sort_by(|a, b| b.1.margin.total_cmp(&a.1.margin));
    let mut solution = |(code, _): (usize, ModeOutcome)| {
        combination(code, &mut states);
        let sol = solve_mode(m_inv, rows, &states, scale, &mut forces).expect("solved before");
        Solution::new(&states, &forces, sol)
    };
    // Two motions both strictly admissible are an indeterminacy; one at the boundary of its state (margin ~ 0,
    // as at a transition) is the state being left.
    let strict = 1e-6 * scale.force;
    match found.len() {
        0 => Answer::Inconsistent,
        1 => Answer::Unique(solution(found[0])),
        _ if found[1].1.margin > strict => Answer::Indeterminate(found.into_iter().map(solution).collect()),
        _ => Answer::Unique(solution(found[0])),
    }
}

/// Forces, contact quantities and margin for one combination of states, or `None` if its equalities have no
/// solution; without allocating: the per-contact results go to `forces` (one per row). Closed forms
/// where they apply, else the SVD.
pub fn solve_mode(
    m_inv: &Matrix3<f64>,
    rows: &[ContactRow],
    states: &[State],
    scale: Scale,
    forces: &mut [ContactForces],
) -> Option<ModeOutcome> {
    let plan = closed_form::Plan::new(m_inv, rows, states, scale);
    solve_planned(plan.as_ref(), m_inv, rows, states, scale, forces)
}

/// [`solve_mode`] with the closed forms' plan made (`None`: the SVD).
fn solve_planned(
    plan: Option<&closed_form::Plan>,
    m_inv: &Matrix3<f64>,
    rows: &[ContactRow],
    states: &[State],
    scale: Scale,
    forces: &mut [ContactForces],
) -> Option<ModeOutcome> {
    match plan.map(|p| p.solve(rows, forces)) {
        Some(closed_form::ClosedForm::Solved(o)) => Some(o),
        Some(closed_form::ClosedForm::Inconsistent) => None,
        Some(closed_form::ClosedForm::Degenerate) | None => general::solve(m_inv, rows, states, scale, forces),
    }
}

/// One combination of contact states planned once and solved for many rows: the contact problem of a phase of
/// persistent contact, whose states hold between events while its rows change with the motion. What the plan
/// fixes (which unknown holds which force, the kinetic metric, whether the closed forms take it) depends only on
/// the states and on each row's `mu`, `tangential` and `normal`; [`ModePlan::solve`] gives what [`solve_mode`]
/// gives for the same rows.
#[derive(Clone, Debug)]
pub struct ModePlan {
    m_inv: Matrix3<f64>,
    states: [State; MAX_CONTACTS],
    n: usize,
    scale: Scale,
    /// `None`: always the SVD.
    closed_form: Option<closed_form::Plan>,
}

impl ModePlan {
    /// The plan of combination `states` for rows like `rows` (only their `mu`, `tangential` and `normal` are read);
    /// at most [`MAX_CONTACTS`] contacts.
    ///
    /// # Panics
    /// With more than [`MAX_CONTACTS`] rows, or not one state per row.
    pub fn new(m_inv: &Matrix3<f64>, rows: &[ContactRow], states: &[State], scale: Scale) -> ModePlan {
        let n = rows.len();
        assert!(n <= MAX_CONTACTS && states.len() == n, "{n} rows, {} states", states.len());
        let mut fixed = [State::Open; MAX_CONTACTS];
        fixed[..n].copy_from_slice(states);
        let closed_form = closed_form::Plan::new(m_inv, rows, states, scale);
        ModePlan { m_inv: *m_inv, states: fixed, n, scale, closed_form }
    }

    /// Forces and contact quantities (into `forces`, one per row) and margin for `rows`, or `None` if the
    /// equalities of the states have no solution. `rows` must have the `mu`, `tangential` and `normal` the plan
    /// was made for.
    pub fn solve(&self, rows: &[ContactRow], forces: &mut [ContactForces]) -> Option<ModeOutcome> {
        let states = &self.states[..self.n];
        solve_planned(self.closed_form.as_ref(), &self.m_inv, rows, states, self.scale, forces)
    }
}

/// The shift `z` along a free force combination that maximises the smallest slack, for slacks `a z + c` given
/// as lines `(a, c)`: the maximum of a concave piecewise-linear function lies where two of its lines cross (or
/// at `z = 0` if none bounds it).
fn best_shift(lines: &[(f64, f64)]) -> f64 {
    let min_at = |z: f64| lines.iter().map(|(al, be)| al * z + be).fold(f64::INFINITY, f64::min);
    let mut best = (0.0, min_at(0.0));
    for (i, &(a1, b1)) in lines.iter().enumerate() {
        for &(a2, b2) in &lines[i + 1..] {
            if (a1 - a2).abs() > 1e-300 {
                let z = (b2 - b1) / (a1 - a2);
                // `min_at(z)` is at most this line's value there (the same expression): no better point.
                if a1 * z + b1 <= best.1 {
                    continue;
                }
                let m = min_at(z);
                if m > best.1 + 1e-15 * m.abs().max(1.0) {
                    best = (z, m);
                }
            }
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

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

    /// xorshift64: a deterministic stream of numbers in [0, 1).
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }

        fn range(&mut self, a: f64, b: f64) -> f64 {
            a + (b - a) * self.next()
        }
    }

    /// A random problem: 1-4 contacts on lines at random angles (sometimes two on one line, as a box's corners),
    /// random lever arms, masses and friction, random states; half of them with `b` made consistent with a
    /// random motion so that redundant combinations (more than three equalities) have solutions.
    fn random_problem(rng: &mut Rng) -> (Matrix3<f64>, Vec<ContactRow>, Vec<State>, Scale) {
        let m = rng.range(0.1, 10.0);
        let inertia = m * rng.range(0.01, 2.0);
        let m_inv = Matrix3::from_diagonal(&Vector3::new(1.0 / m, 1.0 / m, 1.0 / inertia));
        let n = 1 + (rng.next() * 4.0) as usize;
        let consistent = rng.next() < 0.5;
        let motion = Vector3::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
        let mut angle = rng.range(0.0, std::f64::consts::TAU);
        let mut rows = Vec::new();
        let mut states = Vec::new();
        for _ in 0..n {
            if rng.next() < 0.6 {
                angle = rng.range(0.0, std::f64::consts::TAU);
            }
            let (normal, tangent) = (Vector2::new(angle.cos(), angle.sin()), Vector2::new(-angle.sin(), angle.cos()));
            let r = Vector2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            let (w_n, w_h) = (
                Vector3::new(normal.x, normal.y, r.perp(&normal)),
                Vector3::new(tangent.x, tangent.y, r.perp(&tangent)),
            );
            let mu = if rng.next() < 0.2 { 0.0 } else { rng.range(0.05, 1.5) };
            let tangential = match rng.next() {
                v if v < 0.25 => Tangential::Sliding(1.0),
                v if v < 0.5 => Tangential::Sliding(-1.0),
                _ => Tangential::Free,
            };
            let (b_n, b_h) = if consistent {
                (-w_n.dot(&motion), -w_h.dot(&motion))
            } else {
                (rng.range(-20.0, 20.0), rng.range(-20.0, 20.0))
            };
            let row = ContactRow { w_n, w_h, b_n, b_h, mu, tangential, normal: Normal::Unilateral };
            let options = choices(&row);
            states.push(options[(rng.next() * options.len() as f64) as usize]);
            rows.push(row);
        }
        (m_inv, rows, states, Scale { force: m * 9.81, mass: m })
    }

    #[test]
    fn the_closed_forms_agree_with_the_svd() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let (mut solved, mut redundant, mut inconsistent, mut degenerate, mut ties, mut svd_missed) =
            (0, 0, 0, 0, 0, 0);
        let (mut worst_motion, mut worst_force, mut worst_margin) = (0.0_f64, 0.0_f64, 0.0_f64);
        let cases = 20_000;
        for case in 0..cases {
            let (m_inv, rows, states, scale) = random_problem(&mut rng);
            let (mut fast, mut svd) =
                (vec![ContactForces::default(); rows.len()], vec![ContactForces::default(); rows.len()]);
            let reference = general::solve(&m_inv, &rows, &states, scale, &mut svd);
            match closed_form::solve(&m_inv, &rows, &states, scale, &mut fast) {
                closed_form::ClosedForm::Degenerate => degenerate += 1,
                closed_form::ClosedForm::Inconsistent => {
                    inconsistent += 1;
                    assert!(reference.is_none(), "case {case}: the SVD solves {states:?}: {reference:?}");
                }
                closed_form::ClosedForm::Solved(o) => {
                    let Some(r) = reference else {
                        // The SVD path rejects a few solvable combinations (its least-squares solution misses the
                        // residual test): the closed form's equalities must hold then.
                        let size = rows.iter().map(|r| r.b_n.abs().max(r.b_h.abs())).fold(1.0, f64::max);
                        let worst = fast
                            .iter()
                            .zip(&states)
                            .map(|(f, st)| match st {
                                State::Open => 0.0,
                                State::Stick => f.y_n.abs().max(f.y_h.abs()),
                                State::Slip(_) => f.y_n.abs(),
                            })
                            .fold(0.0, f64::max);
                        assert!(worst <= 1e-9 * size, "case {case} {states:?}: equalities off by {worst:.2e}");
                        svd_missed += 1;
                        continue;
                    };
                    solved += 1;
                    redundant += usize::from(o.redundant);
                    assert_eq!(o.redundant, r.redundant, "case {case}");
                    let size = svd.iter().map(|f| f.lambda_n.abs().max(f.lambda_h.abs())).fold(scale.force, f64::max);
                    let dm = (o.delta - r.delta).amax() / (1.0 + r.delta.amax());
                    let df = fast
                        .iter()
                        .zip(&svd)
                        .map(|(a, b)| (a.lambda_n - b.lambda_n).abs().max((a.lambda_h - b.lambda_h).abs()))
                        .fold(0.0, f64::max)
                        / size;
                    let dg = if r.margin.is_finite() { (o.margin - r.margin).abs() / size } else { 0.0 };
                    assert!(o.margin.is_finite() == r.margin.is_finite(), "case {case}");
                    worst_motion = worst_motion.max(dm);
                    worst_margin = worst_margin.max(dg);
                    assert!(
                        dm < 1e-9 && dg < 1e-9,
                        "case {case} {states:?}: motion {dm:.2e}, margin {dg:.2e}\n{o:?}\n{r:?}"
                    );
                    // Redundant forces are unique unless the max-min slack is flat along the free combination (a
                    // binding slack that does not change along it): then any point of the flat top is as good,
                    // and round-off picks one. Same motion and margin there; count them.
                    if df > 1e-9 {
                        assert!(o.redundant, "case {case} {states:?}: forces {df:.2e}\n{fast:?}\n{svd:?}");
                        ties += 1;
                    } else {
                        worst_force = worst_force.max(df);
                    }
                }
            }
        }
        println!(
            "{cases} cases: {solved} solved by closed forms ({redundant} redundant, {ties} with a flat max-min), \
             {inconsistent} inconsistent, {degenerate} left to the SVD, {svd_missed} solved where the SVD finds \
             none; worst differences (relative): motion \
             {worst_motion:.2e}, forces {worst_force:.2e} (unique ones), margin {worst_margin:.2e}"
        );
        assert!(
            solved > cases / 3
                && redundant > cases / 50
                && degenerate < cases / 10
                && ties < redundant / 5
                && svd_missed < cases / 100
        );
    }

    #[test]
    fn the_box_lying_flat_takes_the_closed_forms_in_every_state() {
        // Both corners stick (4 unknowns, rank 3: the redundant case), slip, or one opens.
        let (m_inv, rows) = box_rows(0.5, [-9.81, 0.0, -9.81, 0.0], Tangential::Free);
        let options = choices(&rows[0]);
        for a in &options {
            for b in &options {
                let mut out = [ContactForces::default(); 2];
                let r = closed_form::solve(&m_inv, &rows, &[*a, *b], Scale { force: 9.81, mass: 1.0 }, &mut out);
                assert!(!matches!(r, closed_form::ClosedForm::Degenerate), "{a:?} {b:?}");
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
