//! `summary.json`: the machine-readable result of one scene (its layout: docs/summary-json.md).

use serde::{Deserialize, Serialize};

use crate::analytic::AnalyticRun;
use crate::compare::Comparison;
use crate::engine::{EngineRun, EngineSettings, ShapeReport};
use crate::gate::Verdict;
use crate::model::{EngineId, FlightMethod, FrictionModel, ImpactLaw};
use crate::sides::RunResult;
use crate::trace::{ContactSummary, FinalState, ImpactRecord, Termination};

/// Version of the summary layout; bumped on any incompatible change (2: one entry per engine).
pub const SCHEMA_VERSION: u32 = 2;

/// Top level of `summary.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Summary {
    /// Version of this layout: `SCHEMA_VERSION`.
    pub schema_version: u32,
    /// The scene's name.
    pub scene: String,
    /// Path of the scene file, as given.
    pub scene_file: String,
    /// SHA-256 of the scene file's text, hex.
    pub scene_sha256: String,
    /// Version of this harness (the crate's).
    pub harness_version: String,
    /// The scene's own law.
    pub analytic: AnalyticSummary,
    /// Each engine that ran the scene (empty with `--analytic-only`).
    pub engines: Vec<EngineEntry>,
    /// Each engine asked for that the scene leaves out (its `[engine] engines`), with its one `not compared`
    /// verdict when judged (absent when every engine asked for ran).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub not_run: Vec<NotRunEntry>,
    /// Every law and friction model on the same scene (empty unless asked for).
    pub laws: Vec<AnalyticSummary>,
}

/// One engine's side of a summary.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EngineEntry {
    /// The engine.
    pub engine: EngineId,
    /// Its version as built here.
    pub version: String,
    /// What it was asked for.
    pub settings: EngineSettings,
    /// Its run.
    pub run: EngineSummary,
    /// The run against the like-for-like reference (Newton + Coulomb).
    pub comparison: Comparison,
    /// The gate's verdict on every metric (`null` without an agreement file).
    #[serde(default)]
    pub verdicts: Option<Vec<Verdict>>,
    /// What the entry leaves out of a run with more impacts than the scene's `analytic.max_impacts` (absent:
    /// nothing is left out).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub truncated: Option<Truncated>,
}

/// An engine entry cut at the scene's `analytic.max_impacts`, the bound the exact side's run obeys: the engine's
/// impacts and its unpaired (`extra`) impacts beyond that many are counted, not listed (the pairs and missing
/// impacts are bounded by the reference's impacts already). A pair's `engine` index may then point past the list.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Truncated {
    /// Impacts and unpaired impacts listed at most: `analytic.max_impacts`.
    pub kept: usize,
    /// Impacts the engine run detected.
    pub impacts: usize,
    /// Engine impacts with no reference impact before the horizon.
    pub extra: usize,
}

/// An engine that was asked for and did not run the scene.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct NotRunEntry {
    /// The engine.
    pub engine: EngineId,
    /// Its version as built here.
    pub version: String,
    /// Its verdict (`not compared`; `null` without an agreement file).
    #[serde(default)]
    pub verdicts: Option<Vec<Verdict>>,
}

/// An engine's run in a summary.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EngineSummary {
    /// Steps taken.
    pub steps: usize,
    /// How well the collision shape represents the exact one.
    pub shape: ShapeReport,
    /// Impacts in time order (see `engine::detect` for the definition).
    pub impacts: Vec<EngineImpact>,
    /// The body's state where the run ended.
    pub final_state: FinalState,
    /// Largest penetration of the exact shape into any line over the run (m, >= 0).
    pub max_penetration: f64,
    /// Problems met in the run (a degenerate collision polygon, a run stopped early, a deep penetration).
    pub notes: Vec<crate::trace::EngineNote>,
    /// Persistent contact: per-obstacle totals, phases, transitions.
    pub contact: ContactSummary,
}

/// An engine impact: the shared impact keys plus what only the engine has.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EngineImpact {
    /// The impact keys both sides share.
    #[serde(flatten)]
    pub record: ImpactRecord,
    /// Gap of the exact shape at the start of the impact window (m; negative: penetrating).
    pub gap_start: f64,
    /// Deepest penetration during the window (m).
    pub penetration: f64,
    /// Steps in the impact window.
    pub window_steps: usize,
    /// The window was cut at `max_impact_steps`.
    pub capped: bool,
}

/// The analytic side of a summary.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct AnalyticSummary {
    /// Impact law.
    pub law: ImpactLaw,
    /// Friction model.
    pub friction: FrictionModel,
    /// Coefficient of restitution `e`.
    pub restitution: f64,
    /// Friction coefficient `mu`.
    pub mu: f64,
    /// How flight between impacts was integrated.
    pub flight: FlightMethod,
    /// Impacts in time order (in the `laws` table, the first [`LAW_IMPACTS_KEPT`] of them).
    pub impacts: Vec<ImpactRecord>,
    /// How many impacts the run resolved (more than `impacts` holds where the laws table cut the list).
    #[serde(default)]
    pub impacts_total: usize,
    /// Why the run stopped.
    pub termination: Termination,
    /// The body's state where the run ended.
    pub final_state: FinalState,
    /// Persistent contact: per-obstacle totals, phases, transitions, accumulations that led into it.
    pub contact: ContactSummary,
    /// What the integrator reached in persistent contact.
    pub contact_accuracy: ContactAccuracy,
}

/// Accuracy of the persistent-contact integration (Dormand-Prince 8(5,3), see `analytic::persistent`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ContactAccuracy {
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Absolute tolerance of the integrator (in each component's unit).
    pub atol: f64,
    /// Phases of persistent contact integrated.
    pub phases: usize,
    /// Accepted integrator steps in persistent contact.
    pub steps: usize,
    /// Right-hand sides evaluated (each a solve of the contact mode): what the run's budget counts
    /// (`scene::limits::MAX_CONTACT_EVALUATIONS`).
    #[serde(default)]
    pub evaluations: usize,
    /// Largest local error estimate of an accepted step relative to the tolerance (<= 1 by construction).
    pub max_error_ratio: f64,
    /// Largest gap of a closed contact at a step end (m): the drift of the contact constraint.
    pub max_constraint_drift: f64,
}

/// Impacts of each variant of the `laws` table kept in the summary: the report uses the first few, and with
/// every impact of twelve variants a summary grew to 1 GB at 10^5 impacts. The scene's own run keeps all.
pub const LAW_IMPACTS_KEPT: usize = 100;

fn names(scene: &crate::scene::Scene) -> Vec<&str> {
    scene.obstacles.iter().map(|o| o.name.as_str()).collect()
}

impl AnalyticSummary {
    fn new(a: &AnalyticRun, scene: &crate::scene::Scene) -> Self {
        let flight = scene.analytic.flight;
        let tol = scene.analytic.contact_tolerance;
        AnalyticSummary {
            law: a.law.law,
            friction: a.law.friction,
            restitution: a.law.restitution,
            mu: a.law.mu,
            flight,
            impacts: a.impacts.clone(),
            impacts_total: a.impacts.len(),
            termination: a.termination.clone(),
            final_state: a.final_state.clone(),
            contact: ContactSummary::new(&a.contact, &names(scene)),
            contact_accuracy: ContactAccuracy {
                rtol: tol.rtol,
                atol: tol.atol,
                phases: a.stats.contact_phases,
                steps: a.stats.contact_steps,
                evaluations: a.stats.contact_evaluations,
                max_error_ratio: a.stats.contact_max_error,
                max_constraint_drift: a.stats.contact_max_drift,
            },
        }
    }
}

impl EngineSummary {
    /// The run with its first `kept` impacts.
    fn new(e: &EngineRun, scene: &crate::scene::Scene, kept: usize) -> Self {
        EngineSummary {
            steps: e.steps,
            shape: e.shape.clone(),
            impacts: e
                .impacts
                .iter()
                .take(kept)
                .zip(&e.impact_details)
                .map(|(r, d)| EngineImpact {
                    record: r.clone(),
                    gap_start: d.gap_start,
                    penetration: d.penetration,
                    window_steps: d.steps,
                    capped: d.capped,
                })
                .collect(),
            final_state: e.final_state.clone(),
            max_penetration: e.max_penetration,
            notes: e.notes.clone(),
            contact: ContactSummary::new(&e.contact, &names(scene)),
        }
    }
}

impl Summary {
    /// The summary of one scene's run, with each engine's verdicts when judged (`verdicts`: every engine's, as
    /// [`crate::gate::Gate::judge`] gives them).
    pub fn new(r: &RunResult, verdicts: Option<&[Verdict]>) -> Summary {
        Summary {
            schema_version: SCHEMA_VERSION,
            scene: r.scene.name.clone(),
            scene_file: r.scene.source.display().to_string(),
            scene_sha256: r.scene.source_hash(),
            harness_version: env!("CARGO_PKG_VERSION").to_string(),
            analytic: AnalyticSummary::new(&r.analytic, &r.scene),
            engines: r
                .engines
                .iter()
                .map(|e| {
                    let kept = r.scene.analytic.max_impacts;
                    let (impacts, extra) = (e.run.impacts.len(), e.comparison.extra.len());
                    let mut entry = EngineEntry {
                        engine: e.engine,
                        version: crate::engine::version(e.engine).to_string(),
                        settings: EngineSettings::of(e.engine, &r.scene),
                        run: EngineSummary::new(&e.run, &r.scene, kept),
                        comparison: e.comparison.clone(),
                        verdicts: verdicts.map(|vs| vs.iter().filter(|v| v.engine == e.engine).cloned().collect()),
                        truncated: (impacts.max(extra) > kept).then_some(Truncated { kept, impacts, extra }),
                    };
                    entry.comparison.extra.truncate(kept);
                    entry
                })
                .collect(),
            not_run: r
                .not_run
                .iter()
                .map(|&e| NotRunEntry {
                    engine: e,
                    version: crate::engine::version(e).to_string(),
                    verdicts: verdicts.map(|vs| vs.iter().filter(|v| v.engine == e).cloned().collect()),
                })
                .collect(),
            laws: r
                .laws
                .iter()
                .map(|a| {
                    let mut s = AnalyticSummary::new(a, &r.scene);
                    s.impacts.truncate(LAW_IMPACTS_KEPT);
                    s
                })
                .collect(),
        }
    }

    /// Pretty-printed JSON, newline-terminated.
    pub fn to_json(&self) -> String {
        crate::files::to_json_pretty(self) + "\n"
    }
}

/// What tools read back of a summary: its scene and each engine's verdicts (`xcheck diff`).
#[derive(Clone, Debug, Deserialize)]
pub struct SummaryVerdicts {
    /// The layout's version.
    pub schema_version: u32,
    /// The scene.
    pub scene: String,
    /// Each engine's entry.
    #[serde(default)]
    pub engines: Vec<EngineVerdicts>,
    /// Each engine asked for that did not run the scene (its verdict is `not compared`).
    #[serde(default)]
    pub not_run: Vec<EngineVerdicts>,
}

/// One engine's entry (or [`NotRunEntry`]), as [`SummaryVerdicts`] reads it.
#[derive(Clone, Debug, Deserialize)]
pub struct EngineVerdicts {
    /// The engine.
    pub engine: EngineId,
    /// Its version.
    pub version: String,
    /// Its verdicts, when judged.
    #[serde(default)]
    pub verdicts: Option<Vec<Verdict>>,
}

impl SummaryVerdicts {
    /// Reads summary text; refuses another layout than this program writes.
    pub fn parse(text: &str) -> Result<SummaryVerdicts, String> {
        let s: SummaryVerdicts = serde_json::from_str(text).map_err(|e| format!("not a summary.json: {e}"))?;
        if s.schema_version != SCHEMA_VERSION {
            return Err(format!(
                "summary layout {} (this xcheck reads layout {SCHEMA_VERSION}: make both sets with the same xcheck)",
                s.schema_version
            ));
        }
        for e in s.engines.iter().chain(&s.not_run) {
            if let Some(v) = e.verdicts.iter().flatten().find(|v| v.scene != s.scene || v.engine != e.engine) {
                return Err(format!(
                    "a verdict of {}/{} in the entry of {}/{}: not a summary this program wrote",
                    v.engine, v.scene, e.engine, s.scene
                ));
            }
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {}
