//! The exact event-driven model: flight, event, impact map, flight, ...
//!
//! Between impacts the body is in free flight (`flight`); the next impact is the earliest closing contact of
//! any feature with any line (`events`); at the impact the contact frame gives `W_N`, `W_H` and
//! `G = [[A, B], [B, C]]`, the impact map ([`laws`]) gives the impulses, and the generalized velocity jumps by
//! `q'_E = q'_A + M^-1 (W_N Lambda_N + W_H Lambda_H)` (eq. (12) and (15) added).
//! Work grows with the number of events, not with simulated time: nothing is sampled on a grid unless the
//! scene asks for the paper's RK4 method.
//!
//! When impacts accumulate, or a feature touches a line at zero normal speed, the body goes on in persistent
//! contact (`persistent`) until every contact opens; impacts of other features during persistent contact,
//! and impacts of several features at once, are solved together (`joint`).

mod contact_loop;
pub(crate) mod events;
pub(crate) mod flight;
mod joint;
pub mod laws;
pub(crate) mod ode;
pub(crate) mod persistent;
pub(crate) mod root;

use nalgebra::{Vector2, Vector3};

use crate::geometry::proximity::{contact_frame, contact_frame_at, frame_at_time};
use crate::geometry::Line;
use crate::model::BodyState;
use crate::model::Feature;
use crate::model::{ContactLaw, FlightMethod, FrictionModel};
use crate::scene::limits::MAX_EVENTS;
use crate::scene::Scene;
use crate::trace::{
    ContactHistory, FinalState, ImpactNote, ImpactParts, ImpactRecord, Impulses, Settling, Termination,
};
use contact_loop::ContactPoint;
use flight::rk4_step;
use laws::resolve;

pub use flight::ballistic;
use persistent::{Closed, Segment};

/// Two contacts closer in time than this are reported as simultaneous (s).
pub const SIMULTANEOUS_TOL: f64 = 1e-9;

/// The body's motion: closed-form flight pieces and, in persistent contact, dense-output segments;
/// `state_at(t)` is exact in flight and within the integrator's tolerance in contact.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// `(t_start, state at t_start just after any impact)`, increasing in time; a flight piece lasts until the
    /// next piece or the next contact segment.
    pub pieces: Vec<(f64, BodyState)>,
    /// Persistent-contact segments, increasing in time.
    pub segments: Vec<Segment>,
    /// Where the motion ends (s): the run's end, or the accumulation point.
    pub end: f64,
    /// The scene's gravity (m/s^2), for the closed-form flight between pieces.
    pub gravity: nalgebra::Vector2<f64>,
}

impl Trajectory {
    /// State at time `t` (clamped to the run's span).
    pub fn state_at(&self, t: f64) -> BodyState {
        let t = t.clamp(0.0, self.end);
        let k = self.segments.partition_point(|s| s.end < t);
        let i = self.pieces.partition_point(|(t0, _)| *t0 <= t).saturating_sub(1);
        let (t0, s0) = self.pieces[i];
        match self.segments.get(k) {
            Some(seg) if seg.start <= t && t <= seg.end => seg.state_at(t),
            _ => ballistic(&s0, &self.gravity, t - t0),
        }
    }

    /// End of flight piece `k`: the next piece's start or the next contact segment's start.
    pub fn flight_end(&self, k: usize) -> f64 {
        let t0 = self.pieces[k].0;
        let next = self.pieces.get(k + 1).map_or(self.end, |p| p.0);
        let seg = self.segments.iter().find(|s| s.start >= t0).map_or(f64::INFINITY, |s| s.start);
        next.min(seg)
    }
}

/// Counters of the work done, and the accuracy reached in persistent contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunStats {
    /// Event searches started (one per flight segment).
    pub searches: usize,
    /// RK4 steps taken (RK4 flight only).
    pub rk4_steps: usize,
    /// Phases of persistent contact (one per set of contact states).
    pub contact_phases: usize,
    /// Accepted integrator steps in persistent contact.
    pub contact_steps: usize,
    /// Right-hand sides (contact kinematics and one solve of the contact mode each) evaluated in persistent
    /// contact: the integrator's stages, the event checks that need forces, the event location, the samples.
    pub contact_evaluations: usize,
    /// Largest local error estimate of an accepted step, relative to the tolerance (<= 1).
    pub contact_max_error: f64,
    /// Largest gap of a closed contact at a step end (m): the drift of the contact constraint.
    pub contact_max_drift: f64,
}

/// The result of one analytic run.
#[derive(Clone, Debug)]
pub struct AnalyticRun {
    /// The contact law the run was made with.
    pub law: ContactLaw,
    /// Impacts in time order.
    pub impacts: Vec<ImpactRecord>,
    /// Why the run stopped.
    pub termination: Termination,
    /// The state where it stopped, with its energies.
    pub final_state: FinalState,
    /// The motion, exact at any time of the run.
    pub trajectory: Trajectory,
    /// What the run cost: events, steps, evaluations.
    pub stats: RunStats,
    /// Persistent contact: phases, transitions, forces, friction work.
    pub contact: ContactHistory,
}

impl AnalyticRun {
    /// True when the run would be the same under `law`: the law enters the model through the impact maps
    /// (`EventLoop::impact`, `EventLoop::joint_impact`), each of which records an impact, and through the
    /// friction coefficient of persistent contact (0 for a frictionless law, the scene's `mu` otherwise).
    pub fn same_under(&self, law: &ContactLaw, scene_mu: f64) -> bool {
        let persistent_mu = |l: &ContactLaw| if l.friction == FrictionModel::None { 0.0 } else { scene_mu };
        self.impacts.is_empty() && persistent_mu(&self.law) == persistent_mu(law)
    }
}

/// Runs the scene with its own contact law.
pub fn simulate(scene: &Scene) -> AnalyticRun {
    simulate_with(scene, &scene.contact)
}

/// Runs the scene with contact law `law` (to compare laws on one scene).
pub fn simulate_with(scene: &Scene, law: &ContactLaw) -> AnalyticRun {
    // Persistent contact takes its friction coefficient from the scene: a frictionless law is frictionless there
    // too (a scene file with `friction = "none"` has mu = 0 already; this is for the laws table's variants).
    let frictionless;
    let scene = if law.friction == FrictionModel::None && scene.contact.mu != 0.0 {
        frictionless = Scene { contact: ContactLaw { mu: 0.0, ..scene.contact }, ..scene.clone() };
        &frictionless
    } else {
        scene
    };
    let mut run = EventLoop::new(scene, law);
    let termination = match scene.analytic.flight {
        FlightMethod::ClosedForm => run.closed_form(),
        FlightMethod::Rk4 => run.rk4(),
    };
    // The run's own end: the duration, or the last impact (an accumulation's extrapolated time lies beyond
    // what was integrated, and the trajectory is not extended into the persistent contact).
    let end = run.t;
    let final_state = FinalState::new(end, &run.state, &scene.body, &scene.gravity);
    run.history.extend_to(end);
    run.history.friction_work = run.work.clone();
    AnalyticRun {
        law: *law,
        impacts: run.impacts,
        termination,
        final_state,
        trajectory: Trajectory { pieces: run.pieces, segments: run.segments, end, gravity: scene.gravity },
        stats: run.stats,
        contact: run.history,
    }
}

struct EventLoop<'a> {
    scene: &'a Scene,
    law: &'a ContactLaw,
    t: f64,
    state: BodyState,
    impacts: Vec<ImpactRecord>,
    pieces: Vec<(f64, BodyState)>,
    stats: RunStats,
    /// `(line, feature)` of each contact of the last impact.
    anchors: Vec<(usize, Feature)>,
    /// Contacts in persistent contact now.
    closed: Vec<Closed>,
    /// Friction work per obstacle in persistent contact so far (J).
    work: Vec<f64>,
    history: ContactHistory,
    segments: Vec<Segment>,
}

impl<'a> EventLoop<'a> {
    fn new(scene: &'a Scene, law: &'a ContactLaw) -> Self {
        let s = scene.initial_state();
        EventLoop {
            scene,
            law,
            t: 0.0,
            state: s,
            impacts: Vec::new(),
            pieces: vec![(0.0, s)],
            stats: RunStats::default(),
            anchors: Vec::new(),
            closed: Vec::new(),
            work: vec![0.0; scene.obstacles.len()],
            history: ContactHistory::new(scene.obstacles.len()),
            segments: Vec::new(),
        }
    }

    fn closed_form(&mut self) -> Termination {
        let sc = self.scene;
        if sc.analytic.persistent_contact {
            self.closed = persistent::touching(sc, 0.0, &self.state);
        }
        // Events that do not move time on: a few are legitimate (a contact closing and opening at one instant), an
        // unbounded run of them is a scene whose settings contradict each other (e.g. a zeno_speed above the
        // impact speeds, so every impact is a touch that opens at once).
        let (mut last, mut idle) = ((self.t, self.impacts.len()), 0usize);
        loop {
            if self.impacts.len() >= sc.analytic.max_impacts {
                return Termination::ImpactLimit { t: self.t, limit: sc.analytic.max_impacts };
            }
            // Impacts at one instant are bounded by max_impacts; touches and contact phases are not.
            if self.t > last.0 || self.impacts.len() > last.1 {
                (last, idle) = ((self.t, self.impacts.len()), 0);
            } else {
                idle += 1;
                if idle > MAX_IDLE_EVENTS {
                    return Termination::SearchFailed {
                        t: self.t,
                        detail: format!(
                            "no progress: {MAX_IDLE_EVENTS} events at t = {} s without time advancing or an impact (is zeno_speed = {} m/s above the scene's impact speeds?)",
                            self.t, sc.analytic.zeno_speed
                        ),
                    };
                }
            }
            if !self.closed.is_empty() {
                if let Some(end) = self.persistent() {
                    return end;
                }
            }
            if let Some(end) = self.events_spent() {
                return end;
            }
            self.stats.searches += 1;
            let horizon = sc.duration - self.t;
            let (body, lines, gravity) = (&sc.body, &sc.obstacles, &sc.gravity);
            let contacts =
                match events::first_contacts(body, lines, self.t, &self.state, gravity, horizon, &self.anchors) {
                    Ok(c) => c,
                    Err(e) => return Termination::SearchFailed { t: self.t, detail: format!("{e:?}") },
                };
            let Some(first) = contacts.first().copied() else {
                self.state = ballistic(&self.state, &sc.gravity, horizon);
                self.t = sc.duration;
                return Termination::Duration { t: sc.duration };
            };
            self.state = ballistic(&self.state, &sc.gravity, first.tau);
            self.t += first.tau;
            let together = self.together(&contacts, first.tau);
            // A touch at (nearly) zero normal speed closes a persistent contact rather than an impact.
            if sc.analytic.persistent_contact {
                let touching = persistent::touching(sc, self.t, &self.state);
                if !touching.is_empty()
                    && together.iter().all(|c| touching.iter().any(|t| t.line == c.line && t.feature == c.feature))
                {
                    self.pieces.push((self.t, self.state));
                    self.closed = touching;
                    continue;
                }
            }
            let end = if together.len() > 1 {
                self.joint_impact(&together)
            } else {
                self.impact(first.line, Some(first.feature), Vec::new())
            };
            if let Some(end) = end {
                return end;
            }
            if sc.analytic.persistent_contact {
                self.closed = persistent::touching(sc, self.t, &self.state);
            }
        }
    }

    /// The run's end when its events (flight searches and contact phases) reach [`MAX_EVENTS`].
    fn events_spent(&self) -> Option<Termination> {
        (self.stats.searches + self.stats.contact_phases >= MAX_EVENTS).then_some(Termination::BudgetExhausted {
            t: self.t,
            budget: crate::trace::Budget::Events,
            limit: MAX_EVENTS,
        })
    }

    /// Contacts that close together with the first, at distinct body points: within [`SIMULTANEOUS_TOL`] in
    /// time, or already within [`events::GAP_TOL`] of their line and closing when the first touches (a slow
    /// approach turns round-off in the gaps into time differences larger than any time tolerance).
    fn together(&self, contacts: &[events::Contact], tau: f64) -> Vec<ContactPoint> {
        let sc = self.scene;
        let u = |st: &BodyState, c: &events::Contact| st.rotation().inverse() * (-sc.obstacles[c.line].normal);
        let touching_now = |c: &events::Contact| {
            crate::geometry::proximity::feature_gap_at(
                &sc.body.shape,
                c.feature,
                &self.state,
                &sc.obstacles[c.line],
                self.t,
            )
            .is_some_and(|g| g.gap <= events::GAP_TOL && g.rate < 0.0)
        };
        let mut together: Vec<ContactPoint> = Vec::new();
        for c in contacts.iter().filter(|c| c.tau - tau < SIMULTANEOUS_TOL || touching_now(c)) {
            let Some(p) = sc.body.shape.feature_point(c.feature, u(&self.state, c)) else { continue };
            if !together.iter().any(|q| q.line == c.line && (q.body_point - p).norm() < 1e-9) {
                together.push(ContactPoint { line: c.line, feature: c.feature, body_point: p });
            }
        }
        together
    }

    fn rk4(&mut self) -> Termination {
        let sc = self.scene;
        let h = sc.analytic.rk4_step;
        let gap = |s: &BodyState, line: &Line, t: f64| contact_frame(&sc.body.shape, s, &line.snapshot(t)).1.gap;
        self.stats.searches += 1;
        while self.t < sc.duration {
            if self.impacts.len() >= sc.analytic.max_impacts {
                return Termination::ImpactLimit { t: self.t, limit: sc.analytic.max_impacts };
            }
            let step = h.min(sc.duration - self.t);
            let next = rk4_step(&self.state, &sc.gravity, step);
            self.stats.rk4_steps += 1;
            // Sampled detection: a line is hit where the gap is negative at the end of a step.
            let mut hit: Option<(f64, usize)> = None;
            for (li, line) in sc.obstacles.iter().enumerate() {
                if gap(&next, line, self.t + step) >= 0.0 {
                    continue;
                }
                let (mut lo, mut hi) = (0.0, step);
                while hi - lo > events::TIME_TOL {
                    let mid = 0.5 * (lo + hi);
                    if gap(&rk4_step(&self.state, &sc.gravity, mid), line, self.t + mid) < 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                if hit.is_none_or(|(t, _)| lo < t) {
                    hit = Some((lo, li));
                }
            }
            match hit {
                Some((tau, li)) => {
                    self.state = rk4_step(&self.state, &sc.gravity, tau);
                    self.t += tau;
                    self.stats.rk4_steps += 1;
                    if let Some(end) = self.impact(li, None, Vec::new()) {
                        return end;
                    }
                }
                None => {
                    self.state = next;
                    self.t += step;
                }
            }
        }
        Termination::Duration { t: sc.duration }
    }

    /// Resolves an impact on line `li` at the current state; returns a termination if impacts accumulate.
    /// `simultaneous` names contacts that closed at the same time but are resolved separately.
    fn impact(&mut self, li: usize, feature: Option<Feature>, simultaneous: Vec<String>) -> Option<Termination> {
        let sc = self.scene;
        let line = &sc.obstacles[li];
        let (support_feature, support_frame) = contact_frame_at(&sc.body.shape, &self.state, line, self.t);
        // The feature the search tracked; its point where it still answers, else the support point.
        let u = self.state.rotation().inverse() * (-line.normal);
        let (feature, frame) = match feature.and_then(|f| sc.body.shape.feature_point(f, u).map(|p| (f, p))) {
            Some((f, p)) => (f, frame_at_time(&self.state, line, &p, self.t)),
            None => (support_feature, support_frame),
        };
        let m_inv = sc.body.inverse_mass_matrix();
        let g = frame.delassus(&m_inv);
        let qdot_a = self.state.qdot();
        let approach = frame.relative_velocity(&qdot_a);
        let out = resolve(self.law, &g, &approach);
        if out.notes.contains(&ImpactNote::PathDoesNotEnd) {
            return Some(Termination::Inadmissible {
                t: self.t,
                detail: format!(
                    "the Darboux-Keller impulse path does not end (G not positive definite in f64) at the impact on \
                     '{}'",
                    sc.obstacles[li].name
                ),
            });
        }
        let total = out.total();
        let qdot_e: Vector3<f64> = qdot_a + m_inv * (frame.w_n() * total.x + frame.w_h() * total.y);
        let t_a = sc.body.kinetic_energy(&self.state);
        self.state = self.state.with_qdot(&qdot_e);
        // The work a moving platform does on the body in the impact, Lambda . (n . z', t . z'), is not dissipation:
        // take it off so that T_E - T_A - W_platform = 1/2 Lambda . (g'_A + g'_E) holds for moving lines too.
        let pv = frame.platform_velocity;
        let t_e = sc.body.kinetic_energy(&self.state)
            - total.dot(&Vector2::new(frame.normal.dot(&pv), frame.tangent.dot(&pv)));
        let velocity_e = frame.relative_velocity(&qdot_e);

        let mut notes = out.notes.clone();
        if !simultaneous.is_empty() {
            notes.push(ImpactNote::SimultaneousAsSingle { others: simultaneous });
        }
        self.impacts.push(ImpactRecord::new(ImpactParts {
            t: self.t,
            line,
            obstacle_index: li,
            point: frame.point,
            approach,
            after: velocity_e,
            impulses: Impulses::Split { compression: out.compression, expansion: out.expansion },
            delta_energy: out.delta_energy(&approach),
            delta_energy_velocities: t_e - t_a,
            regime: out.regime,
            notes,
            feature: vec![feature],
            abc: Some([g[(0, 0)], g[(0, 1)], g[(1, 1)]]),
        }));
        self.pieces.push((self.t, self.state));
        self.anchors = vec![(li, feature)];
        self.accumulation(li, velocity_e.x)
    }

    /// Detects an accumulation of impacts on line `li` after an impact that left normal velocity `g_ne`, and
    /// stops runs the impact law has made inadmissible. With persistent contact the accumulation is recorded
    /// ([`Settling`]) and the run goes on in contact; without, it ends the run.
    fn accumulation(&mut self, li: usize, g_ne: f64) -> Option<Termination> {
        let sc = self.scene;
        let s = &self.state;
        // Energy scale of the scene: initial kinetic energy plus the potential energy of falling one body size.
        let b = &sc.body;
        let scale = b.kinetic_energy(&sc.initial) + b.mass * sc.gravity.norm() * (b.shape.bounding_radius() + 1.0);
        let kinetic = b.kinetic_energy(s);
        if !(kinetic.is_finite() && s.position.coords.iter().all(|x| x.is_finite()) && kinetic < 1e6 * scale) {
            return Some(Termination::Inadmissible {
                t: self.t,
                // Fixed digits, not `present::number`: this layer is below `present` (lib.rs's table).
                detail: format!(
                    "runaway: kinetic energy {kinetic:.3e} J, more than 1e6 times the scene's energy scale {scale:.3e} J, \
                     fed by a flagged energy-gaining impact law"
                ),
            });
        }
        if g_ne <= -sc.analytic.zeno_speed {
            return Some(Termination::Inadmissible {
                t: self.t,
                detail: format!(
                    "the impact left the contact on '{}' closing (gN'_E = {g_ne:.6e} m/s): the assumed regime is not \
                     admissible here",
                    sc.obstacles[li].name
                ),
            });
        }
        if g_ne >= sc.analytic.zeno_speed {
            return None;
        }
        // Estimate the accumulation point from the last two intervals on this line: for bounces that shrink
        // by a constant ratio r, the remaining flights sum to dt_k r / (1 - r).
        let times: Vec<f64> = self.impacts.iter().rev().take_while(|i| i.obstacle_index == li).map(|i| i.t).collect();
        let (ratio, t_acc) = if times.len() >= 3 {
            let (d1, d0) = (times[0] - times[1], times[1] - times[2]);
            let r = d1 / d0;
            if r > 0.0 && r < 1.0 {
                (r, times[0] + d1 * r / (1.0 - r))
            } else {
                (0.0, times[0])
            }
        } else {
            (0.0, self.t)
        };
        if sc.analytic.persistent_contact && sc.flight_closed_form() {
            self.history.settlings.push(Settling {
                obstacle: sc.obstacles[li].name.clone(),
                t_last_impact: self.t,
                t_accumulation: t_acc,
                ratio,
                impacts: times.len(),
            });
            return None;
        }
        Some(Termination::Accumulation {
            t: t_acc,
            obstacle: sc.obstacles[li].name.clone(),
            last_impact: self.t,
            ratio,
            // Fixed digits, not `present::number`: this layer is below `present` (lib.rs's table).
            detail: format!(
                "post-impact normal velocity {g_ne:.3e} m/s < zeno_speed {:.1e} m/s after {} impacts on it; the \
                 exact run ends here: {}",
                sc.analytic.zeno_speed,
                times.len(),
                if sc.analytic.persistent_contact {
                    "persistent contact needs closed-form flight (analytic.flight)"
                } else {
                    "persistent contact is off (analytic.persistent_contact = false)"
                }
            ),
        })
    }
}

/// Most consecutive events at one instant before the event loop stops as making no progress.
pub const MAX_IDLE_EVENTS: usize = 1000;
