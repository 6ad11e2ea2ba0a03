//! Whether an engine simulated the scene at all: the steps it was asked for against the steps it took, where
//! its run ended, and why it stopped early. A run that did not cover the scene has compared nothing, so the
//! gate judges it a failure before any metric ([`crate::gate::Status::EngineFailed`]).

use serde::{Deserialize, Serialize};

use crate::engine::EngineRun;
use crate::scene::Scene;
use crate::trace::{EngineNote, EngineStop};

/// How much of the scene an engine run covered.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunCompletion {
    /// Steps the scene asks for: `round(duration / dt)`.
    pub steps_asked: usize,
    /// Steps the engine took.
    pub steps_taken: usize,
    /// Simulated time where the run ended (s).
    pub t_end: f64,
    /// The scene's duration (s).
    pub duration: f64,
    /// Whether the state where the run ended is finite.
    pub finite: bool,
    /// Why the engine stopped early, if it said.
    pub stopped: Option<EngineStop>,
}

impl RunCompletion {
    /// Reads the completion off an engine run of `scene`.
    pub fn measure(scene: &Scene, run: &EngineRun) -> RunCompletion {
        let f = &run.final_state;
        let finite = f.position.iter().chain(&f.velocity).chain([&f.angle, &f.angular_velocity]).all(|x| x.is_finite());
        RunCompletion {
            steps_asked: (scene.duration / scene.engine.dt).round().max(0.0) as usize,
            steps_taken: run.steps,
            t_end: f.t,
            duration: scene.duration,
            finite,
            stopped: run.notes.iter().find_map(|n| match n {
                EngineNote::Stopped { why, .. } => Some(why.clone()),
                _ => None,
            }),
        }
    }

    /// Whether the engine did not simulate the scene: no step, fewer steps than asked, a stop, a non-finite
    /// state, or an end more than half a step away from the scene's (the run stepped past it).
    pub fn failed(&self) -> bool {
        let dt = self.duration / self.steps_asked.max(1) as f64;
        self.steps_taken == 0
            || self.steps_taken < self.steps_asked
            || self.stopped.is_some()
            || !self.finite
            || (self.t_end - self.duration).abs() > 0.5 * dt * (1.0 + 1e-9)
    }

    /// The share of the scene not simulated, in [0, 1]: `1 - t_end / duration` for a run that stopped early, 1
    /// for one that did not step or ended in a non-finite state, 0 for a complete run.
    pub fn shortfall(&self) -> f64 {
        if !self.failed() {
            0.0
        } else if self.steps_taken == 0 || !self.finite || self.duration <= 0.0 {
            1.0
        } else {
            (1.0 - self.t_end / self.duration).clamp(0.0, 1.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn completion(steps_taken: usize, t_end: f64, stopped: Option<EngineStop>) -> RunCompletion {
        RunCompletion { steps_asked: 1000, steps_taken, t_end, duration: 1.0, finite: true, stopped }
    }

    #[test]
    fn a_run_is_complete_only_when_it_took_every_step_to_the_end() {
        let cases = [
            (completion(1000, 1.0, None), false, 0.0),
            (completion(0, 0.0, None), true, 1.0),
            (completion(250, 0.25, Some(EngineStop::NonFinite)), true, 0.75),
            (completion(1000, 1.0, Some(EngineStop::Quarantined { bodies: 1, colliders: 1 })), true, 0.0),
            (completion(1000, 1.5, None), true, 0.0), // past the end
            (RunCompletion { finite: false, ..completion(1000, 1.0, None) }, true, 1.0),
        ];
        for (c, failed, shortfall) in cases {
            println!("{c:?}: failed {} shortfall {}", c.failed(), c.shortfall());
            assert_eq!(c.failed(), failed, "{c:?}");
            assert_eq!(c.shortfall(), shortfall, "{c:?}");
        }
    }

    /// A run whose engine warned that it left the scene (Box2D's "unstable: <body>", stopped at the end of that
    /// step) fails, with the warning as the reason, even when the warning came on its last step; the same run
    /// without the note, or with only the pair-buffer message (a note, no stop), is complete.
    #[test]
    fn a_run_with_a_failing_engine_warning_is_not_complete() {
        use crate::engine::{simulate, EngineOptions};
        use crate::model::EngineId;
        let scene = crate::scene::testing::disk_on_floor(0.1, 1.0, 0.125, 1.0, 0.5);
        let mut run = simulate(EngineId::Rapier2d, &scene, &EngineOptions::default());
        run.notes.push(EngineNote::EngineLog {
            message: "Pair buffer capacity of 16 exceeded, too many overlaps".into(),
            count: 1,
        });
        let complete = RunCompletion::measure(&scene, &run);
        println!("{complete:?}");
        assert!(!complete.failed());
        let why = EngineStop::Warned { message: "unstable: body".into() };
        run.notes.push(EngineNote::Stopped { steps: run.steps, why: why.clone() });
        let warned = RunCompletion::measure(&scene, &run);
        println!("{warned:?}: {}", run.notes.last().unwrap());
        assert!(warned.failed());
        assert_eq!(warned.stopped, Some(why));
        assert!(run.notes.last().unwrap().to_string().contains("the engine warned \"unstable: body\""));
    }
}
