//! Targeted stress cases: each a function returning its measured numbers (rows), each row with the scene that
//! reproduces it and what did not hold (invariant findings and the case's own requirements).
//!
//! - [`grazing`]: approach speeds from 1e-1 to 1e-9 m/s;
//! - [`features`]: a polygon vertex, the arc's end points, a box landing almost flat;
//! - [`accumulation`]: bouncing bodies for several `e`, which must end as an accumulation of impacts;
//! - [`fast`]: very fast bodies with CCD on and off (engine tunnelling);
//! - [`long_run`]: 10^4 impacts between two parallel lines (energy drift);
//! - [`degenerate`]: a very flat and a very sharp parabola;
//! - [`extreme_dt`]: engine steps of 1e-5 s and 0.05 s.

/// Implements [`Row`] for a row type with `label`, `toml` and `findings` fields; the closure-like body formats
/// its numbers as one line.
macro_rules! impl_row {
    ($ty:ty, |$s:ident| $line:block) => {
        impl $crate::stress::targeted::Row for $ty {
            fn label(&self) -> &str {
                &self.label
            }
            fn toml(&self) -> &str {
                &self.toml
            }
            fn findings(&self) -> &[$crate::stress::violation::Violation] {
                &self.findings
            }
            fn line(&$s) -> String $line
        }
    };
}

pub mod accumulation;
pub mod degenerate;
pub mod extreme_dt;
pub mod fast;
pub mod features;
pub mod grazing;
pub mod long_run;

use serde::Serialize;

use super::invariants::{check_analytic, AnalyticCheck};
use super::violation::{Culprit, Violation, ViolationKind};
use crate::analytic::{self, AnalyticRun};
use crate::model::{EngineId, Side};
use crate::scene::{Scene, SceneFile};

pub use accumulation::AccumulationRow;
pub use degenerate::DegenerateRow;
pub use extreme_dt::ExtremeDtRow;
pub use fast::FastRow;
pub use features::FeatureRow;
pub use grazing::GrazingRow;
pub use long_run::LongRunRow;

/// What every targeted row offers.
pub trait Row {
    /// Unique label (also the scene's name).
    fn label(&self) -> &str;
    /// The scene file that reproduces the row.
    fn toml(&self) -> &str;
    /// Invariant findings and failed requirements.
    fn findings(&self) -> &[Violation];
    /// The measured numbers, one line.
    fn line(&self) -> String;
}

/// The targeted cases' results; `None` for a case none of whose rows ran.
#[derive(Clone, Debug, Default, Serialize)]
pub struct TargetedReport {
    /// Grazing impacts: approach speeds down to 1e-9 m/s, against the known exact time and speed.
    pub grazing: Option<Vec<GrazingRow>>,
    /// Impacts at shape features: a triangle's vertex, the dome's arc end points, a box landing almost flat.
    pub features: Option<Vec<FeatureRow>>,
    /// Accumulations of impacts against their closed-form times.
    pub accumulation: Option<Vec<AccumulationRow>>,
    /// Fast bodies against a floor, CCD off and on.
    pub fast: Option<Vec<FastRow>>,
    /// Long runs: energy drift over 10^4 elastic impacts.
    pub long_run: Option<Vec<LongRunRow>>,
    /// Degenerate domes: almost flat and very sharp.
    pub degenerate: Option<Vec<DegenerateRow>>,
    /// Extreme engine time steps.
    pub extreme_dt: Option<Vec<ExtremeDtRow>>,
}

impl TargetedReport {
    /// Every row that ran, by case name.
    pub fn rows(&self) -> Vec<(&'static str, &dyn Row)> {
        fn add<'a, R: Row>(out: &mut Vec<(&'static str, &'a dyn Row)>, name: &'static str, rows: &'a Option<Vec<R>>) {
            for r in rows.iter().flatten() {
                out.push((name, r as &dyn Row));
            }
        }
        let mut out = Vec::new();
        add(&mut out, "grazing", &self.grazing);
        add(&mut out, "features", &self.features);
        add(&mut out, "accumulation", &self.accumulation);
        add(&mut out, "fast", &self.fast);
        add(&mut out, "long-run", &self.long_run);
        add(&mut out, "degenerate", &self.degenerate);
        add(&mut out, "extreme-dt", &self.extreme_dt);
        out
    }
}

/// The names of the targeted cases, in the order the stress run takes them.
pub const CASES: [&str; 7] = ["grazing", "features", "accumulation", "fast", "long-run", "degenerate", "extreme-dt"];

/// A row of any targeted case.
#[derive(Clone, Debug)]
pub enum AnyRow {
    /// A grazing row.
    Grazing(GrazingRow),
    /// A feature row.
    Features(FeatureRow),
    /// An accumulation row.
    Accumulation(AccumulationRow),
    /// A fast-body row.
    Fast(FastRow),
    /// A long-run row.
    LongRun(LongRunRow),
    /// A degenerate-dome row.
    Degenerate(DegenerateRow),
    /// An extreme-time-step row.
    ExtremeDt(ExtremeDtRow),
}

/// One row of a targeted case, not yet run: the stress run's unit of bounded work.
pub struct Unit {
    /// The targeted case it belongs to (one of [`CASES`]).
    pub case: &'static str,
    /// Runs the row (on the watchdog's thread).
    pub run: Box<dyn FnOnce() -> AnyRow + Send>,
}

/// Every row of every targeted case, in [`CASES`] order, the engine cases in each of `engines`.
pub fn units(engines: &[EngineId]) -> Vec<Unit> {
    fn wrap<R: 'static>(
        case: &'static str,
        list: Vec<Box<dyn FnOnce() -> R + Send>>,
        into: fn(R) -> AnyRow,
    ) -> impl Iterator<Item = Unit> {
        list.into_iter().map(move |f| Unit { case, run: Box::new(move || into(f())) })
    }
    let mut u = Vec::new();
    u.extend(wrap("grazing", grazing::cases(), AnyRow::Grazing));
    u.extend(wrap("features", features::cases(), AnyRow::Features));
    u.extend(wrap("accumulation", accumulation::closures(), AnyRow::Accumulation));
    u.extend(wrap("fast", fast::cases(engines), AnyRow::Fast));
    u.extend(wrap("long-run", long_run::cases(engines), AnyRow::LongRun));
    u.extend(wrap("degenerate", degenerate::cases(engines), AnyRow::Degenerate));
    u.extend(wrap("extreme-dt", extreme_dt::cases(engines), AnyRow::ExtremeDt));
    u
}

impl TargetedReport {
    /// Adds a row to its case's list.
    pub fn push(&mut self, row: AnyRow) {
        fn add<R>(list: &mut Option<Vec<R>>, r: R) {
            list.get_or_insert_with(Vec::new).push(r);
        }
        match row {
            AnyRow::Grazing(r) => add(&mut self.grazing, r),
            AnyRow::Features(r) => add(&mut self.features, r),
            AnyRow::Accumulation(r) => add(&mut self.accumulation, r),
            AnyRow::Fast(r) => add(&mut self.fast, r),
            AnyRow::LongRun(r) => add(&mut self.long_run, r),
            AnyRow::Degenerate(r) => add(&mut self.degenerate, r),
            AnyRow::ExtremeDt(r) => add(&mut self.extreme_dt, r),
        }
    }
}

/// Writes and parses a targeted scene (a construction bug here is a bug of the stress module: panic).
pub(crate) fn build(file: &SceneFile, what: &str) -> (String, Scene) {
    let header = format!("xcheck stress, targeted case: {what} (rerun: xcheck run {}.toml)", file.name);
    let text = super::scene_text::to_toml(file, &header);
    super::watchdog::announce(&text);
    let scene =
        super::scene_text::parse(&text, &file.name).unwrap_or_else(|e| panic!("targeted scene {}: {e}", file.name));
    (text, scene)
}

/// The analytic run of a scene and its invariant check.
pub(crate) fn analytic_checked(scene: &Scene) -> (AnalyticRun, AnalyticCheck) {
    let run = analytic::simulate(scene);
    let check = check_analytic(scene, &run, Side::Analytic);
    (run, check)
}

/// A requirement of a targeted case: a finding when `ok` is false.
pub(crate) fn require(findings: &mut Vec<Violation>, case: &str, ok: bool, what: impl FnOnce() -> String) {
    if !ok {
        findings.push(Violation::new(ViolationKind::Targeted, Culprit::Unit(case.into()), what()));
    }
}

/// `Some(x)` formatted, or `-`.
pub(crate) fn opt(x: Option<f64>) -> String {
    // Fixed digits, not `present::number`: a row of the stress report, one case per line, read down its columns.
    x.map_or("-".into(), |v| format!("{v:.3e}"))
}
