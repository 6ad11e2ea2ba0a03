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
//!
//! The adapter is built with the cargo feature `box2d` (on by default); the descriptor [`ENGINE`] always is,
//! so that scenes, records and reports know the engine in a build without it (its runs then say so).

#[cfg(feature = "box2d")]
pub(crate) mod contact;
#[cfg(feature = "box2d")]
pub mod error;
#[cfg(feature = "box2d")]
pub mod hooks;
#[cfg(feature = "box2d")]
pub mod limits;
#[cfg(feature = "box2d")]
pub(crate) mod shape;
#[cfg(feature = "box2d")]
pub mod world;

#[cfg(feature = "box2d")]
pub use error::{Box2dError, BuildStep};
#[cfg(feature = "box2d")]
pub use limits::{reach, Segment, MAX_HALF_LENGTH};
#[cfg(feature = "box2d")]
pub use world::{build, Box2dWorld, MAX_LINEAR_SPEED};

use super::registry::{Descriptor, Look, Marker, Stroke};
#[cfg(feature = "box2d")]
use super::{EngineOptions, EngineRun};
use crate::model::{EngineId, Precision};
#[cfg(feature = "box2d")]
use crate::scene::Scene;

/// The version of Box2D this engine is (the snapshot `boxdd-sys` vendors).
pub const VERSION: &str = "3.2";

/// Box2D, as the rest of the harness sees it.
pub const ENGINE: Descriptor = Descriptor {
    id: EngineId::Box2d,
    version: VERSION,
    // Its solver is f32 in every build (the crate's `double-precision` feature widens positions only).
    precision: Precision::F32,
    // Tableau 10's purple, then its pink and a darker purple.
    look: Look {
        colours: [(148, 103, 189), (227, 119, 194), (99, 65, 130)],
        stroke: Stroke::Dotted,
        marker: Marker::Triangles,
    },
    restitution_pass: "Box2D applies restitution in a pass after its relax iterations that changes normal \
                       impulses only (b2ApplyRestitutionTask, contact_solver.c)",
    run: RUN,
};

/// Runs the scene in Box2D with the scene's `[engine]` and `[engine.box2d]` settings. A world Box2D refuses to
/// build gives a run of no steps that says why.
#[cfg(feature = "box2d")]
pub fn simulate(scene: &Scene, options: &EngineOptions) -> EngineRun {
    use super::run::{run, unbuilt};
    match build(scene, options) {
        Ok(world) => run(world, scene, options),
        Err(why) => unbuilt(why, scene, options),
    }
}

#[cfg(feature = "box2d")]
const RUN: Option<super::registry::RunFn> = Some(simulate);
/// Box2D is not built in (cargo feature `box2d` off): its runs say so.
#[cfg(not(feature = "box2d"))]
const RUN: Option<super::registry::RunFn> = None;
