//! The CI gate: tells agreement with exact mechanics from a known deviation from a regression.
//!
//! - `agreement`: what agreement means, one bound per [`Metric`] in the scene's own units
//!   (`reference/agreement.toml`, every bound with its physical reason);
//! - `deviations`: where the pinned engine is outside agreement, the value and band recorded by
//!   `xcheck check --accept` and the finding people wrote (`reference/deviations.toml`);
//! - `verdict`: each metric judged `agrees`, `known deviation`, `improved`, `new deviation` or `regressed`;
//! - `accept`: rewrites the records from fresh measurements, keeping comments and findings;
//! - [`diff`]: two result folders side by side, what changed.
//!
//! The gate judges and returns verdicts; it writes no text (that is [`crate::present`]).

pub(crate) mod accept;
pub(crate) mod agreement;
pub(crate) mod deviations;
pub mod diff;
pub(crate) mod metric;
pub(crate) mod reference;
pub(crate) mod verdict;

use std::borrow::Cow;

pub use accept::{accept, Accepted};
pub use agreement::{Agreement, GateFileError};
pub use deviations::{Deviations, Finding, Record, RecordKey, BAND_MARGIN, STARTER};
pub use metric::{Measurement, Metric, Unit};
pub use reference::{Membership, ReferenceScenes, ReferenceScope};
pub use verdict::{evaluate, largest, Status, Uncovered, Verdict};

/// The agreement and deviation files together: everything a verdict needs besides the measurement.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Gate {
    /// The agreement bounds (`reference/agreement.toml`).
    pub agreement: Agreement,
    /// The recorded deviations and their findings (`reference/deviations.toml`).
    pub deviations: Deviations,
    /// Which of the two files are the reference suite's (their per-scene entries then apply to its scenes only),
    /// `None` when both are the user's.
    pub reference: Option<ReferenceScope>,
}

impl Gate {
    /// Loads both files (a deviations file that does not exist has no records), both applying by name.
    pub fn load(agreement: &std::path::Path, deviations: &std::path::Path) -> Result<Gate, GateFileError> {
        Ok(Gate { agreement: Agreement::load(agreement)?, deviations: Deviations::load(deviations)?, reference: None })
    }

    /// How `scene` stands to the reference suite whose files these are (`None`: the files are the user's).
    pub fn membership(&self, scene: &crate::scene::Scene) -> Option<Membership> {
        self.reference.as_ref().map(|r| r.scenes.membership(scene))
    }

    /// The agreement bounds and records as they apply to `scene`: the reference suite's per-scene overrides and
    /// records only to its own scenes.
    fn for_scene(&self, scene: &crate::scene::Scene) -> (Cow<'_, Agreement>, Cow<'_, Deviations>) {
        let (mut agreement, mut deviations) = (Cow::Borrowed(&self.agreement), Cow::Borrowed(&self.deviations));
        if let Some(r) = self.reference.as_ref().filter(|r| r.scenes.membership(scene) != Membership::Member) {
            if r.agreement {
                agreement.to_mut().scenes.clear();
            }
            if r.deviations {
                deviations.to_mut().records.clear();
            }
        }
        (agreement, deviations)
    }

    /// Every engine's verdicts on a run, engine by engine, then one [`Status::NotCompared`] verdict for each
    /// engine that was asked for and that the scene leaves out: a scene is never judged on no comparison.
    pub fn judge(&self, r: &crate::sides::RunResult) -> Vec<Verdict> {
        let (scene, end) = (&r.scene.name, &r.reference.termination);
        let scene_engines = r.scene.engine.engines.as_deref().unwrap_or_default();
        let (agreement, deviations) = self.for_scene(&r.scene);
        r.engines
            .iter()
            .flat_map(|e| verdict::evaluate(e.engine, scene, &e.comparison, end, &agreement, &deviations))
            .chain(r.not_run.iter().map(|&e| verdict::not_run(e, scene, scene_engines, &agreement)))
            .collect()
    }

    /// Records whose finding is not written yet.
    pub fn undocumented(&self) -> Vec<RecordKey> {
        self.deviations.records.iter().filter(|(_, r)| r.finding.is_none()).map(|(k, _)| k.clone()).collect()
    }

    /// The finding text of a verdict's record, if it has one.
    pub fn finding_text(&self, v: &Verdict) -> Option<&str> {
        v.finding.as_deref().and_then(|id| self.deviations.findings.get(id)).map(|f| f.text.as_str())
    }
}
