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
mod reference;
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
pub use reference::ReferenceSuite;
pub use run::{LogSettings, RunOutcome, RunPlan, RunSettings, SceneOutcome};
pub use stress::{StressOutcome, StressPlan, StressSettings};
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
