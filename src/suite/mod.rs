//! The commands' sequences as library calls: load and check every input first, then run, judge and write.
//!
//! Each command is `Settings -> Plan` (every input loaded and checked, nothing written) `-> run -> Outcome`;
//! `xcheck` (src/main.rs) only parses flags into the settings, shows progress, prints the outcome through
//! [`crate::present`] and maps the error to the exit code.

mod check;
mod diff;
mod init;
mod inputs;
mod inspect;
mod new;
mod reference;
mod run;
mod schema;
mod stress;
mod sweep;
mod validate;

use std::path::PathBuf;

pub use check::{CheckOutcome, CheckPlan, CheckSettings, SceneVerdicts};
pub use diff::{DiffOutcome, DiffPlan, DiffSettings};
pub use init::{init, InitSettings, STARTING_SCENE, SWEEP_SHARDS, WORKFLOW};
pub use inputs::{load_scenes, scene_files, DEFAULT_SCENES};
pub use inspect::{inspect, InspectSettings};
pub use new::{new_scene, NewSettings};
pub use reference::ReferenceSuite;
pub use run::{LogSettings, RunOutcome, RunPlan, RunSettings, SceneOutcome};
pub use schema::{schema, SchemaOutcome, SchemaSettings};
pub use stress::{StressConfig, StressOutcome, StressPlan};
pub use sweep::{merge, MergeSettings, SweepOutcome, SweepPlan, SweepSettings};
pub use validate::{validate, FileCheck, ValidateFormat, ValidateOutcome};

/// The gate's two files: a user's, or (`None`) the reference suite's, whose per-scene entries apply to its own
/// scenes only; and which reference suite that is (also the scenes run when none is given).
#[derive(Clone, Debug, PartialEq)]
pub struct GateFiles {
    /// What agreement with exact mechanics means: a bound per metric, each with its reason.
    pub agreement: Option<PathBuf>,
    /// The known deviations: measured value, band, finding.
    pub deviations: Option<PathBuf>,
    /// The reference suite: this checkout's, or the copy compiled in.
    pub suite: ReferenceSuite,
}

impl Default for GateFiles {
    /// The reference suite's files, from [`ReferenceSuite::here`].
    fn default() -> Self {
        GateFiles { agreement: None, deviations: None, suite: ReferenceSuite::here() }
    }
}

impl GateFiles {
    /// Loads both (a user's deviations file that does not exist has no records).
    pub fn load(&self) -> Result<crate::gate::Gate, crate::Error> {
        let suite = self.suite;
        let agreement = match &self.agreement {
            Some(p) => crate::gate::Agreement::load(p)?,
            None => suite.agreement()?,
        };
        let deviations = match &self.deviations {
            Some(p) => crate::gate::Deviations::load(p)?,
            None => suite.deviations()?,
        };
        let reference = (self.agreement.is_none() || self.deviations.is_none())
            .then(|| -> Result<_, crate::Error> {
                Ok(crate::gate::ReferenceScope {
                    scenes: suite.scene_contents()?,
                    agreement: self.agreement.is_none(),
                    deviations: self.deviations.is_none(),
                })
            })
            .transpose()?;
        Ok(crate::gate::Gate { agreement, deviations, reference })
    }

    /// The files read, as paths (for the check that no output overwrites one): the user's, or the checkout's.
    pub fn inputs(&self) -> Vec<PathBuf> {
        let suite = self.suite;
        let default = |name: &str| (suite == ReferenceSuite::Checkout).then(|| suite.path(name));
        [
            self.agreement.clone().or_else(|| default("agreement.toml")),
            self.deviations.clone().or_else(|| default("deviations.toml")),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    /// The deviations file `--accept` rewrites: the user's, or the checkout's; `None` outside a checkout without
    /// `--deviations` (the reference records are compiled in).
    pub fn writable_deviations(&self) -> Option<PathBuf> {
        self.deviations.clone().or_else(|| self.suite.deviations_file())
    }

    /// Checks the agreement file's per-scene overrides against its suite: each names a scene of the suite the
    /// file belongs to or one of `judged` (checking one reference scene keeps the reference file's overrides of
    /// the others; `[scenes.bouncing-disc]` is refused). The reference bounds (no `--agreement`) belong to the
    /// reference suite; a user's file to the `scenes/` folder beside it (`reference/scenes/` for
    /// `reference/agreement.toml`). A file with no such folder beside it belongs to no suite folder: an override
    /// of a scene not judged cannot be told from a typo there, so it is kept.
    pub fn check_overrides(
        &self,
        gate: &crate::gate::Gate,
        judged: &[crate::scene::Scene],
    ) -> Result<(), crate::Error> {
        let (mut known, suite) = match &self.agreement {
            None => {
                let reference = self.suite.scene_contents()?;
                (reference.names().map(String::from).collect(), "the reference suite".to_string())
            }
            Some(file) => {
                let folder = file.parent().unwrap_or(std::path::Path::new("")).join("scenes");
                if !folder.is_dir() {
                    return Ok(());
                }
                (inputs::scene_names(&folder), folder.display().to_string())
            }
        };
        known.extend(judged.iter().map(|s| s.name.clone()));
        Ok(gate.agreement.check_scenes(&known, &suite)?)
    }
}

/// Checks that every engine asked for is built in (a build without the cargo feature `box2d` has no Box2D) and
/// asked for once: `--engines rapier2d,rapier2d` would run it twice and count its metrics double, so it is
/// refused rather than merged (a list that says one thing twice is more likely a typo of another engine).
pub fn check_engines(engines: &[crate::model::EngineId]) -> Result<(), crate::Error> {
    let built = crate::engine::built();
    let names = |list: &[crate::model::EngineId]| list.iter().map(|b| b.name()).collect::<Vec<_>>().join(", ");
    if let Some(e) = engines.iter().find(|e| !built.contains(e)) {
        return Err(crate::Error::Flag {
            flag: "--engines",
            expected: format!("engines of this build ({}; {e} needs the cargo feature `{e}`)", names(built)),
            found: e.to_string(),
        });
    }
    if let Some(e) = engines.iter().enumerate().find(|(i, e)| engines[..*i].contains(e)).map(|(_, e)| e) {
        return Err(crate::Error::Flag {
            flag: "--engines",
            expected: format!("each engine at most once (of {})", names(built)),
            found: format!("{} ({e} twice)", names(engines).replace(", ", ",")),
        });
    }
    Ok(())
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
