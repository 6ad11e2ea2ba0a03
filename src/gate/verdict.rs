//! Verdicts: each metric of each scene against its agreement bound and its recorded band.

use serde::{Deserialize, Serialize};

use super::agreement::Agreement;
use super::deviations::{Deviations, Record};
use super::metric::{measure, Measurement, Metric, Unit};
use crate::compare::Comparison;
use crate::model::EngineId;
use crate::trace::Termination;

named_enum! {
    /// What a metric's value says about the engine, from best to worst (a scene takes the worst of its metrics).
    #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
    pub enum Status {
        /// Within the agreement bound, and nothing recorded.
        Agrees = "agrees",
        /// Outside agreement, inside its recorded band.
        KnownDeviation = "known-deviation",
        /// Better than its recorded band, or within agreement although a deviation is recorded: the record is
        /// stale and must be accepted again.
        Improved = "improved",
        /// Outside agreement with nothing recorded.
        NewDeviation = "new-deviation",
        /// Worse than its recorded band.
        Regressed = "regressed",
        /// The scene was not compared, or not all of it: the engine was asked for and did not run it (the
        /// scene's `[engine] engines` leaves it out), or the exact reference ended before the scene did.
        /// Never recordable as a deviation.
        NotCompared = "not-compared",
        /// The engine did not simulate the scene (no step, an early stop, a non-finite state): nothing was
        /// compared. Never recordable as a deviation.
        EngineFailed = "engine-failed",
    }
}

impl Status {
    /// Whether this verdict fails the gate (exit 1): the engine changed, a deviation is not recorded, or the
    /// engine did not run the scene.
    pub fn fails(self) -> bool {
        matches!(
            self,
            Status::Improved | Status::NewDeviation | Status::Regressed | Status::NotCompared | Status::EngineFailed
        )
    }
}

/// One metric of one scene on one engine, judged.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// The engine judged.
    pub engine: EngineId,
    /// The scene's name.
    pub scene: String,
    /// The metric judged.
    pub metric: Metric,
    /// The unit of `measured.value`, `agreement` and `band`.
    pub unit: Unit,
    /// The metric's value on this scene's comparison.
    #[serde(flatten)]
    pub measured: Measurement,
    /// The agreement bound (in `unit`).
    pub agreement: f64,
    /// Why the agreement bound is what it is (from the agreement file).
    pub agreement_reason: String,
    /// The recorded band, if a deviation is recorded.
    pub band: Option<[f64; 2]>,
    /// The recorded finding's key: `None` without a record ([`Verdict::band`] is `None` too) or while the record's
    /// finding is not written yet.
    pub finding: Option<String>,
    /// The verdict.
    pub status: Status,
    /// Why the scene was not (wholly) compared: on a [`Metric::NotCompared`] verdict that is not 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncovered: Option<Uncovered>,
}

/// Why a scene was not compared, or not all of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "why", rename_all = "kebab-case")]
pub enum Uncovered {
    /// The engine was asked for and did not run the scene: its `[engine] engines` names only these.
    NotRun {
        /// The engines the scene names.
        scene_engines: Vec<EngineId>,
    },
    /// The exact reference ended before the scene did: nothing after its end is compared.
    ReferenceEnded {
        /// Where the reference ended (s).
        t: f64,
        /// The scene's duration (s).
        duration: f64,
        /// Why it ended there.
        termination: Termination,
    },
}

impl Verdict {
    /// `value / agreement`: how far outside agreement (> 1) or inside (< 1) the metric is.
    pub fn excess(&self) -> f64 {
        if self.agreement > 0.0 {
            self.measured.value / self.agreement
        } else if self.measured.value > 0.0 {
            f64::INFINITY
        } else {
            0.0
        }
    }

    /// Whether a deviation is recorded for it (its finding may not be written yet).
    pub fn is_recorded(&self) -> bool {
        self.band.is_some()
    }
}

/// The worst verdict of a list (`agrees` for none).
pub fn worst(verdicts: &[Verdict]) -> Status {
    verdicts.iter().map(|v| v.status).max().unwrap_or(Status::Agrees)
}

/// The scene's most important disagreement: of the metrics with the worst verdict, the first by
/// [`Metric::importance`]; when all agree, the metric closest to its bound.
pub fn largest(verdicts: &[Verdict]) -> Option<&Verdict> {
    let worst = worst(verdicts);
    if worst == Status::Agrees {
        return verdicts.iter().filter(|v| v.excess().is_finite()).max_by(|a, b| a.excess().total_cmp(&b.excess()));
    }
    verdicts.iter().filter(|v| v.status == worst).min_by_key(|v| v.metric.importance())
}

/// The verdict on a value (in its metric's unit) against its agreement bound and its record, if any.
pub fn judge(value: f64, agreement: f64, record: Option<&Record>) -> Status {
    match record {
        None if value <= agreement => Status::Agrees,
        None => Status::NewDeviation,
        Some(_) if value <= agreement => Status::Improved,
        Some(r) if value > r.band[1] => Status::Regressed,
        Some(r) if value < r.band[0] => Status::Improved,
        Some(_) => Status::KnownDeviation,
    }
}

/// Judges every metric of one engine's comparison on one scene: against the scene's agreement bounds (one set
/// for every engine: they define agreement with exact mechanics) and the engine's own records. A run that did
/// not cover the scene is one verdict, [`Metric::EngineRun`] failed: its other metrics compare a run that did
/// not happen, and no record can excuse it.
pub fn evaluate(
    engine: EngineId,
    scene: &str,
    c: &Comparison,
    reference_end: &Termination,
    agreement: &Agreement,
    deviations: &Deviations,
) -> Vec<Verdict> {
    let failed = c.completion.failed();
    measure(c, agreement.scope(scene))
        .into_iter()
        .filter(|(metric, _)| !failed || *metric == Metric::EngineRun)
        .map(|(metric, measured)| {
            let bound = agreement.bound(scene, metric);
            let record = deviations.record(engine, scene, metric);
            // A metric that cannot be measured (NaN) is as far outside as it gets.
            let v = if measured.value.is_nan() { f64::INFINITY } else { measured.value };
            let status = match () {
                _ if failed => Status::EngineFailed,
                // Coverage is judged against its bound alone: no record can excuse what was not compared.
                _ if metric.is_coverage() && v > bound.bound => Status::NotCompared,
                _ => judge(v, bound.bound, record),
            };
            let uncovered = (metric == Metric::NotCompared && v > 0.0).then(|| Uncovered::ReferenceEnded {
                t: c.horizon,
                duration: c.completion.duration,
                termination: reference_end.clone(),
            });
            Verdict {
                engine,
                scene: scene.to_string(),
                metric,
                unit: metric.unit(),
                measured,
                agreement: bound.bound,
                agreement_reason: bound.reason.clone(),
                band: record.map(|r| r.band),
                finding: record.and_then(|r| r.finding.clone()),
                status,
                uncovered,
            }
        })
        .collect()
}

/// The one verdict on an engine that was asked for and did not run the scene (its `[engine] engines` leaves it
/// out): [`Metric::NotCompared`], the whole scene, [`Status::NotCompared`].
pub fn not_run(engine: EngineId, scene: &str, scene_engines: &[EngineId], agreement: &Agreement) -> Verdict {
    let bound = agreement.bound(scene, Metric::NotCompared);
    Verdict {
        engine,
        scene: scene.to_string(),
        metric: Metric::NotCompared,
        unit: Metric::NotCompared.unit(),
        measured: Measurement { value: 1.0, raw: 0.0, signed: None },
        agreement: bound.bound,
        agreement_reason: bound.reason.clone(),
        band: None,
        finding: None,
        status: Status::NotCompared,
        uncovered: Some(Uncovered::NotRun { scene_engines: scene_engines.to_vec() }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_verdict_from_value_bound_and_band() {
        let rec = Record { finding: Some("f".into()), measured: 0.30, band: [0.285, 0.315] };
        let cases = [
            (0.005, None, Status::Agrees),
            (0.01, None, Status::Agrees), // on the bound is agreement
            (0.02, None, Status::NewDeviation),
            (0.30, Some(&rec), Status::KnownDeviation),
            (0.315, Some(&rec), Status::KnownDeviation),
            (0.32, Some(&rec), Status::Regressed),
            (0.28, Some(&rec), Status::Improved),
            (0.005, Some(&rec), Status::Improved), // agrees now: the record is stale
            (f64::INFINITY, Some(&rec), Status::Regressed),
        ];
        for (value, record, expected) in cases {
            let got = judge(value, 0.01, record);
            println!("value {value} record {:?} -> {got}", record.map(|r| r.band));
            assert_eq!(got, expected);
        }
        assert!(Status::ALL.windows(2).all(|w| w[0] < w[1]), "severity order");
        assert_eq!(Status::ALL.iter().filter(|s| s.fails()).count(), 5);
    }

    #[test]
    fn evaluation_takes_each_metrics_bound_and_record() {
        use crate::sides::{run_scene, RunOptions};
        use std::path::Path;
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        // The bouncing disk until 2 s: one impact (at sqrt(2 h / g) = 1.01 s; the next at 2.62 s).
        let mut scene = crate::scene::Scene::load(&root.join("reference/scenes/bouncing-disk.toml")).unwrap();
        (scene.name, scene.duration) = ("disk".into(), 2.0);
        let options = RunOptions { engines: vec![EngineId::Rapier2d], ..RunOptions::default() };
        let mut r = run_scene(&scene, &options);
        let (c, end) = (r.engines.remove(0).comparison, r.reference.termination);
        let mut agreement = Agreement::load(&root.join("reference/agreement.toml")).unwrap();
        let plain = evaluate(EngineId::Rapier2d, "disk", &c, &end, &agreement, &Deviations::default());
        for v in &plain {
            println!("{:<20} {:>12.4e}  bound {:.4e}  {}", v.metric.name(), v.measured.value, v.agreement, v.status);
            assert_eq!(v.agreement, agreement.bound("disk", v.metric).bound, "{}: its own bound", v.metric);
            let expected = if v.measured.value <= v.agreement { Status::Agrees } else { Status::NewDeviation };
            assert_eq!(v.status, expected, "{}: no record, so agrees or new", v.metric);
        }
        // Bound the impact-time error at a tenth of its value, then records around, above and below it: known,
        // improved, regressed.
        let x = plain.iter().find(|v| v.metric == Metric::ImpactTime).expect("an impact was paired").measured.value;
        assert!(x > 0.0, "the engine's impact time is on its step grid, not exact");
        agreement.default.get_mut(&Metric::ImpactTime).unwrap().bound = 0.1 * x;
        for (band, expected) in [
            ([0.5 * x, 2.0 * x], Status::KnownDeviation),
            ([2.0 * x, 4.0 * x], Status::Improved),
            ([0.25 * x, 0.5 * x], Status::Regressed),
        ] {
            let text = format!(
                "[findings.f]\ntext = \"why\"\n[deviations.rapier2d.disk.impact_time]\nfinding = \"f\"\nmeasured = {:e}\n\
                 band = [{:e}, {:e}]\n",
                0.5 * (band[0] + band[1]),
                band[0],
                band[1]
            );
            let deviations = Deviations::parse(&text, Path::new("deviations.toml")).unwrap();
            let vs = evaluate(EngineId::Rapier2d, "disk", &c, &end, &agreement, &deviations);
            let v = vs.iter().find(|v| v.metric == Metric::ImpactTime).unwrap();
            println!("band {band:?}: {}", v.status);
            assert_eq!((v.status, v.band, v.finding.as_deref()), (expected, Some(band), Some("f")));
            // The other metrics are judged as before.
            assert!(vs.iter().zip(&plain).filter(|(a, _)| a.metric != Metric::ImpactTime).all(|(a, b)| a == b));
            // Within agreement, the same record is stale: `improved`, whatever its band.
            let mut loose = agreement.clone();
            loose.default.get_mut(&Metric::ImpactTime).unwrap().bound = 2.0 * x;
            let v = evaluate(EngineId::Rapier2d, "disk", &c, &end, &loose, &deviations)
                .into_iter()
                .find(|v| v.metric == Metric::ImpactTime);
            assert_eq!(v.unwrap().status, Status::Improved);
        }
    }

    /// Regression (issue 24): an engine that stopped early, or took no step, was judged on the part it ran and
    /// could read "agrees" or "improved". Its run is now one failed verdict, whatever its records say.
    #[test]
    fn an_engine_that_did_not_cover_the_scene_fails_whatever_its_records() {
        use crate::sides::{run_scene, RunOptions};
        use crate::trace::EngineStop;
        use std::path::Path;
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let scene = crate::scene::Scene::load(&root.join("reference/scenes/box-slide-to-rest.toml")).unwrap();
        let options = RunOptions { engines: vec![EngineId::Rapier2d], ..RunOptions::default() };
        let mut r = run_scene(&scene, &options);
        let (complete, end) = (r.engines.remove(0).comparison, r.reference.termination);
        let agreement = Agreement::load(&root.join("reference/agreement.toml")).unwrap();
        let none = Deviations::default();
        let judged = evaluate(EngineId::Rapier2d, &scene.name, &complete, &end, &agreement, &none);
        let run = judged.iter().find(|v| v.metric == Metric::EngineRun).expect("engine_run is judged");
        println!(
            "complete run: {} steps of {}, engine_run {}",
            complete.completion.steps_taken, complete.completion.steps_asked, run.status
        );
        assert_eq!((run.status, run.measured.value), (Status::Agrees, 0.0));
        // A record on another metric does not excuse a run that stopped at a quarter of the scene.
        let recorded = Deviations::parse(
            "[findings.f]\ntext = \"why\"\n[deviations.rapier2d.box-slide-to-rest.position_max]\nfinding = \"f\"\n\
             measured = 0.5\nband = [0.0, 1.0]\n",
            Path::new("deviations.toml"),
        )
        .unwrap();
        let mut stopped = complete.clone();
        let c = &mut stopped.completion;
        (c.steps_taken, c.t_end, c.stopped) = (c.steps_asked / 4, 0.25 * c.duration, Some(EngineStop::NonFinite));
        let mut no_step = complete.clone();
        (no_step.completion.steps_taken, no_step.completion.t_end) = (0, 0.0);
        for (what, c, shortfall) in [("stopped at a quarter", &stopped, 0.75), ("no step", &no_step, 1.0)] {
            let vs = evaluate(EngineId::Rapier2d, &scene.name, c, &end, &agreement, &recorded);
            println!("{what}: {:?}", vs.iter().map(|v| (v.metric, v.status, v.measured.value)).collect::<Vec<_>>());
            assert_eq!(vs.len(), 1, "{what}: only the run itself is judged");
            assert_eq!((vs[0].metric, vs[0].status), (Metric::EngineRun, Status::EngineFailed), "{what}");
            assert!((vs[0].measured.value - shortfall).abs() < 1e-12, "{what}: {}", vs[0].measured.value);
            assert!(vs[0].status.fails() && worst(&vs) == Status::EngineFailed);
        }
        // Nor can one be recorded, or have a bound other than 0.
        let text = "[findings.f]\ntext = \"why\"\n[deviations.box2d.s.engine_run]\nfinding = \"f\"\nmeasured = 1\n\
                    band = [0.5, 1.0]\n";
        let e = Deviations::parse(text, Path::new("deviations.toml")).unwrap_err();
        println!("{e}");
        assert!(e.message.contains("engine_run") && e.message.contains("failure"), "{e}");
        let file = std::fs::read_to_string(root.join("reference/agreement.toml")).unwrap();
        let loose = file.replace("engine_run = { bound = 0,", "engine_run = { bound = 0.5,");
        assert_ne!(loose, file);
        let e = Agreement::parse(&loose, Path::new("agreement.toml")).unwrap_err();
        println!("{e}");
        assert!(e.message.contains("default.engine_run.bound"), "{e}");
    }
}
