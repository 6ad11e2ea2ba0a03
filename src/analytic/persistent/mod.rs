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
//! The motion is integrated by Dormand-Prince 8(5,3) ([`ode`], Hairer's DOP853) with the friction work of each obstacle as extra
//! states. The events that end a phase are roots of functions of the dense output, bracketed to
//! [`events::TIME_TOL`]: the state's margin reaching zero (a contact opens: `lambda_N -> 0`; sticking ends:
//! `|lambda_H| -> mu lambda_N`), a slip velocity reaching zero, and a feature not in contact reaching a line.
//! At every event the states are chosen anew over all combinations; no admissible one, or two different
//! motions, is a Painleve-type case and ends the run with a report.

mod kinematics;
mod phase;

use nalgebra::{DMatrix, DVector, Matrix3, SVector, Vector3};

use super::events::GAP_TOL;
use super::laws::complementarity::{self, Answer, ContactRow, Scale, State, Tangential};
use super::ode::DenseStep;
use crate::geometry::proximity::feature_gap_at;
use crate::model::BodyState;
use crate::model::Feature;
use crate::scene::Scene;
use crate::trace::ContactMode;

pub use kinematics::kinematics;
pub use phase::{ForceSample, Phase, PhaseEnd, PhaseResult};

/// A slip speed below this is no slip when states are chosen (m/s).
pub const SLIP_TOL: f64 = 1e-9;
/// A pair within this distance of a line, not separating faster than the scene's `zeno_speed`, touches (m).
pub const TOUCH_GAP: f64 = 1e-9;

/// A closed contact: feature `feature` of the body on obstacle `line`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Closed {
    /// Index of the obstacle in the scene.
    pub line: usize,
    /// The body's feature on it.
    pub feature: Feature,
}

/// A stretch of persistent contact, as dense-output steps of the body's state.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Start time (s).
    pub start: f64,
    /// End time (s).
    pub end: f64,
    /// The integrator's accepted steps with their interpolants of `(x, y, phi, vx, vy, omega)`.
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
