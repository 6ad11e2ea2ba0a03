//! The exact body state at one instant with what outputs plot of it: energies and the gap to each obstacle.

use crate::model::BodyState;
use crate::scene::Scene;

/// An exact run sampled at one time (`analytic::Trajectory::sample`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StateSample {
    /// Time (s).
    pub t: f64,
    /// The exact state at `t`.
    pub state: BodyState,
    /// Kinetic energy `1/2 q'^T M q'` (J).
    pub kinetic_energy: f64,
    /// Potential energy `-m g . x` (J).
    pub potential_energy: f64,
    /// Signed gap of the exact shape to each obstacle where it is at `t`, in scene order (m).
    pub gaps: Vec<f64>,
}

impl StateSample {
    /// `state` at `t` of a run of `scene`, with its energies and gaps.
    pub fn new(scene: &Scene, t: f64, state: BodyState) -> StateSample {
        let mut s = StateSample::default();
        s.set(scene, t, state);
        s
    }

    /// Makes this the sample of `state` at `t`, reusing its gap buffer.
    pub fn set(&mut self, scene: &Scene, t: f64, state: BodyState) {
        let body = &scene.body;
        (self.t, self.state) = (t, state);
        self.kinetic_energy = body.kinetic_energy(&state);
        self.potential_energy = body.potential_energy(&state, &scene.gravity);
        self.gaps.clear();
        self.gaps.extend(scene.obstacles.iter().map(|l| crate::geometry::gap(&body.shape, &state, &l.snapshot(t))));
    }
}
