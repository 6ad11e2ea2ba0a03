//! Persistent contact as both sides report it: phases per obstacle, their transitions, and force samples.
//!
//! A *contact* here is the body against one obstacle. Several touching points on one obstacle (a box lying
//! flat) are one contact: forces add up, the slip velocity is the force-weighted mean of the points', and the
//! contact sticks only while every closed point sticks. Impacts are not phases: they are [`super::ImpactRecord`]s.

use serde::{Deserialize, Serialize};

pub use crate::model::{ContactMode, TransitionKind};

/// An interval of persistent contact with one obstacle in one mode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactPhase {
    /// Name of the obstacle.
    pub obstacle: String,
    /// Index of the obstacle in the scene's list.
    pub obstacle_index: usize,
    /// The contact's mode during the phase.
    pub mode: ContactMode,
    /// Start of the phase (s).
    pub start: f64,
    /// End of the phase (s); for a phase still open, the time the run has advanced it to.
    pub end: f64,
}

/// One contact transition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactTransition {
    /// Time of the transition (s).
    pub t: f64,
    /// Name of the obstacle.
    pub obstacle: String,
    /// Index of the obstacle in the scene's list.
    pub obstacle_index: usize,
    /// What changed.
    pub kind: TransitionKind,
}

/// The state of one closed contact at one instant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactSample {
    /// Sample time (s).
    pub t: f64,
    /// Index of the obstacle in the scene's list.
    pub obstacle_index: usize,
    /// Normal contact force `lambda_N` (N), summed over the obstacle's points.
    pub normal_force: f64,
    /// Tangential contact force `lambda_H` along the line's direction (N).
    pub tangential_force: f64,
    /// Slip velocity `gH'` relative to the (possibly moving) line (m/s).
    pub slip_velocity: f64,
    /// Work done by the friction force on this obstacle since the start of the run (J, <= 0).
    pub friction_work: f64,
}

/// Where impacts on one obstacle accumulated and persistent contact began (analytic side).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settling {
    /// Name of the obstacle the impacts accumulated on.
    pub obstacle: String,
    /// The last impact resolved (s): persistent contact starts here.
    pub t_last_impact: f64,
    /// The accumulation point extrapolated from the last bounce intervals (s); for bounces shrinking by a
    /// constant ratio `r` it is `t_k + dt_k r / (1 - r)` exactly.
    pub t_accumulation: f64,
    /// The ratio of the last two bounce intervals (0 when fewer than three impacts on the obstacle).
    pub ratio: f64,
    /// Impacts on the obstacle in the run of bounces.
    pub impacts: usize,
}

/// Persistent contact over a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactHistory {
    /// Phases in time order (per obstacle, consecutive phases of one obstacle do not overlap).
    pub phases: Vec<ContactPhase>,
    /// Transitions in time order.
    pub transitions: Vec<ContactTransition>,
    /// Samples in time order; at each sample time one per closed contact.
    pub samples: Vec<ContactSample>,
    /// Friction work per obstacle over the whole run, persistent contact only (J), in scene order.
    pub friction_work: Vec<f64>,
    /// Problems met (a Painleve case).
    pub notes: Vec<super::ContactNote>,
    /// Accumulations of impacts that led into persistent contact.
    pub settlings: Vec<Settling>,
}

impl ContactHistory {
    /// An empty history for `obstacles` obstacles.
    pub fn new(obstacles: usize) -> Self {
        ContactHistory { friction_work: vec![0.0; obstacles], ..Default::default() }
    }

    /// Time spent on obstacle `i` in persistent contact, in modes accepted by `filter`.
    pub fn time_in(&self, i: usize, filter: impl Fn(ContactMode) -> bool) -> f64 {
        self.time_in_until(i, f64::INFINITY, filter)
    }

    /// [`Self::time_in`] up to time `until` (phases cut there): what a comparison that ends at `until` compares.
    pub fn time_in_until(&self, i: usize, until: f64, filter: impl Fn(ContactMode) -> bool) -> f64 {
        let spans = self.phases.iter().filter(|p| p.obstacle_index == i && filter(p.mode));
        spans.map(|p| (p.end.min(until) - p.start).max(0.0)).sum()
    }

    /// Time with at least one obstacle in persistent contact in a mode accepted by `filter`: the union of those
    /// phases over the obstacles (two obstacles in contact at once count that time once).
    pub fn time_in_any(&self, filter: impl Fn(ContactMode) -> bool) -> f64 {
        let mut spans: Vec<(f64, f64)> =
            self.phases.iter().filter(|p| filter(p.mode)).map(|p| (p.start, p.end.max(p.start))).collect();
        spans.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (mut total, mut open) = (0.0, None::<(f64, f64)>);
        for (a, b) in spans {
            open = match open {
                Some((s, e)) if a <= e => Some((s, e.max(b))),
                Some((s, e)) => {
                    total += e - s;
                    Some((a, b))
                }
                None => Some((a, b)),
            };
        }
        total + open.map_or(0.0, |(s, e)| e - s)
    }

    /// Time sticking on obstacle `i`.
    pub fn time_sticking(&self, i: usize) -> f64 {
        self.time_in(i, |m| m == ContactMode::Stick)
    }

    /// Time sliding on obstacle `i`.
    pub fn time_sliding(&self, i: usize) -> f64 {
        self.time_in(i, ContactMode::is_slip)
    }

    /// Time in frictionless contact on obstacle `i` (neither sticking nor sliding).
    pub fn time_frictionless(&self, i: usize) -> f64 {
        self.time_in(i, |m| m == ContactMode::Frictionless)
    }

    /// Total friction work over every obstacle (J).
    pub fn total_friction_work(&self) -> f64 {
        self.friction_work.iter().sum()
    }

    /// Cumulative friction work on every obstacle at time `t`, interpolated linearly between samples.
    pub fn friction_work_at(&self, t: f64) -> f64 {
        let obstacles = self.friction_work.len();
        (0..obstacles)
            .map(|i| {
                let series: Vec<(f64, f64)> =
                    self.samples.iter().filter(|s| s.obstacle_index == i).map(|s| (s.t, s.friction_work)).collect();
                interpolate(&series, t)
            })
            .sum()
    }

    /// Friction work per cycle of period `period` over the last `cycles` whole cycles before `end` (J per
    /// cycle, <= 0): the energy a vibrating platform's contact dissipates per cycle over those cycles.
    pub fn friction_work_per_cycle(&self, end: f64, period: f64, cycles: usize) -> f64 {
        let start = end - period * cycles as f64;
        (self.friction_work_at(end) - self.friction_work_at(start)) / cycles as f64
    }

    /// Puts obstacle `i` in `mode` at `t`: opens a phase (closing the previous one of it) and records the
    /// transition, `close` if the contact was open; a no-op if it is already in that mode.
    pub fn enter(&mut self, t: f64, obstacle: &str, i: usize, mode: ContactMode) {
        let previous = self.open_phase(i).map(|k| (k, self.phases[k].mode));
        let kind = match previous {
            None => Some(TransitionKind::Close),
            Some((_, m)) => TransitionKind::between(m, mode),
        };
        let Some(kind) = kind else { return };
        if let Some((k, _)) = previous {
            self.phases[k].end = t;
        }
        self.phases.push(ContactPhase { obstacle: obstacle.to_string(), obstacle_index: i, mode, start: t, end: t });
        self.transitions.push(ContactTransition { t, obstacle: obstacle.to_string(), obstacle_index: i, kind });
    }

    /// Closes the open phase of obstacle `i` at `t` with an `open` transition (no-op if none is open).
    pub fn leave(&mut self, t: f64, obstacle: &str, i: usize) {
        if let Some(k) = self.open_phase(i) {
            self.phases[k].end = t;
            self.transitions.push(ContactTransition {
                t,
                obstacle: obstacle.to_string(),
                obstacle_index: i,
                kind: TransitionKind::Open,
            });
        }
    }

    /// Extends every open phase to `t` (called as the run advances and at its end).
    pub fn extend_to(&mut self, t: f64) {
        let open: Vec<usize> = (0..self.friction_work.len()).filter_map(|i| self.open_phase(i)).collect();
        for k in open {
            self.phases[k].end = t;
        }
    }

    /// The index of obstacle `i`'s phase that is still open (its last one, unless an `open` transition
    /// followed it).
    fn open_phase(&self, i: usize) -> Option<usize> {
        let last = self.phases.iter().rposition(|p| p.obstacle_index == i)?;
        let opened = self
            .transitions
            .iter()
            .rev()
            .find(|tr| tr.obstacle_index == i)
            .is_some_and(|tr| tr.kind == TransitionKind::Open);
        (!opened).then_some(last)
    }
}

/// Persistent contact on one obstacle over a run, in totals.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObstacleContact {
    /// Name of the obstacle.
    pub obstacle: String,
    /// Time in persistent contact, any mode (s).
    pub time_in_contact: f64,
    /// Time sticking (s).
    pub time_sticking: f64,
    /// Time sliding, either direction (s).
    pub time_sliding: f64,
    /// Work of the friction force in persistent contact (J, <= 0 up to round-off: the engine's step sums can
    /// be a few 1e-13 J positive where nothing slips).
    pub friction_work: f64,
    /// Transitions of each kind, in [`TransitionKind::ALL`] order.
    pub transitions: [usize; 5],
}

/// The summary's view of a [`ContactHistory`]: totals per obstacle, phases and transitions (the force samples
/// go to the MCAP log and the report's figures instead).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactSummary {
    /// Totals per obstacle, in scene order.
    pub obstacles: Vec<ObstacleContact>,
    /// Every persistent-contact phase, in time order.
    pub phases: Vec<ContactPhase>,
    /// Every transition, in time order.
    pub transitions: Vec<ContactTransition>,
    /// Accumulations of impacts that led into persistent contact (analytic side).
    pub settlings: Vec<Settling>,
    /// Problems met (a Painleve case).
    pub notes: Vec<super::ContactNote>,
}

impl ContactSummary {
    /// Totals of `h` for obstacles named `names` (scene order).
    pub fn new(h: &ContactHistory, names: &[&str]) -> Self {
        let obstacles = names
            .iter()
            .enumerate()
            .map(|(i, name)| ObstacleContact {
                obstacle: name.to_string(),
                time_in_contact: h.time_in(i, |_| true),
                time_sticking: h.time_sticking(i),
                time_sliding: h.time_sliding(i),
                friction_work: h.friction_work.get(i).copied().unwrap_or(0.0),
                transitions: TransitionKind::ALL
                    .map(|k| h.transitions.iter().filter(|t| t.obstacle_index == i && t.kind == k).count()),
            })
            .collect();
        ContactSummary {
            obstacles,
            phases: h.phases.clone(),
            transitions: h.transitions.clone(),
            settlings: h.settlings.clone(),
            notes: h.notes.clone(),
        }
    }
}

/// Linear interpolation in a time series sorted by time; the end values outside it, 0 if empty.
pub fn interpolate(series: &[(f64, f64)], t: f64) -> f64 {
    match series {
        [] => 0.0,
        [(t0, v0), ..] if t <= *t0 => *v0,
        [.., (t1, v1)] if t >= *t1 => *v1,
        _ => {
            let k = series.partition_point(|(ti, _)| *ti <= t);
            let ((ta, va), (tb, vb)) = (series[k - 1], series[k]);
            if tb > ta {
                va + (vb - va) * (t - ta) / (tb - ta)
            } else {
                vb
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phases_and_transitions_follow_the_modes() {
        let mut h = ContactHistory::new(2);
        h.enter(0.0, "floor", 0, ContactMode::SlipPositive);
        h.enter(0.5, "floor", 0, ContactMode::SlipPositive); // no change
        h.enter(1.0, "floor", 0, ContactMode::Stick);
        h.leave(1.5, "floor", 0);
        h.enter(2.0, "floor", 0, ContactMode::SlipNegative);
        h.extend_to(3.0);
        let kinds: Vec<_> = h.transitions.iter().map(|t| t.kind).collect();
        println!("{kinds:?} {:?}", h.phases);
        assert_eq!(
            kinds,
            [TransitionKind::Close, TransitionKind::SlipToStick, TransitionKind::Open, TransitionKind::Close]
        );
        assert_eq!(h.time_sliding(0), 2.0);
        // A second obstacle in contact over [2.5, 3.5]: the union counts [2.5, 3] once.
        h.enter(2.5, "wall", 1, ContactMode::Stick);
        h.leave(3.5, "wall", 1);
        println!("in contact on any obstacle: {}", h.time_in_any(|_| true));
        assert_eq!((h.time_in(0, |_| true) + h.time_in(1, |_| true), h.time_in_any(|_| true)), (3.5, 3.0));
        assert_eq!(h.time_in_any(|m| m == ContactMode::Stick), 1.5);
        assert_eq!(h.time_sticking(0), 0.5);
        assert!(h.open_phase(0).is_some() && h.open_phase(1).is_none(), "the floor's phase is open, the wall's closed");
    }

    #[test]
    fn work_per_cycle_interpolates_the_cumulative_work() {
        let mut h = ContactHistory::new(1);
        for k in 0..=100 {
            let t = k as f64 * 0.01;
            h.samples.push(ContactSample {
                t,
                obstacle_index: 0,
                normal_force: 1.0,
                tangential_force: 0.0,
                slip_velocity: 0.0,
                friction_work: -2.0 * t,
            });
        }
        let w = h.friction_work_per_cycle(1.0, 0.25, 2);
        println!("work per cycle {w}");
        assert!((w + 0.5).abs() < 1e-12);
    }
}
