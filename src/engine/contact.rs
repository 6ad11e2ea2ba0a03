//! Persistent contact on the engine side: phases, transitions, force samples and friction work per obstacle,
//! from rapier's contact impulses (the vocabulary is [`crate::trace::contact`]).
//!
//! # Definition of persistent contact
//!
//! A step is *in contact* with an obstacle when its summed normal impulse on the pair is positive (the
//! trigger of [`super::detect`]). A *contact window* is a run of consecutive steps in contact. A window is
//! **persistent contact** once it lasts `engine.max_impact_steps` steps: exactly the window that the impact
//! detector caps ("persistent contact is not an impact"), so an impact and a persistent contact never
//! describe the same window differently. The persistent contact starts at the start of the window's first
//! step (not when the threshold is reached: the window's first steps are buffered and replayed), and opens
//! (an `open` transition) at the start of the first step without normal impulse. A window that ends before
//! the threshold was an impact and leaves no phase, sample or friction work.
//!
//! # Per step, per obstacle (step from `t0` to `t1 = t0 + dt`)
//!
//! - normal force `lambda_N` = sum of the normal impulses / dt, tangential force `lambda_H` = sum of the
//!   tangential impulses on the body along the line's `tangent` / dt;
//! - slip velocity `gH'` = the tangential velocity of the body's contact points at `t1` relative to the line,
//!   normal-impulse-weighted mean over the solver contacts. "Relative to the line" means relative to the
//!   velocity rapier gave the line over the step that ends at that instant (for a moving line the chord
//!   velocity `(d(t1) - d(t0)) / dt`): the body's velocity after a symplectic step is its velocity over that
//!   step, and the chord is what the contact constraint makes a sticking contact follow. The exact `d'(t1)`
//!   would differ from it by half a step of the line's acceleration and show a box sticking on a vibrating
//!   line as slipping;
//! - mode: `stick` when `|gH'| < engine.stick_speed`, else `slip+` / `slip-` by its sign. No filtering: every
//!   step's mode counts, so chatter around the threshold shows as transitions. A mode change is placed at `t1`
//!   of the first step that shows the new mode (the sample time at which it is first observed), so a stop is
//!   reported up to one step late;
//! - friction work = sum over the solver contacts of the tangential impulse times the mean of the contact
//!   point's slip velocity at `t0` and at `t1`, each instant's slip taken against the line velocity of the
//!   step that ends there (at `t0` the previous step's, `d'(0)` before the first). The impulse acts through the
//!   whole step while the velocity changes: for a sliding translation with a constant force the velocity is
//!   linear in time, and the mean is then exact (`Lambda_H (v0 + v1) / 2 = m (v1 - v0)(v1 + v0) / 2`, the
//!   kinetic energy the friction takes, also in the step where the slip stops); the end value alone would book
//!   no work in that step and the start value too much. Pairing `t0` with the current step's line velocity
//!   instead would book `-m (u_k - u_(k-1))^2 / 2` per step on a contact that sticks to an accelerating line
//!   (-1.25 mJ over 2 s on the vibrating platform of `tests/it/engine_contact.rs`, where it now books none).
//!   Accumulated per obstacle over its persistent contacts (`friction_work`, and each sample's cumulative
//!   `friction_work`).
//!
//! Samples are recorded only while in persistent contact and only with `record_samples`; phases,
//! transitions and friction work are always computed. The hot path (no samples) buffers at most
//! `max_impact_steps` small records per obstacle in storage allocated once, and allocates only at mode
//! changes (the phase and transition records).

use super::detect::StepContact;
use crate::geometry::Line;
use crate::trace::{ContactHistory, ContactMode, ContactSample};

/// Steps of a window buffered without reallocation (longer `max_impact_steps` grow the buffer once).
const BUFFER_CAPACITY: usize = 4096;

/// One step in contact, reduced to what the history needs.
#[derive(Clone, Copy, Debug)]
struct Step {
    t0: f64,
    t1: f64,
    mode: ContactMode,
    normal_force: f64,
    tangential_force: f64,
    slip: f64,
    work: f64,
}

/// One obstacle's contact state.
struct Track {
    /// Consecutive steps in contact so far.
    run: usize,
    /// The current window has become persistent contact.
    persistent: bool,
    /// Mode of the open phase, while persistent.
    mode: Option<ContactMode>,
    /// The current window's steps until it becomes persistent.
    pending: Vec<Step>,
}

/// Builds the run's [`ContactHistory`] step by step.
pub struct ContactTracker<'a> {
    lines: &'a [Line],
    dt: f64,
    stick_speed: f64,
    frictionless: bool,
    max_steps: usize,
    record_samples: bool,
    tracks: Vec<Track>,
    history: ContactHistory,
}

impl<'a> ContactTracker<'a> {
    /// A tracker for `lines`, with the engine's step `dt`, the stick threshold `stick_speed` (m/s) and the
    /// persistence threshold `max_steps` (steps); samples are kept only with `record_samples`.
    /// `frictionless`: the engine is given `mu = 0`, so a closed contact is [`ContactMode::Frictionless`] (it
    /// neither sticks nor slips).
    pub fn new(
        lines: &'a [Line],
        dt: f64,
        (stick_speed, frictionless): (f64, bool),
        max_steps: usize,
        record_samples: bool,
    ) -> Self {
        let tracks = lines
            .iter()
            .map(|_| Track {
                run: 0,
                persistent: false,
                mode: None,
                pending: Vec::with_capacity(max_steps.min(BUFFER_CAPACITY)),
            })
            .collect();
        ContactTracker {
            lines,
            dt,
            stick_speed,
            frictionless,
            max_steps: max_steps.max(1),
            record_samples,
            tracks,
            history: ContactHistory::new(lines.len()),
        }
    }

    /// Feeds the step from `t0` to `t1` on obstacle `i` with contact `c`.
    #[inline]
    pub fn feed(&mut self, i: usize, t0: f64, t1: f64, c: &StepContact) {
        if !c.active() {
            let track = &mut self.tracks[i];
            if track.run > 0 {
                if track.persistent {
                    self.history.leave(t0, &self.lines[i].name, i);
                }
                let track = &mut self.tracks[i];
                track.run = 0;
                track.persistent = false;
                track.mode = None;
                track.pending.clear();
            }
            return;
        }
        let slip = c.weighted_slip / c.impulse;
        let mode = match () {
            _ if self.frictionless => ContactMode::Frictionless,
            _ if slip.abs() < self.stick_speed => ContactMode::Stick,
            _ => ContactMode::slip(slip),
        };
        let step = Step {
            t0,
            t1,
            mode,
            normal_force: c.lambda_n / self.dt,
            tangential_force: c.lambda_h / self.dt,
            slip,
            work: c.friction_work,
        };
        let track = &mut self.tracks[i];
        track.run += 1;
        if track.persistent {
            self.apply(i, &step);
        } else if track.run >= self.max_steps {
            let pending = std::mem::take(&mut self.tracks[i].pending);
            for s in pending.iter().chain(std::iter::once(&step)) {
                self.apply(i, s);
            }
            let track = &mut self.tracks[i];
            track.pending = pending;
            track.pending.clear();
            track.persistent = true;
        } else {
            track.pending.push(step);
        }
    }

    /// Books one step of persistent contact on obstacle `i`.
    fn apply(&mut self, i: usize, s: &Step) {
        let name = &self.lines[i].name;
        match self.tracks[i].mode {
            // The phase starts with the window's first step.
            None => self.history.enter(s.t0, name, i, s.mode),
            Some(m) if m != s.mode => self.history.enter(s.t1, name, i, s.mode),
            Some(_) => {}
        }
        self.tracks[i].mode = Some(s.mode);
        self.history.friction_work[i] += s.work;
        if self.record_samples {
            self.history.samples.push(ContactSample {
                t: s.t1,
                obstacle_index: i,
                normal_force: s.normal_force,
                tangential_force: s.tangential_force,
                slip_velocity: s.slip,
                friction_work: self.history.friction_work[i],
            });
        }
    }

    /// Ends the run at `t_end`: open phases are extended to it, windows not yet persistent are dropped, and
    /// phases, transitions and samples are put in time order (a window that became persistent late was
    /// replayed after other obstacles' later steps).
    pub fn finish(mut self, t_end: f64) -> ContactHistory {
        self.history.extend_to(t_end);
        let h = &mut self.history;
        h.phases.sort_by(|a, b| a.start.total_cmp(&b.start).then(a.obstacle_index.cmp(&b.obstacle_index)));
        h.transitions.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.obstacle_index.cmp(&b.obstacle_index)));
        h.samples.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.obstacle_index.cmp(&b.obstacle_index)));
        self.history
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point2, Vector2};

    use super::*;
    use crate::trace::TransitionKind;

    fn lines() -> Vec<Line> {
        let l = |name| Line::new(name, Point2::origin(), Vector2::x(), Point2::new(0.0, 1.0)).unwrap();
        vec![l("a"), l("b")]
    }

    /// A step in contact with slip velocity `slip` and friction work `work`.
    fn touching(slip: f64, work: f64) -> StepContact {
        StepContact {
            impulse: 2.0,
            lambda_n: 2.0,
            weighted_slip: 2.0 * slip,
            friction_work: work,
            ..Default::default()
        }
    }

    #[test]
    fn short_windows_are_impacts_and_long_ones_start_at_their_first_step() {
        let lines = lines();
        let dt = 0.5;
        let mut tr = ContactTracker::new(&lines, dt, (1e-3, false), 3, true);
        let t = |k: usize| k as f64 * dt;
        // Obstacle 0: a 2-step window (an impact), a gap, then 5 steps: slip, slip, stick, stick, stick.
        // Obstacle 1: 3 steps of stick from step 1 on, becoming persistent at step 3, before obstacle 0's.
        let a = [Some((1.0, -1.0)), Some((1.0, -1.0)), None, Some((1.0, -0.5)), Some((1.0, -0.5)), Some((0.0, 0.0))];
        let a = [&a[..], &[Some((0.0, 0.0)), Some((0.0, 0.0)), None]].concat();
        let b = [None, Some((0.0, 0.0)), Some((0.0, 0.0)), Some((0.0, 0.0)), None, None, None, None, None];
        for k in 0..a.len() {
            for (i, step) in [a[k], b[k]].into_iter().enumerate() {
                let c = step.map_or(StepContact::default(), |(slip, work)| touching(slip, work));
                tr.feed(i, t(k), t(k + 1), &c);
            }
        }
        let h = tr.finish(t(a.len()));
        let seen: Vec<_> = h.transitions.iter().map(|x| (x.t, x.obstacle_index, x.kind)).collect();
        println!("{seen:?}\n{:?}\n{:?}", h.phases, h.friction_work);
        assert_eq!(
            seen,
            [
                (0.5, 1, TransitionKind::Close),
                (1.5, 0, TransitionKind::Close),
                (2.0, 1, TransitionKind::Open),
                (3.0, 0, TransitionKind::SlipToStick),
                (4.0, 0, TransitionKind::Open),
            ]
        );
        // The impact window books nothing; the persistent one all its steps.
        assert_eq!(h.friction_work, [-1.0, 0.0]);
        assert_eq!((h.time_sliding(0), h.time_sticking(0), h.time_sticking(1)), (1.5, 1.0, 1.5));
        assert_eq!(h.samples.len(), 5 + 3);
        assert!(h.samples.windows(2).all(|w| w[0].t <= w[1].t));
        assert_eq!(h.samples.iter().filter(|s| s.obstacle_index == 0).map(|s| s.friction_work).next_back(), Some(-1.0));
    }
}
