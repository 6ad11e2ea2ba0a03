//! The exact body state at one instant with what outputs plot of it: energies and the gap to each obstacle.

use crate::model::BodyState;

/// An exact run sampled at one time (`analytic::Trajectory::sample`).
#[derive(Clone, Debug, PartialEq)]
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
