#![warn(missing_docs)]
//! impact-xcheck: cross-checks rigid-body engines against exact, event-based impact mechanics.
//!
//! Data flows one way; each stage is a module with typed inputs and outputs:
//!
//! ```text
//!                        +-> analytic (exact model) --------> AnalyticRun --+
//! scene file -> Scene ---|      (the scene's law, the reference)            +-> compare -> Comparison -> gate -> Verdicts
//!   (scene)              +-> engine (each of engine::ENGINES) -> EngineRun -+        (sides: where they meet)   |
//!                                                                                                                  v
//!                          present (words, numbers, pages) -> summary.json | record (MCAP) | report (figures, HTML)
//! ```
//!
//! [`engine::ENGINES`] is the one list of engines (rapier2d, Box2D v3): each has a folder under `engine/` with its
//! descriptor, and its own settings typed in [`engine_settings`]; the other stages loop over the list.
//! `docs/architecture.md` says which files to change to add an engine, a metric, a law, a figure or a scene field.
//!
//! [`model`] holds the words every stage shares (laws, regimes, contact modes, features, engines, sides, the
//! body's state); [`trace`] what every side emits (impact records, notes, contact phases, terminations).
//! [`sides`] is the one place the sides of a scene meet: [`run_scene`] makes the exact run, the reference each
//! engine is compared with, each engine's run and its comparison, into a [`RunResult`]. [`gate`] judges a
//! comparison into verdicts without text; [`present`] is the one layer that puts anything into words.
//! [`suite`] is the command line's commands as library calls (`Settings -> Plan -> run -> Outcome`).
//!
//! # Layers
//!
//! A module may use the modules of the layers below its own, and none above or beside it (siblings of one
//! layer do not use each other). `tests/it/layers.rs` reads every `crate::` path of the source and fails on
//! one that runs back up this table:
//!
//! <!-- layers:begin -->
//! | layer | modules | what |
//! |---|---|---|
//! | 0 | `model`, `files`, `embedded` | the shared vocabulary; atomic files and output folders; the reference suite compiled in |
//! | 1 | `geometry`, `engine_settings` | shapes, lines, distances, contact frames; each engine's own settings, described field by field |
//! | 2 | `body` | the rigid body's mass, inertia and energies |
//! | 3 | `scene` | the scene file, validated, with its limits |
//! | 4 | `trace` | what the sides emit: impact records, notes, contact history |
//! | 5 | `analytic`, `engine` | the exact model; the engines (one adapter each) |
//! | 6 | `compare` | an engine run against its reference |
//! | 7 | `sides` | where the sides of a scene meet |
//! | 8 | `gate` | verdicts: agreement, known deviation, regression |
//! | 9 | `present` | numbers, words, pages, palette |
//! | 10 | `summary`, `record`, `report` | summary.json, the MCAP log, figures and HTML |
//! | 11 | `sweep`, `stress` | many runs: run time against error; invariants under stress |
//! | 12 | `error` | every way a command can fail, with its exit code |
//! | 13 | `suite` | the commands as library calls |
//! <!-- layers:end -->
//!
//! The analytic side follows the event-driven model of *Simulation of impact between rigid elements*
//! (a parabolic damper against turbine blade platforms; equation numbers in doc comments refer to it),
//! extended with Stronge's energetic law and Coulomb friction decided during the impact.
//!
//! # Example: a disk dropped on a floor, exact model against each engine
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
//! // Each engine's impact, paired with it: within a few 1 ms steps.
//! assert!(!result.engines.is_empty(), "every engine built in ran");
//! for side in &result.engines {
//!     let pair = &side.comparison.pairs[0];
//!     assert!((pair.t_engine - pair.t_analytic).abs() < 5.0 * scene.engine.dt, "{}", side.engine);
//! }
//! # Ok::<(), impact_xcheck::SceneError>(())
//! ```

// First: its `named_enum!` is used by the modules after it.
#[macro_use]
pub mod model;

pub mod analytic;
pub mod body;
pub mod compare;
pub mod embedded;
pub mod engine;
pub mod engine_settings;
mod error;
pub mod files;
pub mod gate;
pub mod geometry;
pub mod present;
pub mod record;
pub mod report;
pub mod scene;
pub mod sides;
pub mod stress;
pub mod suite;
pub mod summary;
pub mod sweep;
pub mod trace;

pub use error::Error;
pub use scene::{Scene, SceneError};
pub use sides::{run_scene, EngineSide, RunOptions, RunResult};
