//! Stress testing: random scenes through both sides with invariants checked, targeted hard cases, and a
//! stability map of the engine, all within a time budget.
//!
//! ```text
//! StressConfig -> run -> StressReport { violations (each with the scene TOML that reproduces it),
//!                                       summary statistics, targeted rows, stability map, not reached }
//! ```
//!
//! - `rng`: the seeded generator (`--seed` reproduces a run);
//! - [`scene_text`]: scenes written as TOML and parsed back, so every scene is a valid scene file;
//! - `random_scene`: the random scenes;
//! - `invariants`: the analytic invariants, checked from the outputs (certified gap sweep, energy);
//! - `case`: one random case through both sides under `catch_unwind`;
//! - [`targeted`]: the targeted cases;
//! - `stability`: the engine's stability map (figure and CSV);
//! - `stats`, `violation`: summary statistics and what a violation carries.
//!
//! The run takes its units in this order: the targeted cases' rows, the stability map, then the random cases
//! (each phase in parallel). A unit runs on its own thread (`watchdog`) and is started only before the
//! deadline; it is waited for until `case_timeout` (then it is abandoned and reported as a hang) or until the
//! deadline plus one second (then it is listed as not reached), so a run ends within its budget plus about a
//! second even if the code under test loops forever. Whatever was not reached is listed in
//! [`StressReport::not_reached`].

pub(crate) mod case;
pub(crate) mod invariants;
pub(crate) mod random_scene;
pub(crate) mod rng;
pub mod scene_text;
pub(crate) mod stability;
pub(crate) mod stats;
pub mod targeted;
pub(crate) mod violation;
pub(crate) mod watchdog;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::Serialize;

use crate::files::write_atomic;
use crate::model::EngineId;
use crate::present::number::{num, seconds};
pub use case::{run_case, CaseMeasurements, CaseOutcome};
pub use invariants::GAP_TOL;
pub use random_scene::{random_scene, Choice, RandomScene, ShapeKind};
pub use stability::{
    stability_map, write_stability_map, StabilityMap, SPEEDS as STABILITY_SPEEDS, STEPS as STABILITY_STEPS,
};
pub use stats::Distribution;
pub use targeted::{Row, TargetedReport};
pub use violation::{CaseViolation, Culprit, Violation, ViolationKind};
pub use watchdog::{run_bounded, Outcome};

/// What a stress run does: the one settings type of `xcheck stress` (its flags `--no-engine` and `--random-only`
/// set `random_engines`, `targeted` and `stability_map` to false; `suite::StressPlan` checks the ranges).
#[derive(Clone, Debug)]
pub struct StressConfig {
    /// Seed of the random scenes: the same seed gives the same scenes.
    pub seed: u64,
    /// Random cases to run.
    pub cases: usize,
    /// Wall-clock budget (s), positive and at most `scene::limits::MAX_TIME_BUDGET`; `None` runs everything.
    pub time_budget: Option<f64>,
    /// The engines the targeted cases and (with `random_engines`) the random cases run in.
    pub engines: Vec<EngineId>,
    /// Run the engines on the random cases too (the targeted cases always run them).
    pub random_engines: bool,
    /// Run the targeted cases.
    pub targeted: bool,
    /// Compute the stability map.
    pub stability_map: bool,
    /// Longest a unit (one random case, one targeted row, the stability map) may run before it is abandoned
    /// and reported as a hang.
    pub case_timeout: Duration,
}

impl Default for StressConfig {
    fn default() -> Self {
        StressConfig {
            seed: 1,
            cases: 200,
            time_budget: None,
            engines: crate::engine::built().to_vec(),
            random_engines: true,
            targeted: true,
            stability_map: true,
            case_timeout: Duration::from_secs(10),
        }
    }
}

/// One random case in the report.
#[derive(Clone, Debug, Serialize)]
pub struct CaseRecord {
    /// The case's name (its scene's).
    pub name: String,
    /// Violations the case found.
    pub violations: usize,
    /// What the case measured.
    #[serde(flatten)]
    pub measurements: CaseMeasurements,
}

/// Statistics of one engine over the random cases.
#[derive(Clone, Debug, Serialize)]
pub struct EngineStats {
    /// The engine.
    pub engine: EngineId,
    /// Largest penetration (m) and the case.
    pub max_penetration: Option<(f64, String)>,
    /// Distribution over the cases of the engine's largest penetration of the exact shape (m).
    pub penetration: Distribution,
    /// Engine `(E(horizon) - E_0) / E_scale`.
    pub energy_drift: Distribution,
    /// Engine minus reference drift (the solver's share).
    pub minus_reference_drift: Distribution,
    /// Engine impacts over every case.
    pub impacts: usize,
    /// Reference impacts the engine did not have, over every case.
    pub missing_impacts: usize,
    /// Engine impacts the reference did not have, over every case.
    pub extra_impacts: usize,
}

/// Summary statistics over the random cases.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Summary {
    /// Each engine's statistics, in the order the engines ran.
    pub engines: Vec<EngineStats>,
    /// Analytic (scene's law) `(E_end - E_0) / E_scale`.
    pub analytic_energy_drift: Distribution,
    /// Analytic terminations by reason.
    pub terminations: BTreeMap<String, usize>,
    /// Cases by shape kind.
    pub shapes: BTreeMap<String, usize>,
    /// Analytic impacts with an "energy gained" warning (allowed energy rises).
    pub flagged_energy_gains: usize,
    /// Analytic impacts over every case (the scene's law).
    pub analytic_impacts: usize,
    /// Gap evaluations of the certified sweeps, over every case.
    pub gap_evaluations: usize,
    /// Intervals the certified gap sweeps left uncertified (neither clear nor penetrating), over every case.
    pub uncertified_intervals: usize,
    /// Smallest exact gap the sweeps saw (m).
    pub min_analytic_gap: f64,
    /// The case that took longest, and its wall time (s).
    pub slowest_case: Option<(String, f64)>,
}

/// The result of a stress run.
#[derive(Clone, Debug, Serialize)]
pub struct StressReport {
    /// Seed of the random scenes.
    pub seed: u64,
    /// Random cases asked for.
    pub cases_requested: usize,
    /// Random cases run (including rejected and abandoned ones).
    pub cases_run: usize,
    /// Every violation, each with the scene that reproduces it.
    pub violations: Vec<CaseViolation>,
    /// Generated scenes that did not validate (each also a violation).
    pub rejected_scenes: usize,
    /// Statistics over the random cases.
    pub summary: Summary,
    /// One record per random case that ran to the end.
    pub cases: Vec<CaseRecord>,
    /// The targeted cases' rows.
    pub targeted: TargetedReport,
    /// Each engine's stability map, if computed.
    pub stability_maps: Vec<StabilityMap>,
    /// What the time budget did not reach.
    pub not_reached: Vec<String>,
    /// The wall-clock budget (s), if one was given.
    pub time_budget_seconds: Option<f64>,
    /// Wall time of the whole run (s).
    pub elapsed_seconds: f64,
}

/// Grace after the deadline for a unit that started before it.
const GRACE: Duration = Duration::from_secs(1);

struct Clock {
    deadline: Option<Instant>,
    case_timeout: Duration,
}

impl Clock {
    fn open(&self) -> bool {
        self.deadline.is_none_or(|d| Instant::now() < d)
    }

    /// Runs one unit within its limits; `Err` is a violation-worthy finding or a cut by the budget.
    fn run<T: Send + 'static>(&self, what: &str, f: impl FnOnce() -> T + Send + 'static) -> Bounded<T> {
        if !self.open() {
            return Bounded::NotStarted;
        }
        let timeout = Instant::now() + self.case_timeout;
        let limit = self.deadline.map_or(timeout, |d| timeout.min(d + GRACE));
        let unit = || Culprit::Unit(what.to_string());
        match watchdog::run_bounded(f, limit) {
            watchdog::Outcome::Done(v) => Bounded::Done(v),
            watchdog::Outcome::Panicked(m) => {
                Bounded::Failed(Violation::new(ViolationKind::Panic, unit(), format!("panicked: {m}")), String::new())
            }
            watchdog::Outcome::Abandoned { scene, seconds: secs } if Instant::now() >= timeout => Bounded::Failed(
                Violation::new(
                    ViolationKind::Hang,
                    unit(),
                    format!("did not finish in {} (case timeout); abandoned, its thread still runs", seconds(secs)),
                ),
                scene,
            ),
            watchdog::Outcome::Abandoned { .. } => Bounded::Cut,
        }
    }
}

/// A random case's result, or the generated scene that did not validate.
type RandomOutcome = Result<CaseOutcome, Box<random_scene::Rejected>>;

enum Bounded<T> {
    Done(T),
    /// A finding and the scene it was working on.
    Failed(Violation, String),
    /// Started, but still running when the time budget (plus grace) ran out.
    Cut,
    NotStarted,
}

/// Runs the stress test described by `config`.
pub fn run(config: &StressConfig) -> StressReport {
    let start = Instant::now();
    // A budget out of its range (the plan refuses one) is none.
    let budget = config.time_budget.and_then(|b| Duration::try_from_secs_f64(b).ok());
    let clock = Clock { deadline: budget.map(|b| start + b), case_timeout: config.case_timeout };
    let mut violations = Vec::new();
    let mut not_reached = Vec::new();

    // Targeted cases, one unit per row.
    let mut targeted = TargetedReport::default();
    if config.targeted {
        let units: Vec<(usize, targeted::Unit)> = targeted::units(&config.engines).into_iter().enumerate().collect();
        let mut results: Vec<(usize, &'static str, Bounded<targeted::AnyRow>)> = units
            .into_par_iter()
            .map(|(i, u)| (i, u.case, clock.run(&format!("targeted case '{}', row {i}", u.case), u.run)))
            .collect();
        results.sort_by_key(|r| r.0);
        let mut unreached: BTreeMap<&str, usize> = BTreeMap::new();
        for (i, case, r) in results {
            match r {
                Bounded::Done(row) => targeted.push(row),
                Bounded::Failed(f, scene) => {
                    let name = scene_name(&scene).unwrap_or_else(|| format!("targeted-{case}-row{i}"));
                    violations.push(CaseViolation::from_violation(&name, f, &scene))
                }
                Bounded::Cut | Bounded::NotStarted => *unreached.entry(case).or_default() += 1,
            }
        }
        for (case, n) in unreached {
            not_reached.push(format!("{n} row(s) of the targeted case '{case}'"));
        }
    }
    for (_, row) in targeted.rows() {
        for f in row.findings() {
            violations.push(CaseViolation::from_violation(row.label(), f.clone(), row.toml()));
        }
    }

    // Stability maps, one per engine.
    let mut maps = Vec::new();
    for &engine in config.engines.iter().filter(|_| config.stability_map) {
        let name = format!("stability-map-{engine}");
        match clock.run(&name, move || stability::stability_map(engine)) {
            Bounded::Done(m) => maps.push(m),
            Bounded::Failed(f, scene) => violations.push(CaseViolation::from_violation(&name, f, &scene)),
            Bounded::Cut | Bounded::NotStarted => not_reached.push(format!("the stability map of {engine}")),
        }
    }

    // Random cases.
    let engines = if config.random_engines { config.engines.clone() } else { Vec::new() };
    let engines = &engines;
    let outcomes: Vec<(u64, Bounded<RandomOutcome>)> = (0..config.cases as u64)
        .into_par_iter()
        .map(|i| {
            let seed = config.seed;
            if !clock.open() {
                return (i, Bounded::NotStarted);
            }
            let r = match random_scene(seed, i, Choice::default()) {
                Ok(s) => {
                    let engines = engines.clone();
                    clock.run(&s.name.clone(), move || {
                        watchdog::announce(&s.text);
                        Ok(run_case(&s.name, &s.text, &s.scene, &engines))
                    })
                }
                Err(rejected) => Bounded::Done(Err(rejected)),
            };
            (i, r)
        })
        .collect();
    let mut unreached = Vec::new();
    let mut abandoned = 0;
    let mut rejected = 0;
    let mut cases = Vec::new();
    for (i, o) in outcomes {
        match o {
            Bounded::Done(Ok(c)) => {
                for f in &c.findings {
                    violations.push(CaseViolation::from_violation(&c.name, f.clone(), &c.text));
                }
                cases.push(CaseRecord { name: c.name, violations: c.findings.len(), measurements: c.measurements });
            }
            Bounded::Done(Err(r)) => {
                rejected += 1;
                violations.push(CaseViolation {
                    case: r.name,
                    kind: ViolationKind::GeneratorRejected,
                    side: Culprit::Generator,
                    detail: r.error.to_string(),
                    scene_toml: r.text,
                });
            }
            Bounded::Failed(f, scene) => {
                abandoned += 1;
                // A unit that failed as a whole is named by its culprit: its case.
                let name = f.side.to_string();
                violations.push(CaseViolation::from_violation(&name, f, &scene));
            }
            Bounded::Cut | Bounded::NotStarted => unreached.push(i),
        }
    }
    if !unreached.is_empty() {
        not_reached.push(format!(
            "{} of {} random cases of seed {} (indices {}): the time budget ran out",
            unreached.len(),
            config.cases,
            config.seed,
            ranges(&unreached)
        ));
    }
    StressReport {
        seed: config.seed,
        cases_requested: config.cases,
        cases_run: cases.len() + rejected + abandoned,
        summary: summarize(&cases),
        violations,
        rejected_scenes: rejected,
        cases,
        targeted,
        stability_maps: maps,
        not_reached,
        time_budget_seconds: budget.map(|b| b.as_secs_f64()),
        elapsed_seconds: start.elapsed().as_secs_f64(),
    }
}

/// The `name = "..."` of a scene file's text.
fn scene_name(text: &str) -> Option<String> {
    let line = text.lines().find(|l| l.starts_with("name = "))?;
    Some(line.trim_start_matches("name = ").trim_matches('"').to_string())
}

/// `0..=4, 7, 9..=12` style ranges of sorted indices.
fn ranges(idx: &[u64]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && idx[j + 1] == idx[j] + 1 {
            j += 1;
        }
        out.push(if i == j { idx[i].to_string() } else { format!("{}..={}", idx[i], idx[j]) });
        i = j + 1;
    }
    out.join(", ")
}

/// Summary statistics of the random cases.
pub fn summarize(cases: &[CaseRecord]) -> Summary {
    let m = || cases.iter().map(|c| &c.measurements);
    let mut engines: Vec<EngineId> = Vec::new();
    for e in m().flat_map(|x| x.engines.iter()) {
        if !engines.contains(&e.engine) {
            engines.push(e.engine);
        }
    }
    let engine_stats = |id: EngineId| {
        let runs = || {
            cases
                .iter()
                .flat_map(|c| c.measurements.engines.iter().map(move |e| (c, e)))
                .filter(move |(_, e)| e.engine == id)
        };
        let mut s = EngineStats {
            engine: id,
            max_penetration: None,
            penetration: Distribution::of(runs().map(|(_, e)| e.max_penetration)),
            energy_drift: Distribution::of(runs().filter_map(|(_, e)| e.energy_drift_rel)),
            minus_reference_drift: Distribution::of(
                runs().filter_map(|(_, e)| Some(e.energy_drift_rel? - e.reference_energy_drift_rel?)),
            ),
            impacts: runs().map(|(_, e)| e.impacts).sum(),
            missing_impacts: runs().filter_map(|(_, e)| e.missing_impacts).sum(),
            extra_impacts: runs().filter_map(|(_, e)| e.extra_impacts).sum(),
        };
        for (c, e) in runs() {
            if s.max_penetration.as_ref().is_none_or(|(q, _)| e.max_penetration > *q) {
                s.max_penetration = Some((e.max_penetration, c.name.clone()));
            }
        }
        s
    };
    let mut s = Summary {
        engines: engines.into_iter().map(engine_stats).collect(),
        analytic_energy_drift: Distribution::of(m().map(|x| x.analytic_energy_drift_rel)),
        min_analytic_gap: f64::INFINITY,
        ..Summary::default()
    };
    for c in cases {
        let x = &c.measurements;
        if !x.termination.is_empty() {
            *s.terminations.entry(x.termination.clone()).or_default() += 1;
        }
        *s.shapes.entry(x.shape.clone()).or_default() += 1;
        s.flagged_energy_gains += x.flagged_energy_gains;
        s.analytic_impacts += x.analytic_impacts;
        s.gap_evaluations += x.gap_evaluations;
        s.uncertified_intervals += x.uncertified_intervals;
        s.min_analytic_gap = s.min_analytic_gap.min(x.min_gap);
        if s.slowest_case.as_ref().is_none_or(|(_, t)| x.wall_seconds > *t) {
            s.slowest_case = Some((c.name.clone(), x.wall_seconds));
        }
    }
    s
}

impl StressReport {
    /// Whether every invariant held.
    pub fn passed(&self) -> bool {
        self.violations.is_empty()
    }

    /// The report for the terminal.
    pub fn text(&self) -> String {
        let mut t = String::new();
        let s = &self.summary;
        let _ = writeln!(
            t,
            "stress: seed {}, {} of {} random cases run in {}{}",
            self.seed,
            self.cases_run,
            self.cases_requested,
            seconds(self.elapsed_seconds),
            self.time_budget_seconds.map_or(String::new(), |b| format!(" (budget {b} s)"))
        );
        let _ = writeln!(t, "violations: {}", self.violations.len());
        let mut by_kind: BTreeMap<String, usize> = BTreeMap::new();
        for v in &self.violations {
            *by_kind.entry(format!("{:?}", v.kind)).or_default() += 1;
        }
        for (k, n) in &by_kind {
            let _ = writeln!(t, "  {k}: {n}");
        }
        for v in self.violations.iter().take(50) {
            let _ = writeln!(t, "  - {} [{:?}, {}]: {}", v.case, v.kind, v.side, v.detail);
        }
        if self.violations.len() > 50 {
            let _ = writeln!(t, "  ... and {} more (see stress-report.json)", self.violations.len() - 50);
        }
        let _ = writeln!(t, "random cases:");
        let _ = writeln!(t, "  shapes {:?}, terminations {:?}", s.shapes, s.terminations);
        let _ =
            writeln!(t, "  impacts: analytic {}; flagged energy gains {}", s.analytic_impacts, s.flagged_energy_gains);
        for e in &s.engines {
            let _ = writeln!(
                t,
                "  impacts: {} {} (missing {}, extra {})",
                e.engine, e.impacts, e.missing_impacts, e.extra_impacts
            );
        }
        let _ = writeln!(
            t,
            "  gap sweep: {} evaluations, {} uncertified intervals, smallest gap {} m",
            s.gap_evaluations,
            s.uncertified_intervals,
            num(s.min_analytic_gap)
        );
        for e in &s.engines {
            let n = e.engine.name();
            if let Some((p, c)) = &e.max_penetration {
                let _ = writeln!(t, "  max {n} penetration {} m ({c})", num(*p));
            }
            let _ = writeln!(t, "  {n} penetration (m):          {}", e.penetration.describe());
            let _ = writeln!(t, "  {n} energy drift (rel.):      {}", e.energy_drift.describe());
            let _ = writeln!(t, "  {n} - reference drift (rel.): {}", e.minus_reference_drift.describe());
        }
        let _ = writeln!(t, "  analytic energy drift (rel.):    {}", s.analytic_energy_drift.describe());
        if let Some((c, w)) = &s.slowest_case {
            let _ = writeln!(t, "  slowest case {c}: {}", seconds(*w));
        }
        let rows = self.targeted.rows();
        if !rows.is_empty() {
            let _ = writeln!(t, "targeted cases:");
            let mut last = "";
            for (name, row) in rows {
                if name != last {
                    let _ = writeln!(t, "  {name}:");
                    last = name;
                }
                let mark = if row.findings().is_empty() { " " } else { "!" };
                let _ = writeln!(t, "  {mark} {}", row.line());
            }
        }
        for map in &self.stability_maps {
            let _ = writeln!(
                t,
                "stability map of {} (worst error of the first impact; rows: speed, columns: dt):",
                map.engine
            );
            let _ = write!(t, "  {:>9}", "v \\ dt");
            for dt in stability::STEPS {
                let _ = write!(t, " {dt:>9.0e}");
            }
            let _ = writeln!(t);
            for v in stability::SPEEDS {
                let _ = write!(t, "  {v:>9}");
                for dt in stability::STEPS {
                    let c = map.cells.iter().find(|c| c.dt == dt && c.speed == v);
                    // A table column: one width, three digits, whatever the cell's magnitude.
                    let _ = write!(t, " {:>9}", c.map_or("-".into(), |c| format!("{:.2e}", c.worst)));
                }
                let _ = writeln!(t);
            }
        }
        if self.not_reached.is_empty() {
            let _ = writeln!(t, "everything was reached");
        } else {
            let _ = writeln!(t, "not reached:");
            for n in &self.not_reached {
                let _ = writeln!(t, "  - {n}");
            }
        }
        t
    }

    /// Writes `stress-report.json`, `stress-summary.txt`, one scene file per violating case in `violations/`
    /// (rerun with `xcheck run`), and the stability map's files if it was computed; returns the paths written.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, String> {
        let err = stability::io_error;
        let mut written = Vec::new();
        let json = dir.join("stress-report.json");
        let text = crate::files::to_json_pretty(self);
        write_atomic(&json, text.as_bytes()).map_err(err(&json))?;
        written.push(json);
        let summary = dir.join("stress-summary.txt");
        write_atomic(&summary, self.text().as_bytes()).map_err(err(&summary))?;
        written.push(summary);
        // One scene file per case, its violations as comments at the top.
        let mut by_case: BTreeMap<&str, Vec<&CaseViolation>> = BTreeMap::new();
        for v in self.violations.iter().filter(|v| !v.scene_toml.is_empty()) {
            by_case.entry(&v.case).or_default().push(v);
        }
        for (case, vs) in by_case {
            let path = dir.join("violations").join(format!("{case}.toml"));
            let mut body = String::new();
            for v in &vs {
                let _ = writeln!(body, "# violation [{:?}, {}]: {}", v.kind, v.side, v.detail.replace('\n', " "));
            }
            body.push_str(&vs[0].scene_toml);
            write_atomic(&path, body.as_bytes()).map_err(err(&path))?;
            written.push(path);
        }
        for map in &self.stability_maps {
            written.extend(stability::write_map(map, dir)?);
        }
        Ok(written)
    }
}
