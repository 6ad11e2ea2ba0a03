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

use nalgebra::{Matrix3, SVector, Vector3};

use super::events::GAP_TOL;
use super::laws::complementarity::{self, Answer, ContactRow, Scale, State, Tangential};
use super::ode::DenseStep;
use crate::geometry::proximity::feature_gap_at;
use crate::model::BodyState;
use crate::model::Feature;
use crate::scene::Scene;
use crate::trace::ContactMode;

pub use kinematics::kinematics;
pub use phase::{run as run_phase, ForceSample, PhaseEnd, PhaseResult};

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

/// The contact mode of obstacle `line` given its closed contacts' states: stick only if all stick; without
/// friction (`frictionless`: `mu = 0`) a closed contact is [`ContactMode::Frictionless`].
pub fn obstacle_mode(states: &[(Closed, State)], line: usize, frictionless: bool) -> Option<ContactMode> {
    let mine: Vec<State> = states.iter().filter(|(c, _)| c.line == line).map(|(_, s)| *s).collect();
    if mine.is_empty() || mine.iter().all(|s| *s == State::Open) {
        return None;
    }
    let slip = mine.iter().find_map(|s| match s {
        State::Slip(d) => Some(*d),
        _ => None,
    });
    Some(match slip {
        _ if frictionless => ContactMode::Frictionless,
        Some(d) if d > 0.0 => ContactMode::SlipPositive,
        Some(d) if d < 0.0 => ContactMode::SlipNegative,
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
        // Fixed digits, not `present::number`: this layer is below `present` (lib.rs's table); a time to the ns.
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
///
/// On three-by-three matrices whatever the number of rows: with `M^-1 = L L^T` (Cholesky) and `A = J L`,
/// `M^-1 J^T (J M^-1 J^T)^+ = L A^+ = L (A^T A)^+ A^T`, and `A^T A = L^T J^T J L` has the nonzero singular
/// values of `J M^-1 J^T` (the same `1e-12` cut applies).
pub fn project_velocity(scene: &Scene, t: f64, s: &BodyState, closed: &[(Closed, State)]) -> BodyState {
    let m_inv: Matrix3<f64> = scene.body.inverse_mass_matrix();
    let (mut jtj, mut jtr, mut any) = (Matrix3::zeros(), Vector3::zeros(), false);
    let mut add = |row: &Vector3<f64>, residual: f64| {
        jtj += row * row.transpose();
        jtr += row * residual;
        any = true;
    };
    for &(c, st) in closed {
        if st == State::Open {
            continue;
        }
        let Some(k) = kinematics(scene, t, s, c, Tangential::Free) else { continue };
        add(&k.row.w_n, k.velocity.x);
        if st == State::Stick {
            add(&k.row.w_h, k.velocity.y);
        }
    }
    let Some(chol) = m_inv.cholesky().filter(|_| any) else { return *s };
    let l = chol.l();
    let (gram, rhs) = (l.transpose() * jtj * l, l.transpose() * jtr);
    // Full rank with every singular value above the cut (`s_min >= det / s_max^2 >= det / tr^2`): the inverse,
    // by Cholesky. Otherwise the pseudo-inverse, by SVD.
    let full = gram.cholesky().filter(|c| {
        let d = c.l_dirty().diagonal();
        let det = (d[0] * d[1] * d[2]).powi(2);
        det >= 1e-11 * gram.trace().powi(2)
    });
    let z = match full {
        Some(c) => c.solve(&rhs),
        None => match gram.svd(true, true).solve(&rhs, 1e-12) {
            Ok(z) => z,
            Err(_) => return *s,
        },
    };
    s.with_qdot(&(s.qdot() - l * z))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference scene's 0.4 m x 0.2 m box (m = 1 kg, I = 1/60 kg m^2) lying flat on the floor, given a
    /// velocity off it.
    fn box_on_floor() -> (Scene, BodyState, Vec<Closed>) {
        let text = include_str!("../../../reference/scenes/box-slide-to-rest.toml");
        let scene = Scene::parse(text, std::path::Path::new("box-slide-to-rest.toml")).unwrap();
        let mut s = BodyState {
            position: nalgebra::Point2::new(0.0, 0.1),
            angle: 0.0,
            velocity: nalgebra::Vector2::zeros(),
            omega: 0.0,
        };
        let closed = touching(&scene, 0.0, &s);
        s = s.with_qdot(&Vector3::new(0.7, -0.3, 0.4));
        (scene, s, closed)
    }

    #[test]
    fn projection_takes_the_smallest_kinetic_change_that_satisfies_the_states() {
        let (scene, s, closed) = box_on_floor();
        assert_eq!(closed.len(), 2, "two corners on the floor: {closed:?}");
        let (m, inertia) = (scene.body.mass, scene.body.inertia);
        let with = |states: [State; 2]| {
            let pairs: Vec<(Closed, State)> = closed.iter().copied().zip(states).collect();
            project_velocity(&scene, 0.0, &s, &pairs).qdot()
        };
        // Both corners stick: four equalities of rank three hold the box still.
        let stuck = with([State::Stick, State::Stick]);
        println!("stick, stick: {stuck:?}");
        // Round-off of unit-size velocities (the corners' rows are solved, not cancelled exactly).
        assert!(stuck.amax() < 1e-14);
        // Both slip: the normal rows (vy -+ 0.2 omega = 0) fix vy and omega, and vx is not touched.
        let sliding = with([State::Slip(1.0), State::Slip(1.0)]);
        println!("slip, slip: {sliding:?}");
        assert!((sliding - Vector3::new(0.7, 0.0, 0.0)).amax() < 1e-14);
        // One corner: dq = -M^-1 w (w . q') / (w^T M^-1 w) for its normal row w = (0, 1, r_x).
        let one = [(closed[0], State::Slip(1.0)), (closed[1], State::Open)];
        let r_x = kinematics(&scene, 0.0, &s, closed[0], Tangential::Free).unwrap().row.w_n.z;
        let w = Vector3::new(0.0, 1.0, r_x);
        let m_inv = Vector3::new(1.0 / m, 1.0 / m, 1.0 / inertia);
        let expected = s.qdot() - m_inv.component_mul(&w) * (w.dot(&s.qdot()) / w.dot(&m_inv.component_mul(&w)));
        let got = project_velocity(&scene, 0.0, &s, &one).qdot();
        println!("one corner (r_x = {r_x}): {got:?} vs {expected:?}");
        assert!((got - expected).amax() < 1e-14 && (w.dot(&got)).abs() < 1e-14);
    }
}
