//! `summary.json`: the machine-readable result of one scene (schema documented in README.md).

use serde::{Deserialize, Serialize};

use crate::analytic::flight::FlightMethod;
use crate::analytic::laws::{FrictionModel, ImpactLaw};
use crate::pipeline::RunResult;
use crate::trace::{FinalState, ImpactRecord, Termination};

/// Version of the summary layout; bumped on any incompatible change.
pub const SCHEMA_VERSION: u32 = 1;

/// Top level of `summary.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Summary {
    pub schema_version: u32,
    pub scene: String,
    pub scene_file: String,
    pub scene_sha256: String,
    pub harness_version: String,
    pub analytic: AnalyticSummary,
}

/// The analytic side of a summary.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct AnalyticSummary {
    pub law: ImpactLaw,
    pub friction: FrictionModel,
    pub restitution: f64,
    pub mu: f64,
    pub flight: FlightMethod,
    pub impacts: Vec<ImpactRecord>,
    pub termination: Termination,
    pub final_state: FinalState,
}

impl Summary {
    pub fn from_run(r: &RunResult) -> Summary {
        let a = &r.analytic;
        Summary {
            schema_version: SCHEMA_VERSION,
            scene: r.scene.name.clone(),
            scene_file: r.scene.source.display().to_string(),
            scene_sha256: r.scene.source_hash(),
            harness_version: env!("CARGO_PKG_VERSION").to_string(),
            analytic: AnalyticSummary {
                law: a.law.law,
                friction: a.law.friction,
                restitution: a.law.restitution,
                mu: a.law.mu,
                flight: r.scene.analytic.flight,
                impacts: a.impacts.clone(),
                termination: a.termination.clone(),
                final_state: a.final_state.clone(),
            },
        }
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("summary serializes") + "\n"
    }
}
