//! Error metrics: per impact, and over a run.

use serde::{Deserialize, Serialize};

use crate::engine::EngineRun;
use crate::scene::Scene;
use crate::trace::ImpactRecord;
use crate::trace::StateSample;

/// Differences between an engine impact and its reference impact (engine minus reference).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ImpactErrors {
    /// `t_engine - t_reference` (s).
    pub time_error: f64,
    /// `(Lambda_N,engine - Lambda_N,ref) / Lambda_N,ref`.
    pub lambda_n_rel_error: f64,
    /// `(Lambda_H,engine - Lambda_H,ref) / max(|Lambda_H,ref|, 0.05 Lambda_N,ref)`: relative to the tangential
    /// impulse, floored at 5 % of the normal one so that a near-frictionless impact does not divide by ~0.
    pub lambda_h_rel_error: f64,
    /// Post-impact normal contact velocity difference (m/s).
    pub g_ne_error: f64,
    /// Post-impact tangential contact velocity difference (m/s).
    pub g_he_error: f64,
    /// Difference of the impact's energy change (J).
    pub delta_energy_error: f64,
}

impl ImpactErrors {
    /// The differences of one pair, engine minus reference.
    pub fn between(reference: &ImpactRecord, engine: &ImpactRecord) -> ImpactErrors {
        let n = reference.lambda_n.abs().max(1e-300);
        ImpactErrors {
            time_error: engine.t - reference.t,
            lambda_n_rel_error: (engine.lambda_n - reference.lambda_n) / n,
            lambda_h_rel_error: (engine.lambda_h - reference.lambda_h) / reference.lambda_h.abs().max(0.05 * n),
            g_ne_error: engine.g_ne - reference.g_ne,
            g_he_error: engine.g_he - reference.g_he,
            delta_energy_error: engine.delta_energy - reference.delta_energy,
        }
    }

    /// Largest magnitude of each field.
    pub fn worst<'a>(all: impl Iterator<Item = &'a ImpactErrors>) -> ImpactErrors {
        all.fold(ImpactErrors::default(), |w, e| ImpactErrors {
            time_error: w.time_error.max(e.time_error.abs()),
            lambda_n_rel_error: w.lambda_n_rel_error.max(e.lambda_n_rel_error.abs()),
            lambda_h_rel_error: w.lambda_h_rel_error.max(e.lambda_h_rel_error.abs()),
            g_ne_error: w.g_ne_error.max(e.g_ne_error.abs()),
            g_he_error: w.g_he_error.max(e.g_he_error.abs()),
            delta_energy_error: w.delta_energy_error.max(e.delta_energy_error.abs()),
        })
    }
}

/// Whole-run metrics.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunMetrics {
    /// Largest centre-of-mass distance between the runs over the engine's samples up to the horizon (m).
    pub position_error_max: f64,
    /// Root-mean-square centre-of-mass distance over the engine's samples up to the horizon (m).
    pub position_error_rms: f64,
    /// Largest angle difference between the runs (rad).
    pub angle_error_max: f64,
    /// Root-mean-square angle difference (rad).
    pub angle_error_rms: f64,
    /// First time the centre-of-mass distance exceeds `DIVERGENCE_THRESHOLD`, if it does.
    pub divergence_time: Option<f64>,
    /// The distance used for `divergence_time`: `DIVERGENCE_THRESHOLD` (m).
    pub divergence_threshold: f64,
    /// Largest penetration of the exact shape at the engine's pose (m).
    pub max_penetration: f64,
    /// The engine's total mechanical energy at the horizon (its last sample up to it) minus at the start (J).
    pub energy_drift_engine: f64,
    /// The same for the reference, at the same time (J).
    pub energy_drift_reference: f64,
    /// `energy_drift_engine - energy_drift_reference` (J).
    pub energy_drift_error: f64,
    /// Engine samples compared.
    pub samples: usize,
}

/// Distance at which two runs count as diverged (m).
pub const DIVERGENCE_THRESHOLD: f64 = 0.01;

impl RunMetrics {
    /// Measures an engine run against the reference run on the engine's samples up to `horizon` (s).
    pub fn measure(scene: &Scene, engine: &EngineRun, reference: &[StateSample], horizon: f64) -> RunMetrics {
        let mut m = RunMetrics { divergence_threshold: DIVERGENCE_THRESHOLD, ..RunMetrics::default() };
        let (mut sum_p, mut sum_a) = (0.0, 0.0);
        let energy =
            |s: &crate::model::BodyState| scene.body.kinetic_energy(s) + scene.body.potential_energy(s, &scene.gravity);
        let e0 = energy(&scene.initial);
        for (s, rs) in engine.samples.iter().zip(reference).filter(|(s, _)| s.t <= horizon) {
            let (e, r) = (s.state, rs.state);
            let dp = ((e.position.x - r.position.x).powi(2) + (e.position.y - r.position.y).powi(2)).sqrt();
            let da = (e.angle - r.angle).abs();
            m.position_error_max = m.position_error_max.max(dp);
            m.angle_error_max = m.angle_error_max.max(da);
            sum_p += dp * dp;
            sum_a += da * da;
            m.samples += 1;
            if m.divergence_time.is_none() && dp > DIVERGENCE_THRESHOLD {
                m.divergence_time = Some(s.t);
            }
            m.energy_drift_engine = s.kinetic_energy + s.potential_energy - e0;
            m.energy_drift_reference = rs.kinetic_energy + rs.potential_energy - e0;
        }
        if m.samples > 0 {
            m.position_error_rms = (sum_p / m.samples as f64).sqrt();
            m.angle_error_rms = (sum_a / m.samples as f64).sqrt();
        }
        m.energy_drift_error = m.energy_drift_engine - m.energy_drift_reference;
        m.max_penetration = engine.max_penetration;
        m
    }
}
