//! Each side's states on the logging grid.
//!
//! The analytic side is exact at any time, so it is sampled at `k / rate` for `k = 0, 1, ...` up to the end of
//! its run. The engine side exists only at its steps: its initial state and the state after each step are
//! decimated to the rate (a step is kept when it is the first at or after the next grid time), each logged at
//! its own time; at a rate above `1 / dt` every step is kept. A sample's gaps are computed from its pose when read
//! (the log reads those of the logged lines only, the near ones, `sides::Reach`): for an engine the same function
//! of the same pose and line position as the engine's own.

use std::sync::Arc;

use crate::analytic::Trajectory;
use crate::scene::Scene;
use crate::trace::{GapGeometry, StateSample};

use super::messages::time_ns;

/// Grid times within this fraction of a period count as on the grid (absorbs rounding of `k dt`).
const GRID_TOL: f64 = 1e-6;

/// Number of samples logged for an analytic run ending at `end` (s): `floor(end rate) + 1`.
pub fn analytic_count(end: f64, rate: f64) -> usize {
    (end * rate + GRID_TOL).floor().max(0.0) as usize + 1
}

/// Keeps the first time at or after each grid time `k / rate`.
#[derive(Clone, Copy, Debug)]
pub struct Decimator {
    rate: f64,
    next: f64,
}

impl Decimator {
    pub fn new(rate: f64) -> Decimator {
        Decimator { rate, next: 0.0 }
    }

    /// Whether to keep a sample at time `t` (times must be fed in increasing order).
    pub fn keep(&mut self, t: f64) -> bool {
        let g = t * self.rate;
        if g >= self.next - GRID_TOL {
            self.next = (g + GRID_TOL).floor() + 1.0;
            true
        } else {
            false
        }
    }
}

enum Source<'a> {
    Analytic {
        trajectory: &'a Trajectory,
        count: usize,
    },
    /// Candidate `j`: 0 is the initial state (`initial`), `j > 0` the state after step `j` (`samples[j - 1]`).
    Engine {
        samples: &'a [StateSample],
        decimator: Decimator,
        initial: StateSample,
    },
}

/// Walks one side's logged samples in time order, computing each only when asked.
pub struct Sampler<'a> {
    scene: &'a Scene,
    /// The scene's shape and lines, for the gaps of the analytic samples.
    geometry: Arc<GapGeometry>,
    source: Source<'a>,
    rate: f64,
    /// Analytic: next grid index. Engine: next candidate kept, if any.
    next: Option<usize>,
    /// The analytic sample last computed.
    current: StateSample,
}

impl<'a> Sampler<'a> {
    pub fn analytic(scene: &'a Scene, trajectory: &'a Trajectory, rate: f64) -> Sampler<'a> {
        let count = analytic_count(trajectory.end, rate);
        Sampler {
            scene,
            geometry: GapGeometry::of(scene),
            source: Source::Analytic { trajectory, count },
            rate,
            next: Some(0),
            current: StateSample::default(),
        }
    }

    pub fn engine(scene: &'a Scene, samples: &'a [StateSample], rate: f64) -> Sampler<'a> {
        let geometry = GapGeometry::of(scene);
        // The engine starts from the scene's initial state.
        let initial = StateSample::new(scene, Some(&geometry), 0.0, scene.initial_state());
        let mut s = Sampler {
            scene,
            geometry,
            source: Source::Engine { samples, decimator: Decimator::new(rate), initial },
            rate,
            next: None,
            current: StateSample::default(),
        };
        s.next = s.find_engine(0);
        s
    }

    fn engine_time(samples: &[StateSample], j: usize) -> f64 {
        if j == 0 {
            0.0
        } else {
            samples[j - 1].t
        }
    }

    /// The first kept engine candidate at or after `from`.
    fn find_engine(&mut self, from: usize) -> Option<usize> {
        let Source::Engine { samples, decimator, .. } = &mut self.source else { return None };
        (from..=samples.len()).find(|&j| decimator.keep(Self::engine_time(samples, j)))
    }

    /// Log time (ns) of the next sample, if any.
    pub fn peek_ns(&self) -> Option<u64> {
        let j = self.next?;
        Some(match &self.source {
            Source::Analytic { .. } => time_ns(j as f64 / self.rate),
            Source::Engine { samples, .. } => time_ns(Self::engine_time(samples, j)),
        })
    }

    /// The next sample (logged at `time_ns(t)`), and advances; its gaps are to every line of the scene, computed
    /// when read.
    pub fn advance(&mut self) -> Option<&StateSample> {
        let j = self.next?;
        match &self.source {
            Source::Analytic { trajectory, count } => {
                let t = j as f64 / self.rate;
                self.current = StateSample::new(self.scene, Some(&self.geometry), t, trajectory.state_at(t));
                self.next = (j + 1 < *count).then_some(j + 1);
            }
            Source::Engine { .. } => self.next = self.find_engine(j + 1),
        }
        Some(match &self.source {
            Source::Analytic { .. } => &self.current,
            Source::Engine { initial, .. } if j == 0 => initial,
            Source::Engine { samples, .. } => &samples[j - 1],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_one_step_per_period() {
        let kept = |dt: f64, rate: f64, steps: usize| {
            let mut d = Decimator::new(rate);
            (0..=steps).filter(|&j| d.keep(j as f64 * dt)).count()
        };
        assert_eq!(kept(1e-3, 1000.0, 1000), 1001);
        assert_eq!(kept(1e-3, 100.0, 1000), 101);
        assert_eq!(kept(1e-3, 1e4, 1000), 1001, "no upsampling");
        assert_eq!(kept(1.0 / 60.0, 25.0, 60), 26);
        assert_eq!(analytic_count(1.0, 1000.0), 1001);
        assert_eq!(analytic_count(0.3, 1000.0), 301);
    }
}
