//! The commands' sequences as library calls: load and check every input first, then run, judge and write.
//!
//! `xcheck` (src/main.rs) only parses flags into these settings, shows progress and prints the outcome.

mod check;
mod inputs;
mod run;

pub use check::{CheckOutcome, CheckPlan, CheckSettings};
pub use inputs::{load_scenes, scene_files, DEFAULT_SCENES};
pub use run::{RunOutcome, RunPlan, RunSettings, SceneOutcome};
