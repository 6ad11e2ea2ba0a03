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

    /// The folder of the suite the agreement file belongs to: `scenes/` beside it (`reference/scenes/` for
    /// `reference/agreement.toml`).
    pub fn suite_folder(&self) -> PathBuf {
        self.agreement.parent().unwrap_or(std::path::Path::new("")).join("scenes")
    }

    /// Checks the agreement file's per-scene overrides against its suite: each names a scene of
    /// [`GateFiles::suite_folder`] or one of `judged` (checking one reference scene keeps the reference file's
    /// overrides of the others; `[scenes.bouncing-disc]` is refused). A file with no such folder beside it
    /// belongs to no suite folder: an override of a scene not judged cannot be told from a typo there, so it is
    /// kept (and counted as not run when the whole suite runs).
    pub fn check_overrides(
        &self,
        gate: &crate::gate::Gate,
        judged: &[crate::scene::Scene],
    ) -> Result<(), crate::Error> {
        let folder = self.suite_folder();
        if !folder.is_dir() {
            return Ok(());
        }
        let mut known = inputs::scene_names(&folder);
        known.extend(judged.iter().map(|s| s.name.clone()));
        Ok(gate.agreement.check_scenes(&known, &folder.display().to_string())?)
    }
}

/// Checks that every engine asked for is built in (a build without the cargo feature `box2d` has no Box2D) and
/// asked for once: `--engines rapier2d,rapier2d` would run it twice and count its metrics double, so it is
/// refused rather than merged (a list that says one thing twice is more likely a typo of another engine).
pub fn check_engines(engines: &[crate::model::EngineId]) -> Result<(), crate::Error> {
    let built = crate::engine::BUILT;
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
