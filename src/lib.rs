#![warn(missing_docs)]
//! impact-xcheck: cross-checks a rigid-body engine against exact, event-based impact mechanics.
//!
//! Data flows one way:
//!
//! ```text
//! scene file -> Scene -> analytic::simulate -> AnalyticRun --+--> summary (JSON), tables
//!                    \-> engine side (rapier2d) -----------/
//! ```
//!
//! The analytic side follows the event-driven model of *Simulation of impact between rigid elements*
//! (a parabolic damper against turbine blade platforms; equation numbers in doc comments refer to it),
//! extended with Stronge's energetic law and Coulomb friction decided during the impact.

pub mod analytic;
pub mod body;
pub mod compare;
pub mod engine;
mod error;
pub mod gate;
pub mod geometry;
pub mod model;
pub mod output;
pub mod pipeline;
pub mod record;
pub mod report;
pub mod scene;
pub mod stress;
pub mod suite;
pub mod sweep;
pub mod trace;

pub use error::Error;
pub use pipeline::{run_scene, RunOptions, RunResult};
pub use scene::{Scene, SceneError};
