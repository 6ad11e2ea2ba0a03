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
mod schema;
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
pub use schema::{schema, SchemaOutcome, SchemaSettings};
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

/// The extensions of the files [`crate::report::write_figure`] writes for each figure, under names it takes
/// from the figure: a folder that receives figures receives files of these kinds.
const FIGURE_FILES: &[&str] = &["svg", "png", "json"];

/// Checks the output of `flag` against the inputs before anything is written (see [`crate::files::check_output`]):
/// exit 2 instead of overwriting an input or replacing a special file.
pub(crate) fn check_output(
    flag: &str,
    output: &std::path::Path,
    inputs: &[&std::path::Path],
) -> Result<(), crate::Error> {
    check_outputs(flag, output, crate::files::Outputs::default().file(output.to_path_buf()), inputs)
}

/// Checks every output a command will write (under `flag`'s `value`: a folder, or the file itself) against its
/// inputs, once, before anything is written ([`crate::files::Outputs::check`]): exit 2 instead of overwriting an
/// input or replacing a link, device or FIFO.
pub(crate) fn check_outputs(
    flag: &str,
    value: &std::path::Path,
    outputs: &crate::files::Outputs,
    inputs: &[&std::path::Path],
) -> Result<(), crate::Error> {
    outputs.check(inputs).map_err(|r| {
        crate::Error::Input(if r.path == value {
            format!("{flag} {}: {}", value.display(), r.why)
        } else {
            format!("{flag} {}: {} {}", value.display(), r.path.display(), r.why)
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figure::{Figure, Mark, Style};

    /// The outputs' check knows a figure's files by [`FIGURE_FILES`]: they must be the kinds it is written as.
    #[test]
    fn figure_files_are_the_kinds_a_figure_is_written_as() {
        let dir = tempfile::tempdir().unwrap();
        let f = Figure::new("f", "title", "x", "y").line("a", Style::Paper, Mark::Line, vec![[0.0, 0.0], [1.0, 1.0]]);
        let written = crate::report::write_figure(&f, dir.path()).unwrap();
        let mut kinds: Vec<String> =
            written.iter().map(|p| p.extension().unwrap().to_string_lossy().into_owned()).collect();
        kinds.sort();
        let mut expected: Vec<&str> = FIGURE_FILES.to_vec();
        expected.sort();
        println!("a figure is written as {kinds:?}");
        assert_eq!(kinds, expected);
    }
}
