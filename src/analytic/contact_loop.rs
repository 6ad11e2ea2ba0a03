//! The event loop in persistent contact: at every event the contact states are chosen anew
//! ([`persistent::choose`]), the velocity is made to satisfy them, and one phase ([`persistent::run_phase`]) runs to the next event;
//! a feature that reaches a line closes a contact, or is an impact solved together with the closed contacts.

use nalgebra::Point2;

use super::laws::complementarity::{State, Tangential};
use super::persistent::{self, Closed, ForceSample, PhaseEnd, PhaseResult};
use super::EventLoop;
use crate::model::Feature;
use crate::scene::limits::MAX_CONTACT_EVALUATIONS;
use crate::trace::{Budget, ContactNote, ContactSample, Termination};

/// Most consecutive phases that do not move time on before the run stops.
const MAX_STALLED_PHASES: usize = 16;

/// One contact of an impact: feature `feature` of the body, at body point `body_point`, on obstacle `line`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct ContactPoint {
    pub line: usize,
    pub feature: Feature,
    pub body_point: Point2<f64>,
}

/// A closed contact and the state chosen for it.
type ClosedState = (Closed, State);

/// What the loop does after a phase.
enum Next {
    /// Another phase, from the contacts closed now.
    Phase,
    /// Every contact opened: flight resumes.
    Flight,
    /// The run ends.
    End(Termination),
}

impl EventLoop<'_> {
    /// Persistent contact from the current state until every contact opens (`None`: flight resumes) or the
    /// run ends.
    pub(super) fn persistent(&mut self) -> Option<Termination> {
        let sc = self.scene;
        let mut stalled = 0;
        // The integrator's step size carries over from phase to phase.
        let mut first_step = sc.analytic.sample_interval.min(1e-3);
        loop {
            if self.t >= sc.duration {
                return Some(Termination::Duration { t: sc.duration });
            }
            if let Some(end) = self.events_spent() {
                return Some(end);
            }
            let kept = match self.choose_states() {
                Ok(kept) if kept.is_empty() => return None,
                Ok(kept) => kept,
                Err(end) => return Some(end),
            };
            let t0 = self.t;
            let end = match self.run_phase(kept, &mut first_step) {
                Ok(end) => end,
                Err(end) => return Some(end),
            };
            stalled = if self.t - t0 < 1e-12 { stalled + 1 } else { 0 };
            if stalled > MAX_STALLED_PHASES {
                return Some(Termination::SearchFailed {
                    t: self.t,
                    detail: "persistent contact: the contact states keep changing without time advancing".into(),
                });
            }
            match self.after_phase(end) {
                Next::Phase => {}
                Next::Flight => return None,
                Next::End(end) => return Some(end),
            }
        }
    }

    /// Chooses the states of the closed contacts, records each obstacle's mode, and keeps the contacts that stay
    /// closed (none: every contact opened, and flight resumes from here).
    fn choose_states(&mut self) -> Result<Vec<ClosedState>, Termination> {
        let sc = self.scene;
        let states = persistent::choose(sc, self.t, &self.state, &self.closed).map_err(|detail| {
            self.history.notes.push(ContactNote::Painleve { t: self.t, detail: detail.clone() });
            Termination::Painleve { t: self.t, detail }
        })?;
        let pairs: Vec<ClosedState> = self.closed.iter().copied().zip(states).collect();
        for (li, line) in sc.obstacles.iter().enumerate() {
            match persistent::obstacle_mode(&pairs, li, sc.contact.mu == 0.0) {
                Some(mode) => self.history.enter(self.t, &line.name, li, mode),
                None => self.history.leave(self.t, &line.name, li),
            }
        }
        let kept: Vec<ClosedState> = pairs.into_iter().filter(|(_, s)| *s != State::Open).collect();
        if kept.is_empty() {
            self.anchors = self.closed.iter().map(|c| (c.line, c.feature)).collect();
            self.closed.clear();
            self.pieces.push((self.t, self.state));
        } else {
            self.closed = kept.iter().map(|(c, _)| *c).collect();
        }
        Ok(kept)
    }

    /// Makes the velocity satisfy the states' equalities, runs one phase of them, and takes over its end state,
    /// friction work, samples and counters; `step` is the first step size to try, and then the next one.
    fn run_phase(&mut self, kept: Vec<ClosedState>, step: &mut f64) -> Result<PhaseEnd, Termination> {
        let sc = self.scene;
        // Remove the round-off (or the last bounce's zeno-speed remnant) that violates the equalities; a slip
        // that just starts from rest is held at zero for the projection too.
        let held: Vec<ClosedState> = kept
            .iter()
            .map(|&(c, s)| match s {
                State::Slip(d) if d != 0.0 => {
                    let slip = persistent::kinematics(sc, self.t, &self.state, c, Tangential::Free)
                        .map_or(0.0, |k| k.velocity.y);
                    (c, if slip.abs() <= persistent::SLIP_TOL { State::Stick } else { s })
                }
                _ => (c, s),
            })
            .collect();
        self.state = persistent::project_velocity(sc, self.t, &self.state, &held);
        let budget = MAX_CONTACT_EVALUATIONS.saturating_sub(self.stats.contact_evaluations);
        let PhaseResult { end, t, state, work, segment, samples, max_error, max_drift, next_step, evaluations } =
            persistent::run_phase(sc, kept, (self.t, &self.state), &self.work, *step, (sc.duration, budget))
                .map_err(|detail| Termination::SearchFailed { t: self.t, detail })?;
        *step = next_step;
        self.stats.contact_phases += 1;
        self.stats.contact_steps += segment.steps.len();
        self.stats.contact_evaluations += evaluations;
        self.stats.contact_max_error = self.stats.contact_max_error.max(max_error);
        self.stats.contact_max_drift = self.stats.contact_max_drift.max(max_drift);
        self.record_samples(&samples);
        (self.t, self.state, self.work) = (t, state, work);
        if !segment.steps.is_empty() {
            self.segments.push(segment);
        }
        self.history.extend_to(self.t);
        Ok(end)
    }

    /// What follows the end of a phase.
    fn after_phase(&mut self, end: PhaseEnd) -> Next {
        let sc = self.scene;
        match end {
            PhaseEnd::Duration => Next::End(Termination::Duration { t: sc.duration }),
            PhaseEnd::Transition => Next::Phase,
            PhaseEnd::Failed(detail) => Next::End(Termination::SearchFailed { t: self.t, detail }),
            PhaseEnd::BudgetExhausted => Next::End(Termination::BudgetExhausted {
                t: self.t,
                budget: Budget::ContactEvaluations,
                limit: MAX_CONTACT_EVALUATIONS,
            }),
            PhaseEnd::Touch { line, feature, rate } => {
                self.pieces.push((self.t, self.state));
                if rate > -sc.analytic.zeno_speed {
                    self.closed.push(Closed { line, feature });
                    return Next::Phase;
                }
                self.impact_in_contact(Closed { line, feature })
            }
        }
    }

    /// An impact of feature `new` while the other contacts are closed: solved together with them; the contacts
    /// that touch afterwards go on in persistent contact.
    fn impact_in_contact(&mut self, new: Closed) -> Next {
        let sc = self.scene;
        let u = self.state.rotation().inverse();
        let set: Vec<ContactPoint> = self
            .closed
            .iter()
            .chain([&new])
            .filter_map(|c| {
                let dir = u * (-sc.obstacles[c.line].normal);
                let body_point = sc.body.shape.feature_point(c.feature, dir)?;
                Some(ContactPoint { line: c.line, feature: c.feature, body_point })
            })
            .collect();
        if let Some(end) = self.joint_impact(&set) {
            return Next::End(end);
        }
        self.closed = persistent::touching(sc, self.t, &self.state);
        if !self.closed.is_empty() {
            return Next::Phase;
        }
        for (li, l) in sc.obstacles.iter().enumerate() {
            self.history.leave(self.t, &l.name, li);
        }
        Next::Flight
    }

    /// Adds a phase's samples to the history, one per obstacle in contact: forces summed, slip velocity
    /// normal-force weighted.
    fn record_samples(&mut self, samples: &[ForceSample]) {
        for sample in samples {
            for li in 0..self.scene.obstacles.len() {
                let mut mine = self.closed.iter().zip(&sample.forces).filter(|(c, _)| c.line == li).map(|(_, f)| f);
                let Some(first) = mine.next() else { continue };
                let (mut n, mut h, mut weighted, mut plain, mut count) =
                    (first.lambda_n, first.lambda_h, first.lambda_n * first.slip, first.slip, 1.0);
                for f in mine {
                    n += f.lambda_n;
                    h += f.lambda_h;
                    weighted += f.lambda_n * f.slip;
                    plain += f.slip;
                    count += 1.0;
                }
                self.history.samples.push(ContactSample {
                    t: sample.t,
                    obstacle_index: li,
                    normal_force: n,
                    tangential_force: h,
                    slip_velocity: if n > 0.0 { weighted / n } else { plain / count },
                    friction_work: sample.work[li],
                });
            }
        }
    }
}
