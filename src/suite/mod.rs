//! The commands' sequences as library calls: load and check every input first, then run, judge and write.
//!
//! Each command is `Settings -> Plan` (every input loaded and checked, nothing written) `-> run -> Outcome`;
//! `xcheck` (src/main.rs) only parses flags into the settings, shows progress, prints the outcome through
//! [`crate::present`] and maps the error to the exit code.

mod check;
mod diff;
mod inputs;
mod inspect;
mod new;
mod run;
mod stress;
mod sweep;
mod validate;

use std::path::PathBuf;

pub use check::{CheckOutcome, CheckPlan, CheckSettings, SceneVerdicts};
pub use diff::{DiffOutcome, DiffPlan, DiffSettings};
pub use inputs::{load_scenes, scene_files, DEFAULT_SCENES};
pub use inspect::{inspect, InspectSettings};
pub use new::{new_scene, NewSettings};
pub use run::{LogSettings, RunOutcome, RunPlan, RunSettings, SceneOutcome};
pub use stress::{StressOutcome, StressPlan, StressSettings};
pub use sweep::{merge, MergeSettings, SweepOutcome, SweepPlan, SweepSettings};
pub use validate::{validate, FileCheck, ValidateFormat, ValidateOutcome};

/// The gate's two files.
#[derive(Clone, Debug, PartialEq)]
pub struct GateFiles {
    /// What agreement with exact mechanics means: a bound per metric, each with its reason.
    pub agreement: PathBuf,
    /// The known deviations of the pinned engines: measured value, band, finding.
    pub deviations: PathBuf,
}

impl Default for GateFiles {
    /// The reference suite's: `reference/agreement.toml` and `reference/deviations.toml`.
    fn default() -> Self {
        GateFiles {
            agreement: PathBuf::from("reference/agreement.toml"),
            deviations: PathBuf::from("reference/deviations.toml"),
        }
    }
}

impl GateFiles {
    /// Loads both (a deviations file that does not exist has no records).
    pub fn load(&self) -> Result<crate::gate::Gate, crate::Error> {
        Ok(crate::gate::Gate::load(&self.agreement, &self.deviations)?)
    }
}

/// Checks that every engine asked for is built in (a build without the cargo feature `box2d` has no Box2D).
pub fn check_engines(engines: &[crate::model::EngineId]) -> Result<(), crate::Error> {
    let built = crate::engine::BUILT;
    match engines.iter().find(|e| !built.contains(e)) {
        Some(e) => Err(crate::Error::Flag {
            flag: "--engines",
            expected: format!(
                "engines of this build ({}; {e} needs the cargo feature `{e}`)",
                built.iter().map(|b| b.name()).collect::<Vec<_>>().join(", ")
            ),
            found: e.to_string(),
        }),
        None => Ok(()),
    }
}

/// Checks the output of `flag` against the inputs before anything is written (see [`crate::files::check_output`]):
/// exit 2 instead of overwriting an input or replacing a special file.
pub(crate) fn check_output(
    flag: &str,
    output: &std::path::Path,
    inputs: &[&std::path::Path],
) -> Result<(), crate::Error> {
    crate::files::check_output(output, inputs)
        .map_err(|m| crate::Error::Input(format!("{flag} {}: {m}", output.display())))
}
