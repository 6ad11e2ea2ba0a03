//! The one place where the sides of a scene meet.
//!
//! For a scene and the sides asked for, [`run_scene`] makes the exact run under the scene's own law, the
//! reference every engine is compared with (chosen here: [`reference_law`]), each engine's run and its
//! comparison with that reference, and (when asked) the scene under every law. `run`, `check`, `sweep` and
//! `stress` all come through here; the stages [`analytic`], [`reference()`] and [`engine`] are what
//! [`run_scene`] is made of, for the commands that need one stage many times (a sweep's grid points) or each
//! stage under its own guard (a stress case).

mod laws;
mod reach;
mod reference;
mod result;
mod run;

pub use laws::every_law;
pub use reach::Reach;
pub use reference::{reference, reference_law};
pub use result::{EngineSide, RunOptions, RunResult};
pub use run::{analytic, engine, run_scene};
