//! `summary.json`: the machine-readable result of one scene (its layout: docs/summary-json.md).

use serde::{Deserialize, Serialize};

use crate::analytic::AnalyticRun;
use crate::compare::Comparison;
use crate::engine::{EngineRun, ShapeReport};
use crate::model::{FlightMethod, FrictionModel, ImpactLaw};
use crate::scene::Precision;
use crate::sides::RunResult;
use crate::trace::{ContactSummary, FinalState, ImpactRecord, Termination};

/// Version of the summary layout; bumped on any incompatible change.
pub const SCHEMA_VERSION: u32 = 1;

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
    /// Version of rapier2d the engine side is built against: [`crate::engine::RAPIER_VERSION`].
    pub rapier_version: String,
    /// The scene's own law.
    pub analytic: AnalyticSummary,
    /// The engine side; `null` with `--analytic-only`.
    pub engine: Option<EngineSummary>,
    /// The engine against the like-for-like reference (Newton + Coulomb); `null` with `--analytic-only`.
    pub comparison: Option<Comparison>,
    /// Every law and friction model on the same scene (empty unless asked for).
    pub laws: Vec<AnalyticSummary>,
    /// The gate's verdict on every metric (`null` without the engine side or an agreement file).
    #[serde(default)]
    pub verdicts: Option<Vec<crate::gate::Verdict>>,
}

/// The engine side of a summary.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EngineSummary {
    /// Which rapier build ran the scene.
    pub precision: Precision,
    /// Engine time step (s).
    pub dt: f64,
    /// Solver iterations per step.
    pub solver_iterations: usize,
    /// Points sampled on a parabolic arc (`engine.polygon_vertices`; unused by other shapes).
    pub polygon_vertices: usize,
    /// Whether full continuous collision detection was on for the body.
    pub ccd: bool,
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
    /// Impacts in time order.
    pub impacts: Vec<ImpactRecord>,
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
    /// Largest local error estimate of an accepted step relative to the tolerance (<= 1 by construction).
    pub max_error_ratio: f64,
    /// Largest gap of a closed contact at a step end (m): the drift of the contact constraint.
    pub max_constraint_drift: f64,
}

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
            termination: a.termination.clone(),
            final_state: a.final_state.clone(),
            contact: ContactSummary::new(&a.contact, &names(scene)),
            contact_accuracy: ContactAccuracy {
                rtol: tol.rtol,
                atol: tol.atol,
                phases: a.stats.contact_phases,
                steps: a.stats.contact_steps,
                max_error_ratio: a.stats.contact_max_error,
                max_constraint_drift: a.stats.contact_max_drift,
            },
        }
    }
}

impl EngineSummary {
    fn new(e: &EngineRun, scene: &crate::scene::Scene) -> Self {
        let s = &scene.engine;
        EngineSummary {
            precision: s.precision,
            dt: s.dt,
            solver_iterations: s.solver_iterations,
            polygon_vertices: s.polygon_vertices,
            ccd: s.ccd,
            steps: e.steps,
            shape: e.shape.clone(),
            impacts: e
                .impacts
                .iter()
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
    /// The summary of one scene's run (no verdicts: see [`Summary::with_verdicts`]).
    pub fn from_run(r: &RunResult) -> Summary {
        Summary {
            schema_version: SCHEMA_VERSION,
            scene: r.scene.name.clone(),
            scene_file: r.scene.source.display().to_string(),
            scene_sha256: r.scene.source_hash(),
            harness_version: env!("CARGO_PKG_VERSION").to_string(),
            rapier_version: crate::engine::RAPIER_VERSION.to_string(),
            analytic: AnalyticSummary::new(&r.analytic, &r.scene),
            engine: r.engines.first().map(|e| EngineSummary::new(&e.run, &r.scene)),
            comparison: r.engines.first().map(|e| e.comparison.clone()),
            laws: r.laws.iter().map(|a| AnalyticSummary::new(a, &r.scene)).collect(),
            verdicts: None,
        }
    }

    /// The summary with the gate's verdicts.
    pub fn with_verdicts(mut self, verdicts: Option<&[crate::gate::Verdict]>) -> Summary {
        self.verdicts = verdicts.map(<[_]>::to_vec);
        self
    }

    /// Pretty-printed JSON, newline-terminated.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("summary serializes") + "\n"
    }
}

#[cfg(test)]
mod tests {}
