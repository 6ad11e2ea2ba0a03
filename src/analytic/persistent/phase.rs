//! One phase of persistent contact: fixed contact states, integrated by Dormand-Prince 8(5,3) (DOP853, see
//! [`ode`]) until the first event ([`super`] has the model).
//!
//! Cost: one right-hand side per Runge-Kutta stage (fifteen per accepted step with the interpolant's three, FSAL),
//! about five more to bracket an event to [`TIME_TOL`] (Brent's method on the condition that fails; one for a
//! feature reaching a line, whose gap is geometry, to check the others there), one per force sample. Events are
//! looked for at the step's end, at its thirteen interior stages (their state events: margin, slip velocity, and the
//! features' gaps; the stages' own states, confirmed on the dense output before they count) and at a quarter, a half
//! and three quarters of the step on the dense output (the gaps of the features not in contact, from geometry
//! alone). Sixteen points per step of about 1.5 ms on the wedged damper: sparser in time than the seven per 0.24 ms
//! step of Dormand-Prince 5(4) before it: a feature that dips under a line and comes back within about a sixteenth
//! of a step is not seen.

use std::cell::Cell;

use nalgebra::{Point2, Rotation2, SVector, Vector2, Vector3};

use super::kinematics::kinematics_on;
use super::{from_vector, scale, tangential_of, Closed, Segment};
use crate::analytic::events::TIME_TOL;
use crate::analytic::laws::complementarity::{ContactForces, ContactRow, ModePlan, Scale, State, MAX_CONTACTS};
use crate::analytic::ode::{self, DenseStep};
use crate::analytic::root;
use crate::geometry::proximity::feature_gap_at;
use crate::geometry::LineAt;
use crate::model::BodyState;
use crate::model::Feature;
use crate::scene::Scene;

/// Length of the integrated state: `(x, y, phi, vx, vy, omega)`, then the friction work on each obstacle in
/// contact in the phase (at most one per contact). A phase integrates the shortest state that holds its
/// obstacles ([`run`]): every stage of a step costs a multiple of the state's length.
const DIM_MAX: usize = 6 + MAX_CONTACTS;
/// The state length of a phase on at most two obstacles (the damper in its V, a box on a floor).
const DIM_TWO: usize = 6 + 2;
/// The closed contacts such a phase holds in its fixed-size buffers without the general sizes (two per line).
const CONTACTS_FOUR: usize = 4;

/// The dense-output points (fractions of a step) where the features not in contact are checked, besides the
/// step's thirteen interior stages (16 points per step in all; each probe costs about 2 % of a step).
const GAP_PROBES: [f64; 3] = [0.25, 0.5, 0.75];
/// Room for the stages of a step that fall inside it (the integrator's and its interpolant's: 13 of 16).
const STAGE_FAILS: usize = ode::STAGES;

/// What ends a phase: an event function below its floor (its index), or a feature not in contact below a line.
#[derive(Clone, Copy, Debug)]
enum Failure {
    Event(usize),
    Dip(Dip),
}

/// A feature not in contact found below a line.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Dip {
    line: usize,
    feature: Feature,
    gap: f64,
}

/// The gaps of the features not in contact at one instant.
#[derive(Clone, Copy, Debug)]
struct Clearance {
    /// The deepest feature below a line, if any.
    dip: Option<Dip>,
    /// The smallest gap (`inf` if no feature is watched).
    gap: f64,
}

/// The force on one closed contact at a sample, and its slip velocity.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForce {
    /// Normal force `lambda_N` (N).
    pub lambda_n: f64,
    /// Tangential (friction) force `lambda_H` (N).
    pub lambda_h: f64,
    /// `gH'`.
    pub slip: f64,
}

/// The contact forces and friction work at one sample time.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceSample {
    /// Sample time (s).
    pub t: f64,
    /// Per closed contact of the phase, in its order; empty where the states' equalities had no solution.
    pub forces: Vec<ContactForce>,
    /// Friction work per obstacle so far (J).
    pub work: Vec<f64>,
}

/// Everything evaluated at one point of the dense output (fixed size: an evaluation allocates nothing).
#[derive(Clone, Copy)]
struct Eval<const DIM: usize> {
    deriv: SVector<f64, DIM>,
    /// Every closed contact's feature faced its line and the states' equalities had a solution.
    solved: bool,
    /// Event functions (the first `events_len`): the states' margin (in units of the force scale), then `s gH'`
    /// of each slipping contact; the phase holds while each stays above its floor. `-inf` where the states
    /// cannot hold at all.
    events: [f64; 1 + MAX_CONTACTS],
    events_len: usize,
    clearance: Clearance,
    /// Largest `|gN|` of a closed contact: the drift of the constraint.
    drift: f64,
}

/// How a phase of persistent contact ended.
#[derive(Clone, Debug, PartialEq)]
pub enum PhaseEnd {
    /// The scene's duration was reached.
    Duration,
    /// A contact's state must change (a contact opens, stick <-> slip, slip stops).
    Transition,
    /// A feature not in contact reached an obstacle.
    Touch {
        /// Index of the obstacle.
        line: usize,
        /// The feature that reached it.
        feature: Feature,
        /// Its normal velocity relative to the obstacle there (m/s; < 0: closing).
        rate: f64,
    },
    /// The equalities of the states had no solution, or the integrator could not go on.
    Failed(String),
    /// The run's budget of right-hand sides ran out ([`crate::scene::limits::MAX_CONTACT_EVALUATIONS`]).
    BudgetExhausted,
}

/// What a phase produced.
pub struct PhaseResult {
    /// What ended the phase.
    pub end: PhaseEnd,
    /// The phase's end time (s).
    pub t: f64,
    /// The body's state there.
    pub state: BodyState,
    /// Friction work per obstacle up to there (J).
    pub work: Vec<f64>,
    /// The phase's motion.
    pub segment: Segment,
    /// The forces at the phase's start, at every multiple of the sample interval inside it, and at its end.
    pub samples: Vec<ForceSample>,
    /// Largest local error estimate of an accepted step, relative to the tolerance.
    pub max_error: f64,
    /// Largest `|gN|` of a closed contact at a step's end (m).
    pub max_drift: f64,
    /// The step size the integrator suggested last: the next phase's first try.
    pub next_step: f64,
    /// Right-hand sides evaluated in the phase, its start's included.
    pub evaluations: usize,
}

/// One phase of `closed` contacts (with their states) from `(t0, s0)` with friction work per obstacle `work0`,
/// integrated with first step size `h0` until its first event, `t_end`, or `budget` right-hand sides
/// ([`Phase::run`]); the state vector is as short as the phase's obstacles allow.
pub fn run(
    scene: &Scene,
    closed: Vec<(Closed, State)>,
    (t0, s0): (f64, &BodyState),
    work0: &[f64],
    h0: f64,
    (t_end, budget): (f64, usize),
) -> Result<PhaseResult, String> {
    let mut lines: Vec<usize> = closed.iter().map(|(c, _)| c.line).collect();
    lines.sort_unstable();
    lines.dedup();
    if lines.len() <= DIM_TWO - 6 && closed.len() <= CONTACTS_FOUR {
        Ok(Phase::<DIM_TWO, CONTACTS_FOUR>::new(scene, closed, t0, s0, work0)?.run(h0, t_end, budget))
    } else {
        Ok(Phase::<DIM_MAX, MAX_CONTACTS>::new(scene, closed, t0, s0, work0)?.run(h0, t_end, budget))
    }
}

/// The contacts of one obstacle in a phase.
struct PhaseLine {
    index: usize,
    /// Indices into the phase's closed contacts.
    closed: Vec<usize>,
    /// The shape's features not in contact with this obstacle.
    watched: Vec<Watched>,
}

/// A feature watched for reaching a line, with its body point where that is fixed (a vertex).
struct Watched {
    feature: Feature,
    vertex: Option<Point2<f64>>,
}

/// One phase of persistent contact with fixed contact states, until the first event; `DIM` is `6 +` the number
/// of obstacles it can hold, `NC` the number of closed contacts (the sizes of its per-evaluation buffers).
pub struct Phase<'a, const DIM: usize, const NC: usize> {
    scene: &'a Scene,
    closed: Vec<(Closed, State)>,
    /// The states of `closed`, and the slot of each one's obstacle among the integrated friction works.
    states: [State; NC],
    slot: [usize; NC],
    /// The obstacle of each friction-work slot.
    slot_line: Vec<usize>,
    lines: Vec<PhaseLine>,
    /// Event floors: `min(0, value at the start) - eps`, so a phase whose margin starts at round-off below
    /// zero does not end at once, and a real crossing is found within `eps` (1e-10 of the force scale for
    /// the margin, 1e-12 m/s for a slip velocity: ~1e-13 s for a slip stopping at a few m/s^2).
    floors: [f64; 1 + MAX_CONTACTS],
    floors_len: usize,
    /// The contact problem of the states, planned once for the phase.
    mode: ModePlan,
    scale: Scale,
    t0: f64,
    y0: SVector<f64, DIM>,
    work0: Vec<f64>,
    /// Right-hand sides evaluated so far (every kind: stages, event probes, samples).
    evaluations: Cell<usize>,
    /// The evaluation at the start and its forces.
    start: Eval<DIM>,
    start_forces: [ContactForce; NC],
}

impl<'a, const DIM: usize, const NC: usize> Phase<'a, DIM, NC> {
    /// A phase of `closed` contacts (with their states) starting at `(t0, s0)` with friction work per obstacle
    /// `work0`; at most `NC` contacts on at most `DIM - 6` obstacles.
    pub fn new(
        scene: &'a Scene,
        closed: Vec<(Closed, State)>,
        t0: f64,
        s0: &BodyState,
        work0: &[f64],
    ) -> Result<Self, String> {
        if closed.len() > NC {
            // Fixed digits, not `present::number`: this layer is below `present` (lib.rs's table); a time to the ns.
            return Err(format!(
                "{} contacts closed at once at t = {t0:.9} s: persistent contact takes at most {NC}",
                closed.len()
            ));
        }
        let (mut states, mut slot) = ([State::Open; NC], [0; NC]);
        let mut slot_line = Vec::new();
        for (i, &(c, st)) in closed.iter().enumerate() {
            states[i] = st;
            slot[i] = slot_line.iter().position(|&l| l == c.line).unwrap_or_else(|| {
                slot_line.push(c.line);
                slot_line.len() - 1
            });
        }
        if slot_line.len() > DIM - 6 {
            return Err(format!("{} obstacles in one phase, the state holds {}", slot_line.len(), DIM - 6));
        }
        let lines = (0..scene.obstacles.len())
            .map(|li| PhaseLine {
                index: li,
                closed: (0..closed.len()).filter(|&i| closed[i].0.line == li).collect(),
                watched: scene
                    .body
                    .shape
                    .features()
                    .filter(|&f| !closed.iter().any(|(c, _)| c.line == li && c.feature == f))
                    .map(|feature| Watched {
                        feature,
                        vertex: matches!(feature, Feature::Vertex(_))
                            .then(|| scene.body.shape.feature_point(feature, Vector2::zeros()))
                            .flatten(),
                    })
                    .collect(),
            })
            .collect();
        let mut y0 = SVector::<f64, DIM>::zeros();
        y0.fixed_rows_mut::<6>(0).copy_from_slice(&[
            s0.position.x,
            s0.position.y,
            s0.angle,
            s0.velocity.x,
            s0.velocity.y,
            s0.omega,
        ]);
        for (k, &l) in slot_line.iter().enumerate() {
            y0[6 + k] = work0[l];
        }
        // What the plan reads of the rows is fixed for the phase: `mu` and the states' tangential constraints.
        let template: Vec<ContactRow> = closed
            .iter()
            .map(|&(_, st)| ContactRow { mu: scene.contact.mu, tangential: tangential_of(st), ..Default::default() })
            .collect();
        let mode = ModePlan::new(&scene.body.inverse_mass_matrix(), &template, &states[..closed.len()], scale(scene));
        let mut phase = Phase {
            scene,
            closed,
            states,
            slot,
            slot_line,
            lines,
            floors: [0.0; 1 + MAX_CONTACTS],
            floors_len: 0,
            mode,
            scale: scale(scene),
            t0,
            y0,
            work0: work0.to_vec(),
            evaluations: Cell::new(0),
            start: Eval {
                deriv: SVector::<f64, DIM>::zeros(),
                solved: false,
                events: [0.0; 1 + MAX_CONTACTS],
                events_len: 0,
                clearance: Clearance { dip: None, gap: f64::INFINITY },
                drift: 0.0,
            },
            start_forces: [ContactForce::default(); NC],
        };
        let mut forces = [ContactForce::default(); NC];
        let start = phase.eval(t0, &y0, Some(&mut forces));
        for (i, (f, v)) in phase.floors.iter_mut().zip(&start.events[..start.events_len]).enumerate() {
            *f = v.min(0.0) - if i == 0 { 1e-10 } else { 1e-12 };
        }
        phase.floors_len = start.events_len;
        (phase.start, phase.start_forces) = (start, forces);
        Ok(phase)
    }

    /// Friction work per obstacle: the start's updated with the slots of `y`.
    fn work_of(&self, y: &SVector<f64, DIM>) -> Vec<f64> {
        let mut w = self.work0.clone();
        for (k, &l) in self.slot_line.iter().enumerate() {
            w[l] = y[6 + k];
        }
        w
    }

    fn holds(&self, e: &Eval<DIM>) -> bool {
        e.clearance.dip.is_none()
            && e.events[..e.events_len].iter().zip(&self.floors[..self.floors_len]).all(|(v, f)| v >= f)
    }

    /// The gaps of the features not in contact with the line `pl` at its instant `at`, folded into `c`.
    /// A feature's gap is `n . (x - o) + (R^T n) . s` for its body point `s` (`g_N` of eq. (4)).
    fn watch(&self, s: &BodyState, rot: &Rotation2<f64>, pl: &PhaseLine, at: &LineAt, c: &mut Clearance) {
        self.watch_features(s, rot, pl, at, pl.watched.iter(), c);
    }

    /// [`Phase::watch`] for some of the line's watched features.
    #[inline(always)]
    fn watch_features<'w>(
        &self,
        s: &BodyState,
        rot: &Rotation2<f64>,
        pl: &PhaseLine,
        at: &LineAt,
        watched: impl Iterator<Item = &'w Watched>,
        c: &mut Clearance,
    ) {
        let base = at.signed_distance(&s.position);
        let u = rot.inverse() * at.line.normal;
        for w in watched {
            let Some(p) = w.vertex.or_else(|| self.scene.body.shape.feature_point(w.feature, -u)) else { continue };
            let gap = base + u.dot(&p.coords);
            c.gap = c.gap.min(gap);
            if gap < 0.0 && c.dip.is_none_or(|d| gap < d.gap) {
                c.dip = Some(Dip { line: pl.index, feature: w.feature, gap });
            }
        }
    }

    /// The gaps of the features not in contact at `(t, y)`: geometry only, no contact forces.
    fn clearance(&self, t: f64, y: &SVector<f64, DIM>) -> Clearance {
        let s = from_vector(y);
        let rot = s.rotation();
        let mut c = Clearance { dip: None, gap: f64::INFINITY };
        for pl in &self.lines {
            if !pl.watched.is_empty() {
                self.watch(&s, &rot, pl, &self.scene.obstacles[pl.index].at_time(t), &mut c);
            }
        }
        c
    }

    /// The right-hand side, event functions and clearance at `(t, y)`; the contact forces into `forces` if given.
    fn eval(&self, t: f64, y: &SVector<f64, DIM>, forces: Option<&mut [ContactForce; NC]>) -> Eval<DIM> {
        self.evaluations.set(self.evaluations.get() + 1);
        let sc = self.scene;
        let n = self.closed.len();
        let s = from_vector(y);
        let rot = s.rotation();
        let mut rows = [ContactRow::default(); NC];
        let mut slips = [0.0; NC];
        let (mut faced, mut drift) = (0, 0.0_f64);
        let mut clearance = Clearance { dip: None, gap: f64::INFINITY };
        for pl in &self.lines {
            if pl.closed.is_empty() && pl.watched.is_empty() {
                continue;
            }
            let at = sc.obstacles[pl.index].at_time(t);
            for &i in &pl.closed {
                let (c, st) = self.closed[i];
                // A feature that left the line (the arc's tangent point past its end) leaves rows short: choose again.
                if let Some(k) = kinematics_on(sc, &s, &rot, &at, c.feature, tangential_of(st)) {
                    rows[i] = k.row;
                    slips[i] = k.velocity.y;
                    drift = drift.max(k.frame.gap.abs());
                    faced += 1;
                }
            }
            // Features not in contact must stay clear of the lines.
            self.watch(&s, &rot, pl, &at, &mut clearance);
        }
        let mut deriv = SVector::<f64, DIM>::zeros();
        deriv.fixed_rows_mut::<3>(0).copy_from_slice(&[s.velocity.x, s.velocity.y, s.omega]);
        let mut acc = Vector3::new(sc.gravity.x, sc.gravity.y, 0.0);
        let mut e = Eval {
            deriv,
            solved: false,
            events: [f64::NEG_INFINITY; 1 + MAX_CONTACTS],
            events_len: 1,
            clearance,
            drift,
        };
        let mut out = [ContactForces::default(); NC];
        if faced == n {
            if let Some(sol) = self.mode.solve(&rows[..n], &mut out[..n]) {
                e.solved = true;
                acc += sol.delta;
                e.events[0] = sol.margin.min(1e300) / self.scale.force;
                for i in 0..n {
                    e.deriv[6 + self.slot[i]] += out[i].lambda_h * slips[i];
                    if let State::Slip(d) = self.states[i] {
                        if d != 0.0 {
                            e.events[e.events_len] = d * slips[i];
                            e.events_len += 1;
                        }
                    }
                }
                if let Some(f) = forces {
                    for i in 0..n {
                        f[i] = ContactForce { lambda_n: out[i].lambda_n, lambda_h: out[i].lambda_h, slip: slips[i] };
                    }
                }
            }
        }
        e.deriv.fixed_rows_mut::<3>(3).copy_from_slice(acc.as_slice());
        e
    }

    /// The forces and friction work at `(t, y)`.
    fn sample(&self, t: f64, y: &SVector<f64, DIM>) -> ForceSample {
        let mut forces = [ContactForce::default(); NC];
        let e = self.eval(t, y, Some(&mut forces));
        self.sample_of(t, y, &e, &forces)
    }

    fn sample_of(&self, t: f64, y: &SVector<f64, DIM>, e: &Eval<DIM>, forces: &[ContactForce; NC]) -> ForceSample {
        let forces = if e.solved { forces[..self.closed.len()].to_vec() } else { Vec::new() };
        ForceSample { t, forces, work: self.work_of(y) }
    }

    /// Event function `j` above its floor at an evaluation (`-inf` where the states' equalities had no solution).
    fn event_margin(&self, e: &Eval<DIM>, j: usize) -> f64 {
        if j < e.events_len {
            e.events[j] - self.floors[j]
        } else {
            f64::NEG_INFINITY
        }
    }

    /// What fails at an evaluation where the phase does not hold: the first event function below its floor, else
    /// the deepest feature below a line.
    fn failure(&self, e: &Eval<DIM>) -> Option<Failure> {
        (0..self.floors_len.min(e.events_len))
            .find(|&j| {
                // A NaN margin fails too.
                let holds = self.event_margin(e, j) >= 0.0;
                !holds
            })
            .map(Failure::Event)
            .or(e.clearance.dip.map(Failure::Dip))
    }

    /// The gap of feature `feature` (not in contact) to obstacle `line` at `(t, y)`; `inf` where the feature does
    /// not face it.
    fn gap_of(&self, t: f64, y: &SVector<f64, DIM>, line: usize, feature: Feature) -> f64 {
        let s = from_vector(y);
        let rot = s.rotation();
        let at = self.scene.obstacles[line].at_time(t);
        let mut c = Clearance { dip: None, gap: f64::INFINITY };
        let pl = &self.lines[line];
        self.watch_features(&s, &rot, pl, &at, pl.watched.iter().filter(|w| w.feature == feature), &mut c);
        c.gap
    }

    /// The end of the phase inside a step: from `good = (t, eval)` where it holds to `bad` where it does not,
    /// the last time it holds, within [`TIME_TOL`] of the first time it does not.
    ///
    /// The condition that fails at `bad` (one event function, or one feature's gap) is a smooth function of
    /// time, and its end is found by Brent's method ([`root::last_positive`]; about 5 evaluations from a step's
    /// width to 1e-13 s, where the minimum of all conditions, a kinked function, took about 9); a gap needs
    /// geometry only, no contact forces. If another condition fails at that end, it failed earlier: its end is
    /// found the same way. If `good` does not hold (a phase starting at round-off outside its states), bisection
    /// on [`Phase::holds`].
    fn locate(&self, step: &DenseStep<DIM>, good: (f64, Eval<DIM>), mut bad: (f64, Eval<DIM>)) -> f64 {
        // Positive where the condition holds, negative where not; finite, so that interpolation never sees inf.
        let signed = |v: f64| {
            if v >= 0.0 {
                v.clamp(f64::MIN_POSITIVE, 1e300)
            } else if v < 0.0 {
                v.clamp(-1e300, -f64::MIN_POSITIVE)
            } else {
                -f64::MIN_POSITIVE
            }
        };
        if self.holds(&good.1) {
            // Each round ends a different condition (at most one per event function and per watched feature).
            for _ in 0..self.floors_len + self.lines.iter().map(|l| l.watched.len()).sum::<usize>() {
                let Some(fail) = self.failure(&bad.1) else { break };
                // The latest evaluation where the condition held: Brent's answer, when it is an evaluation.
                let mut held: Option<(f64, Eval<DIM>)> = None;
                let end = match fail {
                    Failure::Event(j) => {
                        let value = |t: f64| {
                            let e = self.eval(t, &step.at(t), None);
                            let v = signed(self.event_margin(&e, j));
                            if v > 0.0 {
                                held = Some((t, e));
                            }
                            v
                        };
                        let ends = (
                            (good.0, signed(self.event_margin(&good.1, j))),
                            (bad.0, signed(self.event_margin(&bad.1, j))),
                        );
                        root::last_positive(value, ends.0, ends.1, TIME_TOL)
                    }
                    Failure::Dip(d) => {
                        let gap = |t: f64| signed(self.gap_of(t, &step.at(t), d.line, d.feature));
                        root::last_positive(gap, (good.0, gap(good.0)), (bad.0, signed(d.gap)), TIME_TOL)
                    }
                };
                let e = match held {
                    Some((t, e)) if t == end => e,
                    _ if end == good.0 => good.1,
                    _ => self.eval(end, &step.at(end), None),
                };
                if self.holds(&e) {
                    return end;
                }
                bad = (end, e);
            }
        }
        let (mut a, mut b) = (good.0, bad.0);
        for _ in 0..400 {
            let z = 0.5 * (a + b);
            if b - a <= TIME_TOL || !(z > a && z < b) {
                break;
            }
            if self.holds(&self.eval(z, &step.at(z), None)) {
                a = z;
            } else {
                b = z;
            }
        }
        a
    }

    /// The first point of an accepted step where the phase no longer holds, with the last point before it where
    /// it does: candidates are the interior stages whose evaluation failed (`stage_fails`, confirmed on the dense
    /// output), the [`GAP_PROBES`] where a feature not in contact is below a line, and the step's end (`end`, the
    /// step's last stage). `None` if the phase holds throughout.
    fn first_failure(
        &self,
        step: &DenseStep<DIM>,
        start: Eval<DIM>,
        end: Eval<DIM>,
        stage_fails: &[f64],
    ) -> (Option<(f64, Eval<DIM>)>, (f64, Eval<DIM>)) {
        let mut candidates = [0.0; STAGE_FAILS + GAP_PROBES.len()];
        let mut m = 0;
        for &t in stage_fails {
            candidates[m] = t;
            m += 1;
        }
        if self.lines.iter().any(|pl| !pl.watched.is_empty()) {
            for p in GAP_PROBES {
                let t = step.t0 + p * step.h;
                if self.clearance(t, &step.at(t)).dip.is_some() {
                    candidates[m] = t;
                    m += 1;
                }
            }
        }
        let candidates = &mut candidates[..m];
        candidates.sort_by(f64::total_cmp);
        let mut good = (step.t0, start);
        for &t in candidates.iter() {
            if t <= good.0 {
                continue;
            }
            let e = self.eval(t, &step.at(t), None);
            if !self.holds(&e) {
                return (Some((t, e)), good);
            }
            good = (t, e);
        }
        if self.holds(&end) {
            (None, (step.t1(), end))
        } else {
            (Some((step.t1(), end)), good)
        }
    }

    /// Integrates from the phase's start with first step size `h0` until the first event or `t_end`, or until
    /// `budget` right-hand sides are spent.
    pub fn run(&self, h0: f64, t_end: f64, budget: usize) -> PhaseResult {
        let sc = self.scene;
        let tol = {
            // The friction works (J) get the position tolerance times the force scale, the work a position error of
            // `atol` makes under the scene's typical force; the motion's components get `atol` itself.
            let t = sc.analytic.contact_tolerance;
            let mut tol = ode::Tolerances::<DIM>::from(t);
            tol.atol.rows_mut(6, DIM - 6).fill(t.atol * self.scale.force);
            tol
        };
        // The last right-hand side evaluated at the end of the step being tried (`attempt_end`): after an accepted
        // step, its stage at the new point (FSAL), which is also the end's probe and the next step's first stage
        // (the interpolant's stages, evaluated after it, lie inside the step). The interior stages where the
        // phase did not hold.
        let end_stage = Cell::new(self.start);
        let attempt_end = Cell::new(f64::INFINITY);
        let stage_fails = Cell::new(([0.0; STAGE_FAILS], 0usize));
        let f = |t: f64, y: &SVector<f64, DIM>| {
            let e = self.eval(t, y, None);
            if t < attempt_end.get() {
                if !self.holds(&e) {
                    let (mut fails, m) = stage_fails.get();
                    fails[m] = t;
                    stage_fails.set((fails, m + 1));
                }
            } else {
                end_stage.set(e);
            }
            e.deriv
        };
        let dt_sample = sc.analytic.sample_interval;
        let max_h = (10.0 * dt_sample).min(0.01);
        let mut y = self.y0;
        let (mut t, mut h) = (self.t0, h0);
        // Phases are short (the wedged damper: 2.5 steps, 5 samples on average): room for most at once.
        let mut steps = Vec::with_capacity(4);
        let (mut max_error, mut max_drift): (f64, f64) = (0.0, 0.0);
        let mut next_sample = (self.t0 / dt_sample).floor() * dt_sample + dt_sample;
        // The evaluation at (t, y).
        let mut here = self.start;
        let mut samples = Vec::with_capacity(8);
        samples.push(self.sample_of(t, &y, &here, &self.start_forces));
        let mut end = PhaseEnd::Duration;
        let mut guard = 0usize;
        let mut rejected = false;
        while t < t_end {
            // Checked before each attempt: a step costs 12 evaluations, an event location a few more.
            if self.evaluations.get() >= budget {
                end = PhaseEnd::BudgetExhausted;
                break;
            }
            guard += 1;
            if guard > 10_000_000 {
                end = PhaseEnd::Failed("more than 1e7 integration steps in one contact phase".into());
                break;
            }
            let hh = h.min(max_h).min(t_end - t);
            attempt_end.set(t + hh);
            stage_fails.set(([0.0; STAGE_FAILS], 0));
            let attempt = ode::try_step(&f, t, &y, &here.deriv, hh, &tol);
            h = attempt.next_h;
            if !attempt.next_h.is_finite() || hh < 1e-15 {
                // Fixed digits, not `present::number`: this layer is below `present` (lib.rs's table); a time to the ns.
                end = PhaseEnd::Failed(format!("step size underflow at t = {t:.9} s"));
                break;
            }
            let Some(step) = attempt.step else {
                rejected = true;
                continue;
            };
            // As DOP853 does: the step after a rejection does not grow (a failed growth is not tried again at once).
            if std::mem::take(&mut rejected) {
                h = h.min(hh);
            }
            max_error = max_error.max(attempt.error);
            let (fails, m) = stage_fails.get();
            let (hit, good) = self.first_failure(&step, here, end_stage.get(), &fails[..m]);
            let stop = hit.is_some();
            let t1 = match hit {
                None => step.t1(),
                Some(bad) => self.locate(&step, good, bad),
            };
            while next_sample <= t1 {
                samples.push(self.sample(next_sample, &step.at(next_sample)));
                next_sample += dt_sample;
            }
            t = t1;
            steps.push(step.head::<6>());
            if !stop {
                (y, here) = (attempt.end, good.1);
                max_drift = max_drift.max(here.drift);
                continue;
            }
            y = step.at(t1);
            max_drift = max_drift.max(self.drift_at(t, &y));
            // Which event: a touch (a gap crossing at the bad side) or a change of state.
            end = match self.clearance(t + TIME_TOL, &step.at(t + TIME_TOL)).dip {
                Some(Dip { line, feature, .. }) => {
                    let rate = feature_gap_at(&sc.body.shape, feature, &from_vector(&y), &sc.obstacles[line], t)
                        .map_or(0.0, |g| g.rate);
                    PhaseEnd::Touch { line, feature, rate }
                }
                None => PhaseEnd::Transition,
            };
            break;
        }
        if samples.last().is_none_or(|s| s.t < t) {
            samples.push(self.sample(t, &y));
        }
        PhaseResult {
            end,
            t,
            state: from_vector(&y),
            work: self.work_of(&y),
            segment: Segment { start: self.t0, end: t, steps },
            samples,
            max_error,
            max_drift,
            next_step: h,
            evaluations: self.evaluations.get(),
        }
    }

    /// Largest `|gN|` of a closed contact at `(t, y)`.
    fn drift_at(&self, t: f64, y: &SVector<f64, DIM>) -> f64 {
        let s = from_vector(y);
        let rot = s.rotation();
        let mut drift = 0.0_f64;
        for &(c, st) in &self.closed {
            let at = self.scene.obstacles[c.line].at_time(t);
            if let Some(k) = kinematics_on(self.scene, &s, &rot, &at, c.feature, tangential_of(st)) {
                drift = drift.max(k.frame.gap.abs());
            }
        }
        drift
    }
}
