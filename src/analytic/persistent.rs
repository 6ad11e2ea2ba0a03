//! Persistent contact: the body stays on one or more lines and moves under gravity and contact forces
//! (the paper's eq. (7) with the index sets `I_N` of persistent and `I_H` of sticking contacts).
//!
//! Between events the state of every closed contact is fixed (stick, or slip in a known direction) and the
//! contact forces follow from the acceleration-level problem of [`complementarity`]: for contact `i` with lever
//! arm `r` from the centre of mass, radius of curvature `rho` of the body's contour there (0 at a vertex) and
//! line acceleration `z''`,
//!
//! ```text
//! gN'' = W_N^T q'' - omega^2 (n . r + rho) - n . z''      (support-function identity h'' + h = rho)
//! gH'' = W_H^T q'' - omega^2 (t . r) - t . z''            (acceleration of the material point)
//! q''  = M^-1 (f + W_N lambda_N + W_H lambda_H)
//! ```
//!
//! The motion is integrated by Dormand-Prince 5(4) ([`ode`]) with the friction work of each obstacle as extra
//! states. The events that end a phase are roots of functions of the dense output, bracketed to
//! [`events::TIME_TOL`]: the state's margin reaching zero (a contact opens: `lambda_N -> 0`; sticking ends:
//! `|lambda_H| -> mu lambda_N`), a slip velocity reaching zero, and a feature not in contact reaching a line.
//! At every event the states are chosen anew over all combinations; no admissible one, or two different
//! motions, is a Painleve-type case and ends the run with a report.

use std::cell::Cell;

use nalgebra::{DMatrix, DVector, Matrix3, Rotation2, SVector, Vector3};

use super::events::{GAP_TOL, TIME_TOL};
use super::laws::complementarity::{
    self, Answer, ContactForces, ContactRow, Normal, Scale, State, Tangential, MAX_CONTACTS,
};
use super::ode::{self, DenseStep};
use crate::geometry::proximity::{feature_gap_at, feature_gap_on, frame_on};
use crate::geometry::{ContactFrame, LineAt, Shape};
use crate::model::BodyState;
use crate::model::Feature;
use crate::scene::Scene;
use crate::trace::ContactMode;

/// A slip speed below this is no slip when states are chosen (m/s).
pub const SLIP_TOL: f64 = 1e-9;
/// A pair within this distance of a line, not separating faster than the scene's `zeno_speed`, touches (m).
pub const TOUCH_GAP: f64 = 1e-9;

/// Length of the integrated state: `(x, y, phi, vx, vy, omega)`, then the friction work on each obstacle in
/// contact in the phase (at most one per contact).
const DIM: usize = 6 + MAX_CONTACTS;
type StateVector = SVector<f64, DIM>;

/// A closed contact: feature `feature` of the body on obstacle `line`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Closed {
    pub line: usize,
    pub feature: Feature,
}

/// A stretch of persistent contact, as dense-output steps of the body's state.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    pub start: f64,
    pub end: f64,
    pub steps: Vec<DenseStep<6>>,
}

impl Segment {
    /// Body state at `t` in `[start, end]`.
    pub fn state_at(&self, t: f64) -> BodyState {
        let k = self.steps.partition_point(|s| s.t1() < t).min(self.steps.len() - 1);
        from_vector(&self.steps[k].at(t))
    }
}

/// The body state of the first six components of a state vector.
fn from_vector<const N: usize>(v: &SVector<f64, N>) -> BodyState {
    BodyState {
        position: nalgebra::Point2::new(v[0], v[1]),
        angle: v[2],
        velocity: nalgebra::Vector2::new(v[3], v[4]),
        omega: v[5],
    }
}

/// Radius of curvature of the contour at body point `s` of feature `f`.
fn curvature_radius(shape: &Shape, f: Feature, s: &nalgebra::Point2<f64>) -> f64 {
    match (shape, f) {
        (Shape::Parabola(arc), Feature::Arc) => arc.radius_of_curvature(s.x),
        (Shape::Circle { radius }, Feature::Rim) => *radius,
        _ => 0.0,
    }
}

/// One closed contact at one instant: its frame, its row of the complementarity problem, and its velocities.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics {
    pub frame: ContactFrame,
    pub row: ContactRow,
    /// `(gN', gH')` relative to the line.
    pub velocity: nalgebra::Vector2<f64>,
}

/// The kinematics of contact `c` at `(t, s)`, or `None` where its feature no longer faces the line.
pub fn kinematics(scene: &Scene, t: f64, s: &BodyState, c: Closed, tangential: Tangential) -> Option<Kinematics> {
    kinematics_on(scene, s, &s.rotation(), &scene.obstacles[c.line].at_time(t), c.feature, tangential)
}

/// [`kinematics`] of feature `feature` on the line at its instant `line`, with the body's rotation `rot`.
fn kinematics_on(
    scene: &Scene,
    s: &BodyState,
    rot: &Rotation2<f64>,
    line: &LineAt,
    feature: Feature,
    tangential: Tangential,
) -> Option<Kinematics> {
    let (normal, tangent) = (line.line.normal, line.line.tangent);
    let p = scene.body.shape.feature_point(feature, rot.inverse() * (-normal))?;
    let frame = frame_on(s, rot, line, &p);
    let rho = curvature_radius(&scene.body.shape, feature, &p);
    let free = Vector3::new(scene.gravity.x, scene.gravity.y, 0.0);
    let (w_n, w_h) = (frame.w_n(), frame.w_h());
    let z2 = line.acceleration;
    let w2 = s.omega * s.omega;
    let r = frame.lever;
    let row = ContactRow {
        w_n,
        w_h,
        b_n: w_n.dot(&free) - w2 * (normal.dot(&r) + rho) - normal.dot(&z2),
        b_h: w_h.dot(&free) - w2 * tangent.dot(&r) - tangent.dot(&z2),
        mu: scene.contact.mu,
        tangential,
        normal: Normal::Unilateral,
    };
    Some(Kinematics { frame, row, velocity: frame.relative_velocity(&s.qdot()) })
}

/// Force and slack scales of the scene for the complementarity problems.
pub fn scale(scene: &Scene) -> Scale {
    let g = scene.gravity.norm().max(1e-3);
    Scale { force: scene.body.mass * g, mass: scene.body.mass }
}

/// The tangential constraint a state imposes while it lasts.
fn tangential_of(state: State) -> Tangential {
    match state {
        State::Slip(s) if s != 0.0 => Tangential::Sliding(s),
        _ => Tangential::Free,
    }
}

/// The contact mode of obstacle `line` given its closed contacts' states: stick only if all stick.
pub fn obstacle_mode(states: &[(Closed, State)], line: usize) -> Option<ContactMode> {
    let mine: Vec<State> = states.iter().filter(|(c, _)| c.line == line).map(|(_, s)| *s).collect();
    if mine.is_empty() || mine.iter().all(|s| *s == State::Open) {
        return None;
    }
    let slip = mine.iter().find_map(|s| match s {
        State::Slip(d) => Some(*d),
        _ => None,
    });
    Some(match slip {
        Some(d) if d > 0.0 => ContactMode::SlipPositive,
        Some(d) if d < 0.0 => ContactMode::SlipNegative,
        // Sticking, or frictionless (`Slip(0)`: no friction state to report).
        _ => ContactMode::Stick,
    })
}

/// What the states of the closed contacts are now, chosen over every combination.
pub fn choose(scene: &Scene, t: f64, s: &BodyState, closed: &[Closed]) -> Result<Vec<State>, String> {
    let mut rows = Vec::with_capacity(closed.len());
    for &c in closed {
        let k = kinematics(scene, t, s, c, Tangential::Free).ok_or("a closed contact's feature left the line")?;
        let slip = k.velocity.y;
        let tangential = if slip.abs() > SLIP_TOL { Tangential::Sliding(slip.signum()) } else { Tangential::Free };
        rows.push(ContactRow { tangential, ..k.row });
    }
    let m_inv = scene.body.inverse_mass_matrix();
    match complementarity::solve(&m_inv, &rows, scale(scene)) {
        Answer::Unique(sol) => Ok(sol.states),
        Answer::Inconsistent => Err(format!(
            "Painleve inconsistency at t = {t:.9} s: no combination of contact states (open, stick, slip) is \
             admissible for {} closed contact(s) with mu = {} (the friction force would have to push the body into \
             the line harder than the normal force can hold: a tangential impact, which this model does not resolve)",
            closed.len(),
            scene.contact.mu
        )),
        Answer::Indeterminate(sols) => Err(format!(
            "Painleve indeterminacy at t = {t:.9} s: {} admissible motions ({}) with mu = {}",
            sols.len(),
            sols.iter().map(|x| format!("{:?}", x.states)).collect::<Vec<_>>().join(" / "),
            scene.contact.mu
        )),
    }
}

/// Removes the velocity that violates the closed contacts' equalities (`gN' = 0`; `gH' = 0` where they stick)
/// by the smallest change in the kinetic metric: `dq' = -M^-1 J^T (J M^-1 J^T)^+ (J q' - v_line)`.
pub fn project_velocity(scene: &Scene, t: f64, s: &BodyState, closed: &[(Closed, State)]) -> BodyState {
    let m_inv: Matrix3<f64> = scene.body.inverse_mass_matrix();
    let mut rows: Vec<(Vector3<f64>, f64)> = Vec::new();
    for &(c, st) in closed {
        if st == State::Open {
            continue;
        }
        let Some(k) = kinematics(scene, t, s, c, Tangential::Free) else { continue };
        rows.push((k.row.w_n, k.velocity.x));
        if st == State::Stick {
            rows.push((k.row.w_h, k.velocity.y));
        }
    }
    if rows.is_empty() {
        return *s;
    }
    let j = DMatrix::from_fn(rows.len(), 3, |r, c| rows[r].0[c]);
    let v = DVector::from_fn(rows.len(), |r, _| rows[r].1);
    let minv = DMatrix::from_fn(3, 3, |r, c| m_inv[(r, c)]);
    let a = &j * &minv * j.transpose();
    let Ok(x) = a.svd(true, true).solve(&v, 1e-12) else { return *s };
    let dq = &minv * j.transpose() * x;
    s.with_qdot(&(s.qdot() - Vector3::new(dq[0], dq[1], dq[2])))
}

/// Everything evaluated at one point of the dense output (fixed size: an evaluation allocates nothing).
#[derive(Clone, Copy)]
struct Eval {
    deriv: StateVector,
    /// Per closed contact: `(lambda_N, lambda_H, gH')`, when `solved`.
    forces: [(f64, f64, f64); MAX_CONTACTS],
    /// Every closed contact's feature faced its line and the states' equalities had a solution.
    solved: bool,
    /// Event functions (the first `events_len`): the states' margin (in units of the force scale), then `s gH'`
    /// of each slipping contact; the phase holds while each stays above its floor. `-inf` where the states
    /// cannot hold at all.
    events: [f64; 1 + MAX_CONTACTS],
    events_len: usize,
    /// A feature not in contact below a line: `(line, feature, gap)`.
    touch: Option<(usize, Feature, f64)>,
    /// The smallest gap of a feature not in contact (`inf` if none).
    clearance: f64,
}

/// How a phase of persistent contact ended.
#[derive(Clone, Debug, PartialEq)]
pub enum PhaseEnd {
    /// The scene's duration was reached.
    Duration,
    /// A contact's state must change (a contact opens, stick <-> slip, slip stops).
    Transition,
    /// Feature `feature` reached obstacle `line` with normal velocity `rate` (< 0: closing).
    Touch { line: usize, feature: Feature, rate: f64 },
    /// The equalities of the states had no solution, or the integrator could not go on.
    Failed(String),
}

/// One phase of persistent contact with fixed contact states, until the first event.
pub struct Phase<'a> {
    scene: &'a Scene,
    closed: Vec<(Closed, State)>,
    /// The states of `closed`, and the slot of each one's obstacle among the integrated friction works.
    states: [State; MAX_CONTACTS],
    slot: [usize; MAX_CONTACTS],
    /// The obstacle of each friction-work slot.
    slot_line: Vec<usize>,
    /// Event floors: `min(0, value at the start) - eps`, so a phase whose margin starts at round-off below
    /// zero does not end at once, and a real crossing is found within `eps` (1e-10 of the force scale for
    /// the margin, 1e-12 m/s for a slip velocity: ~1e-13 s for a slip stopping at a few m/s^2).
    floors: [f64; 1 + MAX_CONTACTS],
    floors_len: usize,
    m_inv: Matrix3<f64>,
    scale: Scale,
}

/// What a phase produced.
pub struct PhaseResult {
    pub end: PhaseEnd,
    pub t: f64,
    pub state: BodyState,
    pub work: Vec<f64>,
    pub segment: Segment,
    /// `(t, per closed contact (lambda_N, lambda_H, gH'), friction work per obstacle)` at the sample times.
    pub samples: Vec<(f64, Vec<(f64, f64, f64)>, Vec<f64>)>,
    /// Largest relative error estimate, largest gap drift of a closed contact.
    pub max_error: f64,
    pub max_drift: f64,
}

impl<'a> Phase<'a> {
    /// A phase of `closed` contacts (with their states) starting at `(t0, s0)`; at most [`MAX_CONTACTS`].
    pub fn new(scene: &'a Scene, closed: Vec<(Closed, State)>, t0: f64, s0: &BodyState) -> Result<Self, String> {
        if closed.len() > MAX_CONTACTS {
            return Err(format!(
                "{} contacts closed at once at t = {t0:.9} s: persistent contact takes at most {MAX_CONTACTS}",
                closed.len()
            ));
        }
        let (mut states, mut slot) = ([State::Open; MAX_CONTACTS], [0; MAX_CONTACTS]);
        let mut slot_line = Vec::new();
        for (i, &(c, st)) in closed.iter().enumerate() {
            states[i] = st;
            slot[i] = slot_line.iter().position(|&l| l == c.line).unwrap_or_else(|| {
                slot_line.push(c.line);
                slot_line.len() - 1
            });
        }
        let mut phase = Phase {
            scene,
            closed,
            states,
            slot,
            slot_line,
            floors: [0.0; 1 + MAX_CONTACTS],
            floors_len: 0,
            m_inv: scene.body.inverse_mass_matrix(),
            scale: scale(scene),
        };
        let start = phase.eval(t0, &phase.to_vector(s0, &vec![0.0; scene.obstacles.len()]));
        for (i, (f, v)) in phase.floors.iter_mut().zip(&start.events[..start.events_len]).enumerate() {
            *f = v.min(0.0) - if i == 0 { 1e-10 } else { 1e-12 };
        }
        phase.floors_len = start.events_len;
        Ok(phase)
    }

    /// The state vector of body state `s` and friction work per obstacle `work`.
    fn to_vector(&self, s: &BodyState, work: &[f64]) -> StateVector {
        let mut v = StateVector::zeros();
        v.fixed_rows_mut::<6>(0).copy_from_slice(&[
            s.position.x,
            s.position.y,
            s.angle,
            s.velocity.x,
            s.velocity.y,
            s.omega,
        ]);
        for (k, &l) in self.slot_line.iter().enumerate() {
            v[6 + k] = work[l];
        }
        v
    }

    /// Friction work per obstacle: `work0` updated with the slots of `y`.
    fn work_of(&self, y: &StateVector, work0: &[f64]) -> Vec<f64> {
        let mut w = work0.to_vec();
        for (k, &l) in self.slot_line.iter().enumerate() {
            w[l] = y[6 + k];
        }
        w
    }

    fn holds(&self, e: &Eval) -> bool {
        e.touch.is_none() && e.events[..e.events_len].iter().zip(&self.floors[..self.floors_len]).all(|(v, f)| v >= f)
    }

    fn eval(&self, t: f64, y: &StateVector) -> Eval {
        let sc = self.scene;
        let n = self.closed.len();
        let s = from_vector(y);
        let rot = s.rotation();
        let mut rows = [ContactRow::default(); MAX_CONTACTS];
        let mut slips = [0.0; MAX_CONTACTS];
        let mut faced = 0;
        // Features not in contact must stay clear of the lines.
        let mut touch = None;
        let mut clearance = f64::INFINITY;
        for (li, line) in sc.obstacles.iter().enumerate() {
            let at = line.at_time(t);
            for (i, &(c, st)) in self.closed.iter().enumerate().filter(|(_, (c, _))| c.line == li) {
                // A feature that left the line (the arc's tangent point past its end) leaves rows short: choose again.
                if let Some(k) = kinematics_on(sc, &s, &rot, &at, c.feature, tangential_of(st)) {
                    rows[i] = k.row;
                    slips[i] = k.velocity.y;
                    faced += 1;
                }
            }
            for f in sc.body.shape.features() {
                if self.closed.iter().any(|(c, _)| c.line == li && c.feature == f) {
                    continue;
                }
                let Some(fg) = feature_gap_on(&sc.body.shape, f, &s, &rot, &at) else { continue };
                clearance = clearance.min(fg.gap);
                if fg.gap < 0.0 && touch.is_none_or(|(_, _, g): (usize, Feature, f64)| fg.gap < g) {
                    touch = Some((li, f, fg.gap));
                }
            }
        }
        let mut deriv = StateVector::zeros();
        deriv.fixed_rows_mut::<3>(0).copy_from_slice(&[s.velocity.x, s.velocity.y, s.omega]);
        let mut acc = Vector3::new(sc.gravity.x, sc.gravity.y, 0.0);
        let mut e = Eval {
            deriv,
            forces: [(0.0, 0.0, 0.0); MAX_CONTACTS],
            solved: false,
            events: [f64::NEG_INFINITY; 1 + MAX_CONTACTS],
            events_len: 1,
            touch,
            clearance,
        };
        let mut out = [ContactForces::default(); MAX_CONTACTS];
        if faced == n {
            if let Some(sol) =
                complementarity::solve_mode(&self.m_inv, &rows[..n], &self.states[..n], self.scale, &mut out[..n])
            {
                e.solved = true;
                acc += sol.delta;
                e.events[0] = sol.margin.min(1e300) / self.scale.force;
                for i in 0..n {
                    e.forces[i] = (out[i].lambda_n, out[i].lambda_h, slips[i]);
                    e.deriv[6 + self.slot[i]] += out[i].lambda_h * slips[i];
                    if let State::Slip(d) = self.states[i] {
                        if d != 0.0 {
                            e.events[e.events_len] = d * slips[i];
                            e.events_len += 1;
                        }
                    }
                }
            }
        }
        e.deriv.fixed_rows_mut::<3>(3).copy_from_slice(acc.as_slice());
        e
    }

    /// How far the phase is from its end at one evaluation, one continuous number that is `>= 0` where the phase
    /// holds: the smallest of the event functions above their floors and of the gaps of the features not in
    /// contact (mixed units; only its zero matters).
    fn distance(&self, e: &Eval) -> f64 {
        let events = e.events[..e.events_len].iter().zip(&self.floors[..self.floors_len]).map(|(v, f)| v - f);
        events.fold(e.clearance, f64::min)
    }

    /// The end of the phase inside a step: from `good = (t, eval)` where it holds to `bad` where it does not,
    /// the last time it holds, within [`TIME_TOL`] of the first time it does not. Regula falsi on
    /// [`Phase::distance`] with the Illinois modification (the end kept twice has its value halved), trial points
    /// kept `TIME_TOL / 2` inside the bracket so that it closes from both sides; a bisection whenever the bracket
    /// did not halve, or the distance cannot guide (not finite, or not of the signs `holds` gives).
    fn locate(&self, step: &DenseStep<DIM>, good: (f64, Eval), bad: (f64, Eval)) -> f64 {
        let ((mut lo, e_lo), (mut hi, e_hi)) = (good, bad);
        let (mut d_lo, mut d_hi) = (self.distance(&e_lo), self.distance(&e_hi));
        let (mut bisect, mut moved) = (!self.holds(&e_lo), 0);
        for _ in 0..400 {
            let width = hi - lo;
            if width <= TIME_TOL {
                break;
            }
            let guided = !bisect && d_lo.is_finite() && d_hi.is_finite() && d_lo >= 0.0 && d_hi < 0.0;
            let z = if guided { lo + width * d_lo / (d_lo - d_hi) } else { 0.5 * (lo + hi) };
            let z = z.clamp(lo + 0.5 * TIME_TOL, hi - 0.5 * TIME_TOL);
            if !(z > lo && z < hi) {
                break;
            }
            let e = self.eval(z, &step.at(z));
            let d = self.distance(&e);
            if self.holds(&e) {
                (lo, d_lo) = (z, d);
                if moved == 1 {
                    d_hi *= 0.5;
                }
                moved = 1;
            } else {
                (hi, d_hi) = (z, d);
                if moved == -1 {
                    d_lo *= 0.5;
                }
                moved = -1;
            }
            bisect = hi - lo > 0.5 * width;
        }
        lo
    }

    /// Integrates from `(t0, s0)` with friction work `work0` until the first event or `t_end`.
    pub fn run(&self, t0: f64, s0: &BodyState, work0: &[f64], t_end: f64) -> PhaseResult {
        let sc = self.scene;
        let tol = sc.analytic.contact_tolerance;
        // The last right-hand side evaluated: after an accepted step, its seventh stage at the step's end (FSAL),
        // which is also the end's probe and the next step's first stage.
        let last_stage = Cell::new(self.eval(t0, &self.to_vector(s0, work0)));
        let f = |t: f64, y: &StateVector| {
            let e = self.eval(t, y);
            last_stage.set(e);
            e.deriv
        };
        let dt_sample = sc.analytic.sample_interval;
        let max_h = (10.0 * dt_sample).min(0.01);
        let mut y = self.to_vector(s0, work0);
        let (mut t, mut h) = (t0, dt_sample.min(1e-3));
        let mut steps = Vec::new();
        let mut samples = Vec::new();
        let (mut max_error, mut max_drift): (f64, f64) = (0.0, 0.0);
        let mut next_sample = (t0 / dt_sample).floor() * dt_sample + dt_sample;
        let n = self.closed.len();
        let record = |t: f64, y: &StateVector, e: &Eval| {
            let forces = if e.solved { e.forces[..n].to_vec() } else { Vec::new() };
            (t, forces, self.work_of(y, work0))
        };
        let sample = |t: f64, y: &StateVector| record(t, y, &self.eval(t, y));
        // The evaluation at (t, y).
        let mut here = last_stage.get();
        samples.push(record(t0, &y, &here));
        let mut end = PhaseEnd::Duration;
        let mut guard = 0usize;
        while t < t_end {
            guard += 1;
            if guard > 10_000_000 {
                end = PhaseEnd::Failed("more than 1e7 integration steps in one contact phase".into());
                break;
            }
            let hh = h.min(max_h).min(t_end - t);
            let attempt = ode::try_step(&f, t, &y, &here.deriv, hh, tol);
            h = attempt.next_h;
            if !attempt.next_h.is_finite() || hh < 1e-15 {
                end = PhaseEnd::Failed(format!("step size underflow at t = {t:.9} s"));
                break;
            }
            let Some(step) = attempt.step else { continue };
            max_error = max_error.max(attempt.error);
            // Look for the first point where an event function turns negative (end and interior points, so
            // a feature that dips under a line within one step is not stepped over); the end's evaluation is
            // the step's last stage.
            let mut good = (step.t0, here);
            let mut hit = None;
            for p in [0.25, 0.5, 0.75, 1.0] {
                let tt = step.t0 + p * step.h;
                let e = if p == 1.0 { last_stage.get() } else { self.eval(tt, &step.at(tt)) };
                if !self.holds(&e) {
                    hit = Some((tt, e));
                    break;
                }
                good = (tt, e);
            }
            let (t1, stop) = match hit {
                None => (step.t1(), false),
                Some((hi, e_hi)) => (self.locate(&step, good, (hi, e_hi)), true),
            };
            while next_sample <= t1 {
                samples.push(sample(next_sample, &step.at(next_sample)));
                next_sample += dt_sample;
            }
            (y, here) = if stop { (step.at(t1), here) } else { (attempt.end, good.1) };
            t = t1;
            steps.push(step.head::<6>());
            let s = from_vector(&y);
            let rot = s.rotation();
            for &(c, _) in &self.closed {
                let at = sc.obstacles[c.line].at_time(t);
                if let Some(k) = kinematics_on(sc, &s, &rot, &at, c.feature, Tangential::Free) {
                    max_drift = max_drift.max(k.frame.gap.abs());
                }
            }
            if stop {
                // Which event: a touch (gap crossing at the bad side) or a change of state.
                let after = self.eval(t + TIME_TOL, &step.at(t + TIME_TOL));
                end = match after.touch {
                    Some((line, feature, _)) => {
                        let rate =
                            feature_gap_at(&sc.body.shape, feature, &s, &sc.obstacles[line], t).map_or(0.0, |g| g.rate);
                        PhaseEnd::Touch { line, feature, rate }
                    }
                    None => PhaseEnd::Transition,
                };
                break;
            }
        }
        if samples.last().is_none_or(|(ts, _, _)| *ts < t) {
            samples.push(sample(t, &y));
        }
        PhaseResult {
            end,
            t,
            state: from_vector(&y),
            work: self.work_of(&y, work0),
            segment: Segment { start: t0, end: t, steps },
            samples,
            max_error,
            max_drift,
        }
    }
}

/// Pairs that touch at `(t, s)`: within [`TOUCH_GAP`] of a line, with a normal speed below `zeno_speed`.
pub fn touching(scene: &Scene, t: f64, s: &BodyState) -> Vec<Closed> {
    let mut out: Vec<(Closed, nalgebra::Point2<f64>)> = Vec::new();
    for (li, line) in scene.obstacles.iter().enumerate() {
        for f in scene.body.shape.features() {
            let Some(fg) = feature_gap_at(&scene.body.shape, f, s, line, t) else { continue };
            if fg.gap.abs() <= TOUCH_GAP.max(GAP_TOL) && fg.rate.abs() < scene.analytic.zeno_speed {
                // One point touching once: the arc's tangent point at an end coincides with the vertex there.
                if !out.iter().any(|(c, p)| c.line == li && (p - fg.body_point).norm() < 1e-9) {
                    out.push((Closed { line: li, feature: f }, fg.body_point));
                }
            }
        }
    }
    out.into_iter().map(|(c, _)| c).collect()
}
