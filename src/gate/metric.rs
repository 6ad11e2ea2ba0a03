//! The gated metrics: what each measures, in which of the scene's units, and how it is read off a
//! [`Comparison`].

use serde::{Deserialize, Serialize};

use crate::compare::{Comparison, ImpactPair};

/// Declares [`Metric`] from one table: per metric its doc, name (in files and on the command line), the
/// quantity in words, its [`Unit`] and its importance rank (0 first). Adding a metric is one row here and its
/// measurement in [`measure`].
macro_rules! metrics {
    ($( $(#[$doc:meta])* $variant:ident = $name:literal, $quantity:literal, $unit:ident, $rank:literal; )+) => {
        named_enum! {
            /// One gated quantity. Every metric is a non-negative magnitude; 0 is perfect agreement.
            #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
            pub enum Metric {
                $( $(#[$doc])* $variant = $name ),+
            }
        }

        impl Metric {
            /// What the metric is, in words ("normal impulse").
            pub fn quantity(self) -> &'static str {
                match self {
                    $( Metric::$variant => $quantity ),+
                }
            }

            /// The unit of its value and bounds.
            pub fn unit(self) -> Unit {
                match self {
                    $( Metric::$variant => Unit::$unit ),+
                }
            }

            /// Importance rank, 0 first: what a reader should hear about first when several metrics deviate.
            /// The impact laws' outputs and the dissipation a damper is designed for lead; consequences
            /// (trajectories, timing) and event counts follow.
            pub fn importance(self) -> usize {
                match self {
                    $( Metric::$variant => $rank ),+
                }
            }
        }
    };
}

metrics! {
    /// The share of the scene the engine did not simulate (no step, an early stop, a non-finite state): 0 for a
    /// complete run. A run that did not cover the scene fails the gate whatever the other metrics say.
    EngineRun = "engine_run", "share of the scene not simulated", Relative, 0;
    /// The share of the scene the comparison does not cover: `1 - horizon / duration`, where the exact
    /// reference ended before the scene did (an impact limit, an accumulation without persistent contact, a
    /// budget), or 1 for an engine that was asked for and did not run the scene. A scene that was not compared
    /// fails the gate whatever its other metrics say: an engine cannot agree on what nobody looked at.
    NotCompared = "not_compared", "share of the scene not compared", Relative, 0;
    /// `|t_engine - t_reference|` of paired impacts, in steps.
    ImpactTime = "impact_time", "impact time", Steps, 15;
    /// `|Lambda_N error| / Lambda_N,ref` of paired impacts.
    LambdaNRel = "lambda_n_rel", "normal impulse", Relative, 3;
    /// `|Lambda_H error| / max(|Lambda_H,ref|, 0.05 Lambda_N,ref)` of paired impacts.
    LambdaHRel = "lambda_h_rel", "tangential (friction) impulse", Relative, 2;
    /// `|gN'_E error|` of paired impacts, relative to each impact's approach speed.
    GNe = "g_ne", "normal velocity after impact", ApproachSpeed, 5;
    /// `|gH'_E error|` of paired impacts, relative to each impact's approach speed.
    GHe = "g_he", "tangential velocity after impact", ApproachSpeed, 6;
    /// `|Delta T error|` of paired impacts, relative to the scene's energy scale.
    DeltaEnergy = "delta_energy", "energy change in impact", EnergyScale, 7;
    /// Reference impacts the engine does not have.
    MissingImpacts = "missing_impacts", "impacts missing in the engine", Count, 17;
    /// Engine impacts the reference does not have.
    ExtraImpacts = "extra_impacts", "impacts only in the engine", Count, 18;
    /// Largest centre-of-mass distance between the runs, relative to the body's size.
    PositionMax = "position_max", "position", BodySize, 12;
    /// Largest angle difference between the runs (rad).
    AngleMax = "angle_max", "angle", Radian, 13;
    /// Largest penetration of the exact shape at the engine's pose, relative to the body's size.
    MaxPenetration = "max_penetration", "penetration", BodySize, 14;
    /// `|energy drift engine - energy drift reference|` at the horizon, relative to the energy scale.
    EnergyDrift = "energy_drift", "energy at the end", EnergyScale, 11;
    /// Largest difference of the time spent sticking on an obstacle, in steps.
    StickingTime = "sticking_time", "time sticking", Steps, 9;
    /// Largest difference of the time spent sliding on an obstacle, in steps.
    SlidingTime = "sliding_time", "time sliding", Steps, 10;
    /// Largest difference of the time spent in frictionless contact on an obstacle (which neither sticks nor
    /// slides), in steps.
    ContactTime = "contact_time", "time in frictionless contact", Steps, 9;
    /// Largest `|t_engine - t_reference|` of paired stick/slip/open/close transitions, in steps.
    TransitionTime = "transition_time", "stick/slip transition times", Steps, 16;
    /// Reference contact transitions the engine does not have.
    MissingTransitions = "missing_transitions", "contact transitions missing in the engine", Count, 19;
    /// Engine contact transitions the reference does not have.
    ExtraTransitions = "extra_transitions", "contact transitions only in the engine", Count, 20;
    /// `|W_f,engine - W_f,ref|` (total friction work), relative to the energy scale.
    FrictionWork = "friction_work", "friction work", EnergyScale, 4;
    /// RMS normal-force error relative to the reference's RMS force, worst obstacle.
    NormalForceRel = "normal_force_rel", "normal force (RMS)", Relative, 8;
    /// With a vibrating platform: `|friction work per cycle error|` relative to the reference's.
    CycleWorkRel = "cycle_work_rel", "friction work per platform cycle", Relative, 1;
}

named_enum! {
    /// The unit a metric's value (and its bounds) is expressed in.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Unit {
        /// Engine time steps `dt`.
        Steps = "steps",
        /// The body's size `L` (its bounding radius).
        BodySize = "body-size",
        /// The approach speed `|(gN_A, gH_A)|` of the impact it is measured on.
        ApproachSpeed = "approach-speed",
        /// The scene's energy scale (see [`crate::compare::SceneScales`]).
        EnergyScale = "energy-scale",
        /// A ratio to the reference's own value.
        Relative = "relative",
        /// Radians.
        Radian = "radian",
        /// A number of events.
        Count = "count",
    }
}

impl Unit {
    /// Whether values in this unit are ratios (shown as percentages).
    pub fn is_ratio(self) -> bool {
        matches!(self, Unit::BodySize | Unit::ApproachSpeed | Unit::EnergyScale | Unit::Relative)
    }
}

impl Metric {
    /// Whether the metric says how much of the scene was compared ([`Metric::EngineRun`],
    /// [`Metric::NotCompared`]) rather than how well: its bound is fixed at 0, its failure is never a deviation
    /// to record, and `--accept` skips it.
    pub fn is_coverage(self) -> bool {
        matches!(self, Metric::EngineRun | Metric::NotCompared)
    }

    /// Whether the metric is a count of events (its recorded band is in whole events).
    pub fn is_count(self) -> bool {
        self.unit() == Unit::Count
    }
}

/// A metric's value on one comparison.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// The value in the metric's [`Unit`] (what the bounds apply to).
    pub value: f64,
    /// The same in SI units (`s`, `m`, `m/s`, `J`, `rad`), or the ratio / count itself.
    pub raw: f64,
    /// Engine minus reference where the metric has a sign worth telling (friction work, work per cycle,
    /// impulses): negative when the engine's is smaller in magnitude. `None` for magnitudes only.
    pub signed: Option<f64>,
}

/// Which impacts count: all, or only the first N reference impacts (per-impact metrics and the counts).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ImpactScope {
    /// `Some(n)`: only the first `n` reference impacts (in time order) count; `None`: all of them.
    pub first_impacts: Option<usize>,
}

/// Largest of `f(pair)` over the pairs, with the pair it came from.
fn worst_pair<'a>(pairs: &[&'a ImpactPair], f: impl Fn(&ImpactPair) -> f64) -> Option<(f64, &'a ImpactPair)> {
    pairs.iter().map(|p| (f(p).abs(), *p)).filter(|(v, _)| v.is_finite()).max_by(|a, b| a.0.total_cmp(&b.0))
}

/// Reads every metric off a comparison.
pub fn measure(c: &Comparison, scope: ImpactScope) -> Vec<(Metric, Measurement)> {
    let first = scope.first_impacts;
    let in_scope = |analytic_index: usize| first.is_none_or(|n| analytic_index < n);
    let pairs: Vec<&ImpactPair> = c.pairs.iter().filter(|p| in_scope(p.analytic)).collect();
    // Extra engine impacts count up to the last gated reference impact (the horizon without a scope).
    let t_last = match first {
        Some(n) => c.pairs.iter().filter(|p| p.analytic + 1 == n).map(|p| p.t_engine).next().unwrap_or(c.horizon),
        None => f64::INFINITY,
    };
    let s = &c.scales;
    let per_length = |x: f64| x / s.length;
    let per_energy = |x: f64| x / s.energy;
    let per_step = |x: f64| x / s.step;
    let magnitude = |value: f64, raw: f64| Measurement { value, raw, signed: None };
    // Impulse errors signed by magnitude: negative when the engine's impulse is smaller than the reference's.
    let signed_impulse = |f: fn(&ImpactPair) -> f64, k: usize| {
        let w = worst_pair(&pairs, f);
        let sign = |p: &ImpactPair| if p.reference_impulse[k] < 0.0 { -1.0 } else { 1.0 };
        Measurement {
            value: w.map_or(0.0, |(v, _)| v),
            raw: w.map_or(0.0, |(v, _)| v),
            signed: w.map(|(_, p)| sign(p) * f(p)),
        }
    };
    let per_speed = |f: fn(&ImpactPair) -> f64| {
        let w = worst_pair(&pairs, |p| f(p) / p.approach_speed.max(1e-300));
        magnitude(w.map_or(0.0, |(v, _)| v), w.map_or(0.0, |(_, p)| f(p).abs()))
    };
    let raw_max = |f: fn(&ImpactPair) -> f64| worst_pair(&pairs, f).map_or(0.0, |(v, _)| v);
    let time = raw_max(|p| p.errors.time_error);
    let de = raw_max(|p| p.errors.delta_energy_error);
    let count = |n: usize| magnitude(n as f64, n as f64);
    let missing = c.missing.iter().filter(|m| in_scope(m.index)).count();
    let extra = c.extra.iter().filter(|e| e.t <= t_last).count();
    let k = &c.contact;
    let drift = c.run.energy_drift_error.abs();
    let fw = k.friction_work_engine - k.friction_work_reference;
    let cycle = k.friction_work_per_cycle.map(|[r, e]| ((e - r) / r.abs().max(1e-300), e.abs() - r.abs()));
    Metric::ALL
        .into_iter()
        .map(|m| {
            let v = match m {
                Metric::EngineRun => magnitude(c.completion.shortfall(), c.completion.t_end),
                Metric::NotCompared => magnitude(c.uncovered(), c.horizon),
                Metric::ImpactTime => magnitude(per_step(time), time),
                Metric::LambdaNRel => signed_impulse(|p| p.errors.lambda_n_rel_error, 0),
                Metric::LambdaHRel => signed_impulse(|p| p.errors.lambda_h_rel_error, 1),
                Metric::GNe => per_speed(|p| p.errors.g_ne_error),
                Metric::GHe => per_speed(|p| p.errors.g_he_error),
                Metric::DeltaEnergy => magnitude(per_energy(de), de),
                Metric::MissingImpacts => count(missing),
                Metric::ExtraImpacts => count(extra),
                Metric::PositionMax => magnitude(per_length(c.run.position_error_max), c.run.position_error_max),
                Metric::AngleMax => magnitude(c.run.angle_error_max, c.run.angle_error_max),
                Metric::MaxPenetration => magnitude(per_length(c.run.max_penetration), c.run.max_penetration),
                Metric::EnergyDrift => magnitude(per_energy(drift), drift),
                Metric::StickingTime => magnitude(per_step(k.sticking_time_error_max), k.sticking_time_error_max),
                Metric::SlidingTime => magnitude(per_step(k.sliding_time_error_max), k.sliding_time_error_max),
                Metric::ContactTime => {
                    magnitude(per_step(k.frictionless_time_error_max), k.frictionless_time_error_max)
                }
                Metric::TransitionTime => magnitude(per_step(k.transition_time_error_max), k.transition_time_error_max),
                Metric::MissingTransitions => count(k.missing.len()),
                Metric::ExtraTransitions => count(k.extra.len()),
                Metric::FrictionWork => {
                    // Friction work is negative; "signed" tells whether the engine dissipates more (> 0) or less.
                    let more = k.friction_work_engine.abs() - k.friction_work_reference.abs();
                    Measurement { value: per_energy(fw.abs()), raw: fw.abs(), signed: Some(more) }
                }
                Metric::NormalForceRel => magnitude(k.normal_force_rel_rms_error, k.normal_force_rel_rms_error),
                Metric::CycleWorkRel => match cycle {
                    Some((rel, more)) => Measurement { value: rel.abs(), raw: rel.abs(), signed: Some(more) },
                    None => magnitude(0.0, 0.0),
                },
            };
            (m, v)
        })
        .collect()
}
