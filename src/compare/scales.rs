//! The scene's own scales, against which the gate expresses agreement: a time step, a body size, an energy.
//!
//! "The engine agrees with exact mechanics" is a statement relative to what the scene is: an impact 1 ms late
//! is one step at `dt = 1e-3` s but ten at `1e-4` s; 1 cm of position error is nothing for a 1 m body and
//! everything for a 1 cm one; 1 mJ of friction work is noise in a 2 kJ impact and the whole story in a body
//! that barely moves. Speeds are taken per impact (the approach speed of each reference impact).

use serde::{Deserialize, Serialize};

use crate::analytic::AnalyticRun;
use crate::scene::Scene;
use crate::trace::StateSample;

/// Scales of one scene (SI units).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SceneScales {
    /// The engine's time step `dt` (s).
    pub step: f64,
    /// The body's size `L`: largest distance of a material point from its centre of mass (m).
    pub length: f64,
    /// The scene's energy scale `E = max(T_max, m |g| L, |W_f|)` (J): the largest kinetic energy the reference
    /// run carries (sampled on the engine's grid), the work of the body's weight over its own size (what a
    /// body at rest or pressed into a contact exchanges), and the reference's total friction work (the energy
    /// a driven contact dissipates).
    pub energy: f64,
}

impl SceneScales {
    /// Measures the scales from the scene and the reference run, up to `horizon`; `on_grid` is the reference on
    /// the engine's grid (`compare::grid::on_engine_grid`), reused where it covers the scene's grid.
    ///
    /// Nothing here is the engine's: a runaway engine (1.5e8 J gained at 99 km/s) must read against the scene's
    /// energy, not against its own. The kinetic energy is the reference's on the scene's grid `k dt` up to the
    /// horizon; where the engine's run stopped early its grid is extended with the reference's own samples, so
    /// the scale does not shrink with the run either. Without samples (`on_grid` empty: none recorded or none
    /// taken) the start's kinetic energy stands for it.
    pub fn measure(scene: &Scene, reference: &AnalyticRun, on_grid: &[StateSample], horizon: f64) -> SceneScales {
        let body = &scene.body;
        let length = body.shape.bounding_radius();
        let dt = scene.engine.dt;
        let covered = on_grid.iter().take_while(|r| r.t <= horizon);
        let mut kinetic = covered.clone().map(|r| r.kinetic_energy).fold(body.kinetic_energy(&scene.initial), f64::max);
        if !on_grid.is_empty() {
            let last = (horizon / dt + 1e-9).floor() as usize;
            for k in covered.count()..=last {
                kinetic = kinetic.max(body.kinetic_energy(&reference.trajectory.state_at(k as f64 * dt)));
            }
        }
        let weight = body.mass * scene.gravity.norm() * length;
        let friction = reference.contact.total_friction_work().abs();
        SceneScales { step: dt, length, energy: kinetic.max(weight).max(friction) }
    }
}

#[cfg(test)]
mod tests {
    use crate::engine::{simulate, EngineOptions};
    use crate::gate::metric::{measure, ImpactScope, Metric};
    use crate::model::EngineId;

    /// A runaway engine run (every sample after the first bounce at 99 km/s, 1.5e8 J more than the scene has)
    /// is measured against the same energy scale as the engine's honest run, so its drift reads as the millions
    /// of scales it is, not as a per cent of its own energy; and a run that stopped half-way has the same scale.
    #[test]
    fn a_runaway_engine_does_not_scale_its_own_energy_away() {
        let scene = crate::scene::testing::disk_on_floor(1.0, 0.03, 0.001, 1.0, 0.25);
        let reference = crate::analytic::simulate(&scene);
        let honest =
            simulate(EngineId::Rapier2d, &scene, &EngineOptions { record_samples: true, ..Default::default() });
        let mut runaway = honest.clone();
        let t_bounce = honest.impacts[0].t;
        for s in runaway.samples.iter_mut().filter(|s| s.t > t_bounce) {
            s.state.velocity = nalgebra::Vector2::new(0.0, 99_000.0);
            s.kinetic_energy = 0.5 * scene.body.mass * 99_000.0_f64.powi(2);
        }
        let mut stopped = honest.clone();
        stopped.samples.truncate(honest.samples.len() / 2);
        let [h, r, s] = [&honest, &runaway, &stopped].map(|e| crate::compare::compare(&scene, &reference, e));
        let drift = |c: &crate::compare::Comparison| {
            measure(c, ImpactScope::default()).into_iter().find(|(m, _)| *m == Metric::EnergyDrift).unwrap().1
        };
        let (dh, dr) = (drift(&h), drift(&r));
        println!(
            "energy scale: honest {:.4e} J, runaway {:.4e} J, stopped half-way {:.4e} J; drift: honest {:.3e} J \
             ({:.3e} scales), runaway {:.3e} J ({:.3e} scales)",
            h.scales.energy, r.scales.energy, s.scales.energy, dh.raw, dh.value, dr.raw, dr.value
        );
        assert_eq!(h.scales, r.scales);
        assert_eq!(h.scales, s.scales);
        assert!(dr.raw > 1.4e8 && dr.value > 1e6, "{dr:?}");
        assert!(dh.value < 0.5, "{dh:?}");
    }
}
