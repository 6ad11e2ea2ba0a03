//! Each side's states on the logging grid.
//!
//! The analytic side is exact at any time, so it is sampled at `k / rate` for `k = 0, 1, ...` up to the end of
//! its run. The engine side exists only at its steps: its initial state and the state after each step are
//! decimated to the rate (a step is kept when it is the first at or after the next grid time), each logged at
//! its own time; at a rate above `1 / dt` every step is kept. Each sample's gaps are those of the exact shape to
//! the logged lines only (the near ones, `sides::Reach`), computed here from the sample's pose: for an engine the
//! same function of the same pose and line position as the engine's own.

use crate::analytic::Trajectory;
use crate::engine::StepSample;
use crate::geometry::gap;
use crate::model::BodyState;
use crate::scene::Scene;
use crate::trace::StateSample;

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

/// One logged state of one side: the state with its energies and gaps, at its log time.
#[derive(Clone, Debug, Default)]
pub struct Sample {
    /// Log time (ns).
    pub ns: u64,
    /// The state, its energies, and the gaps of the exact shape to the logged lines (in their order).
    pub at: StateSample,
}

/// The gaps of the exact shape of `scene`'s body in `state` at `t` to the lines `lines` (scene indices), into
/// `out`.
pub fn gaps_to(scene: &Scene, lines: &[usize], t: f64, state: &BodyState, out: &mut Vec<f64>) {
    out.clear();
    out.extend(lines.iter().map(|&i| gap(&scene.body.shape, state, &scene.obstacles[i].snapshot(t))));
}

impl std::ops::Deref for Sample {
    type Target = StateSample;
    fn deref(&self) -> &StateSample {
        &self.at
    }
}

enum Source<'a> {
    Analytic {
        trajectory: &'a Trajectory,
        count: usize,
    },
    /// Candidate `j`: 0 is the initial state, `j > 0` the state after step `j` (`samples[j - 1]`).
    Engine {
        samples: &'a [StepSample],
        decimator: Decimator,
    },
}

/// Walks one side's logged samples in time order, computing each only when asked.
pub struct Sampler<'a> {
    scene: &'a Scene,
    /// The logged lines (scene indices).
    lines: &'a [usize],
    source: Source<'a>,
    rate: f64,
    /// Analytic: next grid index. Engine: next candidate kept, if any.
    next: Option<usize>,
    current: Sample,
}

impl<'a> Sampler<'a> {
    pub fn analytic(scene: &'a Scene, lines: &'a [usize], trajectory: &'a Trajectory, rate: f64) -> Sampler<'a> {
        let count = analytic_count(trajectory.end, rate);
        Sampler {
            scene,
            lines,
            source: Source::Analytic { trajectory, count },
            rate,
            next: Some(0),
            current: Sample::default(),
        }
    }

    pub fn engine(scene: &'a Scene, lines: &'a [usize], samples: &'a [StepSample], rate: f64) -> Sampler<'a> {
        let mut s = Sampler {
            scene,
            lines,
            source: Source::Engine { samples, decimator: Decimator::new(rate) },
            rate,
            next: None,
            current: Sample::default(),
        };
        s.next = s.find_engine(0);
        s
    }

    fn engine_time(samples: &[StepSample], j: usize) -> f64 {
        if j == 0 {
            0.0
        } else {
            samples[j - 1].t
        }
    }

    /// The first kept engine candidate at or after `from`.
    fn find_engine(&mut self, from: usize) -> Option<usize> {
        let Source::Engine { samples, decimator } = &mut self.source else { return None };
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

    /// Computes the next sample and advances.
    pub fn advance(&mut self) -> Option<&Sample> {
        let j = self.next?;
        let scene = self.scene;
        let energies = |s: &BodyState| (scene.body.kinetic_energy(s), scene.body.potential_energy(s, &scene.gravity));
        let at = &mut self.current.at;
        let analytic_next = match &self.source {
            Source::Analytic { trajectory, count } => {
                let t = j as f64 / self.rate;
                (at.t, at.state) = (t, trajectory.state_at(t));
                (at.kinetic_energy, at.potential_energy) = energies(&at.state);
                Some((j + 1 < *count).then_some(j + 1))
            }
            Source::Engine { samples, .. } => {
                if j == 0 {
                    // The engine starts from the scene's initial state.
                    (at.t, at.state) = (0.0, scene.initial_state());
                    (at.kinetic_energy, at.potential_energy) = energies(&at.state);
                } else {
                    let k = &samples[j - 1];
                    at.t = k.t;
                    at.state = BodyState {
                        position: nalgebra::Point2::new(k.position[0], k.position[1]),
                        angle: k.angle,
                        velocity: nalgebra::Vector2::new(k.velocity[0], k.velocity[1]),
                        omega: k.angular_velocity,
                    };
                    (at.kinetic_energy, at.potential_energy) = (k.kinetic_energy, k.potential_energy);
                }
                None
            }
        };
        gaps_to(scene, self.lines, at.t, &at.state, &mut at.gaps);
        self.current.ns = time_ns(self.current.at.t);
        self.next = match analytic_next {
            Some(next) => next,
            None => self.find_engine(j + 1),
        };
        Some(&self.current)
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
