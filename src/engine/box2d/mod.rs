//! The Box2D v3 side: the scene in a Box2D world (crate `boxdd` 0.6 over the vendored Box2D 3.2 of
//! `boxdd-sys`, commit 56edae79), stepped by the same loop as rapier (`engine::run::run` over its
//! `Backend`), so impacts, contact phases and reports are defined once.
//!
//! - `world`: the world built from a scene, every setting overridden and why, and the `Backend`;
//! - [`limits`]: what Box2D accepts, checked before a world is built, and the segments that stand for lines;
//! - [`hooks`]: Box2D's assertion and log hooks (an assertion that still fails stops its run, not the process);
//! - `shape`: the collision shape as Box2D shapes (one circle or polygon, or a fan of convex pieces);
//! - `contact`: a step's contact impulses read out per obstacle (what Box2D reports and what is recovered);
//! - [`error`]: Box2D's errors, typed by the step of building the world that met them.
//!
//! Box2D's foundation is process-global (its length scale is frozen at the first use: 1 unit = 1 m here)
//! and a `World` is `!Send`: each run builds its own world on its own thread and drops it at the end (Box2D
//! holds at most 128 worlds at once). With one worker Box2D's results do not depend on the machine's threads.

pub(crate) mod contact;
pub mod error;
pub mod hooks;
pub mod limits;
pub(crate) mod shape;
pub mod world;

pub use error::{Box2dError, BuildStep};
pub use limits::{reach, Segment, MAX_HALF_LENGTH};
pub use world::{build, Box2dWorld, MAX_LINEAR_SPEED};

use crate::engine::run::{run, unbuilt};
use crate::engine::{EngineOptions, EngineRun};
use crate::scene::Scene;

/// Runs the scene in Box2D with the scene's `[engine]` and `[engine.box2d]` settings (the counterpart of
/// [`crate::engine::simulate`]). A world Box2D refuses to build gives a run of no steps that says why.
pub fn simulate(scene: &Scene, options: &EngineOptions) -> EngineRun {
    match build(scene, options) {
        Ok(world) => run(world, scene, options),
        Err(why) => unbuilt(why, scene, options),
    }
}
