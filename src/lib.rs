#![warn(missing_docs)]
//! impact-xcheck: cross-checks a rigid-body engine (rapier2d) against exact, event-based impact mechanics.
//!
//! Data flows one way; each stage is a module with typed inputs and outputs:
//!
//! ```text
//!                        +-> analytic::simulate (exact model) -> AnalyticRun --+
//! scene file -> Scene ---|                                                     +-> compare -> Comparison -+-> output (summary.json, terminal)
//!   (scene)              +-> engine::simulate (rapier2d) ----> EngineRun ------+                          +-> record (MCAP log)
//!                                                                                                         +-> report (figures, HTML)
//!                                                                                                         +-> gate (verdicts, JUnit)
//! ```
//!
//! [`model`] holds the words every stage shares (laws, regimes, contact modes, features, sides, the body's
//! state); [`trace`] what both sides emit (impact records, contact phases, terminations). [`run_scene`] runs
//! one scene through both sides and the comparison into a [`RunResult`]; [`suite`] is the command line's
//! sequences (load and check every input, run, judge, write) as library calls.
//!
//! The analytic side follows the event-driven model of *Simulation of impact between rigid elements*
//! (a parabolic damper against turbine blade platforms; equation numbers in doc comments refer to it),
//! extended with Stronge's energetic law and Coulomb friction decided during the impact.
//!
//! # Example: a disk dropped on a floor, exact model against rapier2d
//!
//! ```
//! use impact_xcheck::{run_scene, RunOptions, Scene};
//!
//! let scene = Scene::parse(
//!     r#"
//!     name = "drop"
//!     duration = 1.0
//!     gravity = [0.0, -9.81]
//!     [body]
//!     mass = 1.0
//!     inertia = 0.125
//!     position = [0.0, 1.5]
//!     velocity = [0.0, 0.0]
//!     shape = { kind = "circle", radius = 0.5 }
//!     [[obstacles]]
//!     name = "floor"
//!     kind = "line"
//!     point = [0.0, 0.0]
//!     direction = [1.0, 0.0]
//!     [contact]
//!     law = "newton"
//!     friction = "none"
//!     restitution = 0.8
//!     "#,
//!     "drop.toml".as_ref(),
//! )?;
//! let result = run_scene(&scene, &RunOptions::default());
//!
//! // The exact impact: a fall of 1 m, t = sqrt(2 h / g); Newton's law gives gN'_E = -e gN'_A.
//! let exact = &result.analytic.impacts[0];
//! assert!((exact.t - (2.0_f64 / 9.81).sqrt()).abs() < 1e-12);
//! assert!((exact.g_ne + 0.8 * exact.g_na).abs() < 1e-12);
//!
//! // The engine's impact, paired with it: within a few 1 ms steps.
//! let comparison = result.comparison.as_ref().expect("both sides ran");
//! let pair = &comparison.pairs[0];
//! assert!((pair.t_engine - pair.t_analytic).abs() < 5.0 * scene.engine.dt);
//! # Ok::<(), impact_xcheck::SceneError>(())
//! ```

// First: its `named_enum!` is used by the modules after it.
#[macro_use]
pub mod model;

pub mod analytic;
pub mod body;
pub mod compare;
pub mod engine;
mod error;
pub mod gate;
pub mod geometry;
pub mod output;
pub mod present;
pub mod record;
pub mod report;
pub mod scene;
pub mod sides;
pub mod stress;
pub mod suite;
pub mod sweep;
pub mod trace;

pub use error::Error;
pub use scene::{Scene, SceneError};
pub use sides::{run_scene, EngineSide, RunOptions, RunResult};
