//! The integration tests, one binary (linking rapier, plotters and mcap once), one module per capability.
//!
//! Run one capability with `cargo test --release --test it mcap::` (a module path filter).

mod common;

/// The Box2D v3 side (feature `box2d`): impacts and contact against the exact side.
#[cfg(feature = "box2d")]
mod box2d;
/// Reports rendered in headless Chromium.
mod browser;
/// Closed forms of flight, impacts and the laws (to 1e-9).
mod closed_forms;
/// The reference suite compiled in: equal to the checkout's, the same results anywhere.
mod embedded;
/// The rapier2d side: impacts, windows, free flight against the closed form.
mod engine;
/// The rapier2d side in persistent contact.
mod engine_contact;
/// Seeded fuzzing of scene files and flags through the binary.
mod fuzz;
/// The CI gate: verdicts, `--accept`, `diff`, the README findings block.
mod gate;
/// `xcheck init`: a team's folder, its workflow's commands run.
mod init;
/// The layer order of lib.rs, read from every `crate::` path of the source.
mod layers;
/// MCAP logs read back by an independent reader.
mod mcap;
/// The paper's Tables 1-6 reproduced from the exact model.
mod paper_tables;
/// An unreleased engine through `[patch.crates-io]`: the recipe resolves.
mod patched_engine;
/// Persistent contact: sliding, sticking, rolling, the wedged damper.
mod persistent_contact;
/// README's counts against the repository.
mod readme;
/// The engines as a registered list: named only where a list cannot hold them.
mod registry;
/// The scenes of the bugs found, one file each, with their causes.
mod regressions;
/// Reports: pages, figures and their data against summary.json.
mod report;
/// Malformed scene files: the file, the field, what was expected; exit 2, nothing written.
mod scene_errors;
/// The scene format's one source: the schema, the reference table, taplo, `validate` and `new`.
mod schema;
/// Measured solver behaviour the findings rest on.
mod solver_probes;
/// Rules the source keeps: no function over 150 lines.
mod source_rules;
/// `xcheck stress` and the scenes of the bugs it found.
mod stress;
/// `xcheck sweep` and `merge`.
mod sweep;
