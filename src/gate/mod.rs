//! The CI gate: agreement tolerances per scene and metric, verdicts, and their JUnit / Markdown renderings.
//!
//! A tolerance file (`reference/tolerances.toml`) has a `[default]` table and `[scenes.<name>]` tables that
//! override some of its values. Every metric is a non-negative bound on a non-negative measured value; `inf`
//! switches a metric off for a scene (its comment must say why).

pub mod render;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::compare::Comparison;

/// Bounds for one scene; `None` inherits from `[default]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Only the first N reference impacts count (pairs, missing and extra up to the N-th impact's time).
    pub first_impacts: Option<usize>,
    /// |t_engine - t_reference| (s).
    pub impact_time: Option<f64>,
    /// |Lambda_N error| relative to the reference.
    pub lambda_n_rel: Option<f64>,
    /// |Lambda_H error| relative to max(|Lambda_H|, 5 % Lambda_N) of the reference.
    pub lambda_h_rel: Option<f64>,
    /// |gN'_E error| (m/s).
    pub g_ne: Option<f64>,
    /// |gH'_E error| (m/s).
    pub g_he: Option<f64>,
    /// |impact energy change error| (J).
    pub delta_energy: Option<f64>,
    /// Reference impacts the engine misses, and engine impacts the reference does not have (counts).
    pub missing_impacts: Option<f64>,
    pub extra_impacts: Option<f64>,
    /// Largest centre-of-mass distance between the runs (m) and angle difference (rad).
    pub position_max: Option<f64>,
    pub angle_max: Option<f64>,
    /// Largest penetration of the exact shape at the engine's pose (m).
    pub max_penetration: Option<f64>,
    /// |engine energy drift - reference energy drift| at the horizon (J).
    pub energy_drift: Option<f64>,
    /// Persistent contact: largest |time sticking| and |time sliding| difference over the obstacles (s).
    pub sticking_time: Option<f64>,
    pub sliding_time: Option<f64>,
    /// |t_engine - t_reference| of paired stick/slip/open/close transitions (s).
    pub transition_time: Option<f64>,
    /// Reference transitions the engine does not have, and engine transitions the reference does not (counts).
    pub missing_transitions: Option<f64>,
    pub extra_transitions: Option<f64>,
    /// |friction work error| relative to the reference's (floored at 1 mJ).
    pub friction_work_rel: Option<f64>,
    /// RMS normal-force error relative to the reference's RMS force, worst obstacle.
    pub normal_force_rel: Option<f64>,
    /// With a vibrating platform: |friction work per cycle error| relative to the reference's, in steady state.
    pub cycle_work_rel: Option<f64>,
}

/// A whole tolerance file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerances {
    pub default: Bounds,
    #[serde(default)]
    pub scenes: BTreeMap<String, Bounds>,
}

/// A tolerance file that cannot be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}: {message}")]
pub struct ToleranceError {
    pub file: PathBuf,
    pub message: String,
}

/// Names of the gated metrics, in report order.
pub const METRICS: [&str; 20] = [
    "impact_time",
    "lambda_n_rel",
    "lambda_h_rel",
    "g_ne",
    "g_he",
    "delta_energy",
    "missing_impacts",
    "extra_impacts",
    "position_max",
    "angle_max",
    "max_penetration",
    "energy_drift",
    "sticking_time",
    "sliding_time",
    "transition_time",
    "missing_transitions",
    "extra_transitions",
    "friction_work_rel",
    "normal_force_rel",
    "cycle_work_rel",
];

impl Bounds {
    fn get(&self, metric: &str) -> Option<f64> {
        match metric {
            "impact_time" => self.impact_time,
            "lambda_n_rel" => self.lambda_n_rel,
            "lambda_h_rel" => self.lambda_h_rel,
            "g_ne" => self.g_ne,
            "g_he" => self.g_he,
            "delta_energy" => self.delta_energy,
            "missing_impacts" => self.missing_impacts,
            "extra_impacts" => self.extra_impacts,
            "position_max" => self.position_max,
            "angle_max" => self.angle_max,
            "max_penetration" => self.max_penetration,
            "energy_drift" => self.energy_drift,
            "sticking_time" => self.sticking_time,
            "sliding_time" => self.sliding_time,
            "transition_time" => self.transition_time,
            "missing_transitions" => self.missing_transitions,
            "extra_transitions" => self.extra_transitions,
            "friction_work_rel" => self.friction_work_rel,
            "normal_force_rel" => self.normal_force_rel,
            "cycle_work_rel" => self.cycle_work_rel,
            _ => None,
        }
    }
}

impl Tolerances {
    /// Loads and checks a tolerance file: every default given, every bound a non-negative number.
    pub fn load(path: &Path) -> Result<Tolerances, ToleranceError> {
        let err = |message: String| ToleranceError { file: path.to_path_buf(), message };
        let text = std::fs::read_to_string(path).map_err(|e| err(format!("cannot read: {e}")))?;
        let t: Tolerances = toml::from_str(&text).map_err(|e| err(e.to_string().trim().to_string()))?;
        for m in METRICS {
            match t.default.get(m) {
                None => return Err(err(format!("[default] needs `{m}` (a non-negative number, or inf)"))),
                Some(v) if !(v >= 0.0) => return Err(err(format!("[default] `{m}` = {v}: expected a number >= 0"))),
                _ => {}
            }
        }
        for (scene, b) in &t.scenes {
            for m in METRICS {
                if let Some(v) = b.get(m) {
                    if !(v >= 0.0) {
                        return Err(err(format!("[scenes.{scene}] `{m}` = {v}: expected a number >= 0")));
                    }
                }
            }
        }
        Ok(t)
    }

    /// The bound of `metric` for `scene`.
    pub fn bound(&self, scene: &str, metric: &str) -> f64 {
        self.scenes.get(scene).and_then(|b| b.get(metric)).or(self.default.get(metric)).unwrap_or(f64::INFINITY)
    }

    fn first_impacts(&self, scene: &str) -> Option<usize> {
        self.scenes.get(scene).and_then(|b| b.first_impacts).or(self.default.first_impacts)
    }
}

/// One metric of one scene against its bound.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    pub scene: String,
    pub metric: String,
    pub value: f64,
    pub bound: f64,
    pub pass: bool,
}

/// Evaluates a scene's comparison against the tolerances.
pub fn evaluate(scene: &str, c: &Comparison, tol: &Tolerances) -> Vec<Verdict> {
    // Which pairs, missing and extra impacts count.
    let first = tol.first_impacts(scene);
    let in_scope = |analytic_index: usize| first.is_none_or(|n| analytic_index < n);
    let pairs: Vec<_> = c.pairs.iter().filter(|p| in_scope(p.analytic)).collect();
    let t_last = match first {
        Some(n) => c.pairs.iter().filter(|p| p.analytic + 1 == n).map(|p| p.t_engine).next().unwrap_or(c.horizon),
        None => f64::INFINITY,
    };
    let worst = crate::compare::ImpactErrors::worst(pairs.iter().map(|p| &p.errors));
    let missing = c.missing.iter().filter(|m| in_scope(m.index)).count() as f64;
    let extra = c.extra.iter().filter(|e| e.t <= t_last).count() as f64;
    let values = [
        worst.time_error,
        worst.lambda_n_rel_error,
        worst.lambda_h_rel_error,
        worst.g_ne_error,
        worst.g_he_error,
        worst.delta_energy_error,
        missing,
        extra,
        c.run.position_error_max,
        c.run.angle_error_max,
        c.run.max_penetration,
        c.run.energy_drift_error.abs(),
        c.contact.sticking_time_error_max,
        c.contact.sliding_time_error_max,
        c.contact.transition_time_error_max,
        c.contact.missing.len() as f64,
        c.contact.extra.len() as f64,
        c.contact.friction_work_rel_error,
        c.contact.normal_force_rel_rms_error,
        c.contact.friction_work_per_cycle.map_or(0.0, |[r, e]| (e - r).abs() / r.abs().max(1e-6)),
    ];
    METRICS
        .iter()
        .zip(values)
        .map(|(&metric, value)| {
            let bound = tol.bound(scene, metric);
            Verdict { scene: scene.to_string(), metric: metric.to_string(), value, bound, pass: value <= bound }
        })
        .collect()
}
