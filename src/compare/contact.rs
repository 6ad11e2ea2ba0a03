//! Persistent contact side by side: time sticking and sliding per obstacle, friction work, the normal force
//! over time, and the stick/slip transitions paired by obstacle and kind.

use serde::{Deserialize, Serialize};

use crate::scene::Scene;
use crate::trace::contact::interpolate;
use crate::trace::{ContactHistory, ContactMode, ContactTransition, TransitionKind};

/// One obstacle's persistent contact on both sides (`[reference, engine]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObstacleContactComparison {
    /// Name of the obstacle.
    pub obstacle: String,
    /// Time in persistent contact over the run, `[reference, engine]` (s).
    pub time_in_contact: [f64; 2],
    /// Time sticking over the run, `[reference, engine]` (s).
    pub time_sticking: [f64; 2],
    /// Time sliding over the run, `[reference, engine]` (s).
    pub time_sliding: [f64; 2],
    /// Time in frictionless contact over the run (neither sticking nor sliding), `[reference, engine]` (s).
    #[serde(default)]
    pub time_frictionless: [f64; 2],
    /// Friction work in persistent contact over the run, `[reference, engine]` (J, <= 0 up to round-off).
    pub friction_work: [f64; 2],
    /// RMS of the reference normal force over the engine's contact samples (N).
    pub normal_force_rms: f64,
    /// RMS of the normal-force difference `engine - reference` over the engine's contact samples (N).
    pub normal_force_rms_error: f64,
    /// Engine contact samples compared.
    pub samples: usize,
}

/// A reference transition matched with an engine transition of the same kind on the same obstacle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TransitionPair {
    /// Name of the obstacle.
    pub obstacle: String,
    /// The kind of both transitions.
    pub kind: TransitionKind,
    /// Time of the reference transition (s).
    pub t_reference: f64,
    /// Time of the engine transition (s).
    pub t_engine: f64,
}

/// The contact comparison of one scene.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactComparison {
    /// Per obstacle, in scene order.
    pub obstacles: Vec<ObstacleContactComparison>,
    /// Transitions paired by obstacle and kind, in reference time order.
    pub pairs: Vec<TransitionPair>,
    /// Reference transitions with no engine counterpart, before the horizon.
    pub missing: Vec<ContactTransition>,
    /// Engine transitions with no reference counterpart, before the horizon.
    pub extra: Vec<ContactTransition>,
    /// Window within which two transitions pair (s).
    pub window: f64,
    /// Largest |t_engine - t_reference| over the pairs (s).
    pub transition_time_error_max: f64,
    /// Largest difference of time sticking over the obstacles (s).
    pub sticking_time_error_max: f64,
    /// Largest difference of time sliding over the obstacles (s).
    pub sliding_time_error_max: f64,
    /// Largest difference of time in frictionless contact over the obstacles (s).
    #[serde(default)]
    pub frictionless_time_error_max: f64,
    /// Total friction work of the reference (J).
    pub friction_work_reference: f64,
    /// Total friction work of the engine (J).
    pub friction_work_engine: f64,
    /// `|W_f,engine - W_f,ref| / max(|W_f,ref|, 1 mJ)`: floored so that a scene with almost no friction work does
    /// not divide by ~0.
    pub friction_work_rel_error: f64,
    /// Largest normal-force RMS error relative to the reference's RMS force, over the obstacles.
    pub normal_force_rel_rms_error: f64,
    /// With a vibrating platform: its period (s).
    pub vibration_period: Option<f64>,
    /// Whole cycles averaged over: those in the run's second half, not necessarily a steady state
    /// ([`Self::cycle_friction_work`] shows whether it is one); 0 without a vibrating platform.
    pub cycles: usize,
    /// Friction work per cycle `[reference, engine]` (J per cycle, <= 0), when at least one whole cycle fits.
    pub friction_work_per_cycle: Option<[f64; 2]>,
    /// With a vibrating platform: the friction work of every whole cycle from the start, per obstacle.
    #[serde(default)]
    pub cycle_friction_work: Vec<CycleFrictionWork>,
}

/// The friction work of one platform cycle `[start, start + period]`, per obstacle in scene order,
/// `[reference, engine]` (J, <= 0).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CycleFrictionWork {
    /// Start of the cycle (s).
    pub start: f64,
    /// Friction work in the cycle, `[reference, engine]`, each per obstacle in scene order (J, <= 0).
    pub work: [Vec<f64>; 2],
}

/// Obstacle `i`'s cumulative friction work at every time of `times`, interpolated between its samples.
fn friction_work_on(h: &ContactHistory, i: usize, times: &[f64]) -> Vec<f64> {
    let series: Vec<(f64, f64)> =
        h.samples.iter().filter(|s| s.obstacle_index == i).map(|s| (s.t, s.friction_work)).collect();
    times.iter().map(|&t| interpolate(&series, t)).collect()
}

/// Transitions pair when they are this close: 20 engine steps, at least 20 ms (as impacts do).
pub fn transition_window(scene: &Scene) -> f64 {
    super::pairing::match_window(scene)
}

/// The reference force on obstacle `i` at `t`: interpolated between its `(t, normal force)` samples where it is
/// in contact, else 0.
fn force_at(h: &ContactHistory, series: &[(f64, f64)], i: usize, t: f64) -> f64 {
    let in_contact = h.phases.iter().any(|p| p.obstacle_index == i && p.start <= t && t <= p.end);
    if in_contact {
        interpolate(series, t)
    } else {
        0.0
    }
}

/// Compares the persistent contact of the reference and the engine up to `horizon`.
pub fn compare(scene: &Scene, reference: &ContactHistory, engine: &ContactHistory, horizon: f64) -> ContactComparison {
    let window = transition_window(scene);
    let mut out = ContactComparison { window, ..Default::default() };
    for (i, line) in scene.obstacles.iter().enumerate() {
        let ref_series: Vec<(f64, f64)> =
            reference.samples.iter().filter(|s| s.obstacle_index == i).map(|s| (s.t, s.normal_force)).collect();
        let (mut sum_ref, mut sum_err, mut n) = (0.0, 0.0, 0usize);
        for s in engine.samples.iter().filter(|s| s.obstacle_index == i && s.t <= horizon) {
            let r = force_at(reference, &ref_series, i, s.t);
            sum_ref += r * r;
            sum_err += (s.normal_force - r).powi(2);
            n += 1;
        }
        let rms = |x: f64| if n > 0 { (x / n as f64).sqrt() } else { 0.0 };
        let both = |f: &dyn Fn(&ContactHistory) -> f64| [f(reference), f(engine)];
        let o = ObstacleContactComparison {
            obstacle: line.name.clone(),
            // Up to the horizon: the reference has nothing after it to compare with.
            time_in_contact: both(&|h| h.time_in_until(i, horizon, |_| true)),
            time_sticking: both(&|h| h.time_in_until(i, horizon, |m| m == ContactMode::Stick)),
            time_sliding: both(&|h| h.time_in_until(i, horizon, ContactMode::is_slip)),
            time_frictionless: both(&|h| h.time_in_until(i, horizon, |m| m == ContactMode::Frictionless)),
            friction_work: both(&|h| h.friction_work.get(i).copied().unwrap_or(0.0)),
            normal_force_rms: rms(sum_ref),
            normal_force_rms_error: rms(sum_err),
            samples: n,
        };
        out.sticking_time_error_max = out.sticking_time_error_max.max((o.time_sticking[1] - o.time_sticking[0]).abs());
        out.sliding_time_error_max = out.sliding_time_error_max.max((o.time_sliding[1] - o.time_sliding[0]).abs());
        let frictionless = (o.time_frictionless[1] - o.time_frictionless[0]).abs();
        out.frictionless_time_error_max = out.frictionless_time_error_max.max(frictionless);
        if o.normal_force_rms > 0.0 {
            out.normal_force_rel_rms_error =
                out.normal_force_rel_rms_error.max(o.normal_force_rms_error / o.normal_force_rms);
        }
        out.obstacles.push(o);
    }
    out.friction_work_reference = reference.total_friction_work();
    out.friction_work_engine = engine.total_friction_work();
    out.friction_work_rel_error =
        (out.friction_work_engine - out.friction_work_reference).abs() / out.friction_work_reference.abs().max(1e-3);
    if let Some(f) = scene.obstacles.iter().map(|l| l.motion).find(|m| m.frequency > 0.0 && m.amplitude.norm() > 0.0) {
        let period = 1.0 / f.frequency;
        let end = horizon.min(scene.duration);
        let cycles = (0.5 * end / period).floor() as usize;
        out.vibration_period = Some(period);
        out.cycles = cycles;
        let bounds: Vec<f64> = (0..=(end / period).floor() as usize).map(|k| k as f64 * period).collect();
        let per_obstacle = |h: &ContactHistory| -> Vec<Vec<f64>> {
            (0..scene.obstacles.len()).map(|i| friction_work_on(h, i, &bounds)).collect()
        };
        let (w_ref, w_eng) = (per_obstacle(reference), per_obstacle(engine));
        let diff = |w: &[Vec<f64>], k: usize| w.iter().map(|o| o[k + 1] - o[k]).collect::<Vec<f64>>();
        out.cycle_friction_work = (0..bounds.len().saturating_sub(1))
            .map(|k| CycleFrictionWork { start: bounds[k], work: [diff(&w_ref, k), diff(&w_eng, k)] })
            .collect();
        if cycles > 0 {
            out.friction_work_per_cycle = Some([
                reference.friction_work_per_cycle(end, period, cycles),
                engine.friction_work_per_cycle(end, period, cycles),
            ]);
        }
    }
    // Pair transitions per obstacle and kind, in time order, nearest first within the window.
    let before = |t: &&ContactTransition| t.t <= horizon;
    let mut used = vec![false; engine.transitions.len()];
    for r in reference.transitions.iter().filter(before) {
        let best = engine
            .transitions
            .iter()
            .enumerate()
            .filter(|(k, e)| !used[*k] && e.obstacle_index == r.obstacle_index && e.kind == r.kind)
            .filter(|(_, e)| (e.t - r.t).abs() <= window)
            .min_by(|a, b| (a.1.t - r.t).abs().total_cmp(&(b.1.t - r.t).abs()));
        match best {
            Some((k, e)) => {
                used[k] = true;
                out.transition_time_error_max = out.transition_time_error_max.max((e.t - r.t).abs());
                out.pairs.push(TransitionPair {
                    obstacle: r.obstacle.clone(),
                    kind: r.kind,
                    t_reference: r.t,
                    t_engine: e.t,
                });
            }
            None => out.missing.push(r.clone()),
        }
    }
    out.extra = engine
        .transitions
        .iter()
        .enumerate()
        .filter(|(k, e)| !used[*k] && e.t <= horizon)
        .map(|(_, e)| e.clone())
        .collect();
    out
}
