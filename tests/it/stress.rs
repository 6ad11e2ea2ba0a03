//! Stress tests: property tests of the invariants on random scenes (proptest, fixed seed), and one test per
//! targeted case asserting what must hold. Every test prints its measured numbers before asserting.
//!
//! Work that could hang (a bug in the code under test) runs under `stress::watchdog` with a time limit, so a
//! hang fails its test instead of stalling the suite.

use impact_xcheck::model::EngineId;
use std::path::Path;
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngSeed};

use impact_xcheck::model::{FrictionModel, ImpactLaw};
use impact_xcheck::stress::targeted::{self, Row};
use impact_xcheck::stress::{self, Choice, ShapeKind, StressConfig, Violation, ViolationKind};
use impact_xcheck::stress::{run_bounded, Outcome};
use impact_xcheck::Scene;

/// A deterministic proptest configuration: `cases` cases from a fixed seed, no shrinking (a seed shrinks to
/// unrelated scenes) and no regression files.
fn config(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        max_shrink_iters: 0,
        ..ProptestConfig::default()
    }
}

/// Longest one random case may take (s): the slowest of 4000 measured took 0.4 s (engine included).
const CASE_LIMIT: Duration = Duration::from_secs(20);

fn describe(findings: &[Violation]) -> String {
    findings.iter().map(|f| format!("\n  [{:?}, {}] {}", f.kind, f.side, f.detail)).collect()
}

/// Runs a random case under the watchdog; `Err` carries the message to fail with (with the scene).
fn random_case(seed: u64, choice: Choice, engine: bool) -> Result<stress::CaseOutcome, String> {
    let engines: Vec<EngineId> = if engine { impact_xcheck::engine::built().to_vec() } else { Vec::new() };
    let s = random_scene_or_fail(seed, choice)?;
    let text = s.text.clone();
    match run_bounded(move || stress::run_case(&s.name, &s.text, &s.scene, &engines), Instant::now() + CASE_LIMIT) {
        Outcome::Done(c) => Ok(c),
        Outcome::Panicked(m) => Err(format!("the case panicked outside its guards: {m}\n{text}")),
        Outcome::Abandoned { seconds, .. } => Err(format!("the case did not finish in {seconds:.1} s:\n{text}")),
    }
}

fn random_scene_or_fail(seed: u64, choice: Choice) -> Result<stress::RandomScene, String> {
    stress::random_scene(seed, 0, choice).map_err(|r| format!("generated scene rejected: {}\n{}", r.error, r.text))
}

fn print_case(c: &stress::CaseOutcome) {
    let m = &c.measurements;
    println!(
        "{}: {} {}/{}: {} impacts ({}), min gap {:.2e} m, {} gap evaluations; engines {:?}; {} finding(s)",
        c.name,
        m.shape,
        m.law,
        m.friction,
        m.analytic_impacts,
        m.termination,
        m.min_gap,
        m.gap_evaluations,
        m.engines.iter().map(|e| (e.engine, e.impacts, e.max_penetration, e.energy_drift_rel)).collect::<Vec<_>>(),
        c.findings.len()
    );
}

fn shape_of(i: usize) -> ShapeKind {
    ShapeKind::ALL[i]
}

proptest! {
    #![proptest_config(config(160, 0x5eed_0001))]

    /// Frictionless and Coulomb friction (the physically consistent friction models), every law and shape, the
    /// analytic side: finite outputs, no unflagged energy rise, no penetration at or between impacts (certified
    /// sweep), no impact reported away from contact or while separating, no search failure.
    #[test]
    fn analytic_invariants_hold_frictionless_and_coulomb(
        seed in any::<u64>(),
        shape in 0..4usize,
        law in prop::sample::select(ImpactLaw::ALL.to_vec()),
        friction in prop::sample::select(vec![FrictionModel::None, FrictionModel::Coulomb]),
    ) {
        let choice = Choice { shape: Some(shape_of(shape)), law: Some(law), friction: Some(friction) };
        let c = random_case(seed, choice, false).map_err(TestCaseError::fail)?;
        print_case(&c);
        prop_assert!(c.findings.is_empty(), "{}{}\n{}", c.name, describe(&c.findings), c.text);
    }
}

proptest! {
    #![proptest_config(config(96, 0x5eed_0002))]

    /// The paper's assumed adherence and sliding (which may gain energy: then flagged), every law and shape:
    /// the same invariants.
    #[test]
    fn analytic_invariants_hold_assumed_adherence_and_sliding(
        seed in any::<u64>(),
        shape in 0..4usize,
        law in prop::sample::select(ImpactLaw::ALL.to_vec()),
        friction in prop::sample::select(vec![FrictionModel::Adherence, FrictionModel::Sliding]),
    ) {
        let choice = Choice { shape: Some(shape_of(shape)), law: Some(law), friction: Some(friction) };
        let c = random_case(seed, choice, false).map_err(TestCaseError::fail)?;
        print_case(&c);
        prop_assert!(c.findings.is_empty(), "{}{}\n{}", c.name, describe(&c.findings), c.text);
    }
}

proptest! {
    #![proptest_config(config(48, 0x5eed_0003))]

    /// Both sides, everything random (engine precision, step, CCD included): no panic, no NaN or infinity, no
    /// early engine stop. The engine's penetration and drift are measurements (printed).
    #[test]
    fn both_sides_never_panic_nor_produce_non_finite_numbers(seed in any::<u64>()) {
        let c = random_case(seed, Choice::default(), true).map_err(TestCaseError::fail)?;
        print_case(&c);
        let bad: Vec<Violation> = c
            .findings
            .iter()
            .filter(|f| matches!(f.kind, ViolationKind::Panic | ViolationKind::NonFinite | ViolationKind::EngineStopped))
            .cloned()
            .collect();
        prop_assert!(bad.is_empty(), "{}{}\n{}", c.name, describe(&bad), c.text);
        prop_assert!(c.measurements.engines.len() == impact_xcheck::engine::built().len(), "an engine side did not run");
    }
}

proptest! {
    #![proptest_config(config(64, 0x5eed_0004))]

    /// Every random scene is a valid scene file that reproduces itself: its text parses back to the same scene.
    #[test]
    fn random_scenes_are_reproducible_scene_files(seed in any::<u64>()) {
        let s = random_scene_or_fail(seed, Choice::default()).map_err(TestCaseError::fail)?;
        let again = Scene::parse(&s.text, Path::new("again.toml")).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(&again.body, &s.scene.body);
        prop_assert_eq!(&again.initial, &s.scene.initial);
        prop_assert_eq!(&again.obstacles, &s.scene.obstacles);
        prop_assert_eq!(again.contact, s.scene.contact);
        let regenerated = random_scene_or_fail(seed, Choice::default()).map_err(TestCaseError::fail)?;
        prop_assert_eq!(regenerated.text, s.text);
    }
}

/// Runs targeted rows under the watchdog, `limit` each; panics (fails the test) on a hang or a panic.
fn rows<R: Send + 'static>(cases: Vec<Box<dyn FnOnce() -> R + Send>>, limit: Duration) -> Vec<Result<R, String>> {
    cases
        .into_iter()
        .map(|f| match run_bounded(f, Instant::now() + limit) {
            Outcome::Done(r) => Ok(r),
            Outcome::Panicked(m) => Err(format!("panicked: {m}")),
            Outcome::Abandoned { scene, seconds } => Err(format!("did not finish in {seconds:.1} s:\n{scene}")),
        })
        .collect()
}

fn print_rows<R: Row>(rows: &[Result<R, String>]) {
    for r in rows {
        match r {
            Ok(r) => println!("{}{}", r.line(), if r.findings().is_empty() { "" } else { "  <- findings" }),
            Err(e) => println!("FAILED TO RUN: {}", e.lines().next().unwrap_or_default()),
        }
    }
}

/// Every row ran and has no finding; the message lists what did not hold, with each failing row's scene.
fn assert_clean<R: Row>(rows: &[Result<R, String>]) {
    let mut failures = String::new();
    for r in rows {
        match r {
            Ok(r) if !r.findings().is_empty() => {
                failures.push_str(&format!("\n{}:{}\n{}", r.label(), describe(r.findings()), r.toml()))
            }
            Ok(_) => {}
            Err(e) => failures.push_str(&format!("\n{e}")),
        }
    }
    assert!(failures.is_empty(), "{failures}");
}

fn ok<R>(rows: Vec<Result<R, String>>) -> Vec<R> {
    rows.into_iter().map(|r| r.unwrap_or_else(|e| panic!("{e}"))).collect()
}

/// Grazing impacts from 1e-1 down to 1e-6 m/s are found, at the right time and with the right approach speed
/// (tolerances in `targeted::grazing`, justified there), for a disk, a spinning box and a spinning dome.
#[test]
fn grazing_impacts_are_found_down_to_1e_6() {
    use targeted::grazing::*;
    let cases: Vec<Box<dyn FnOnce() -> GrazingRow + Send>> = GrazeShape::ALL
        .iter()
        .flat_map(|&s| SPEEDS.iter().filter(|&&v| v >= REQUIRED_FROM).map(move |&v| (s, v)))
        .map(|(s, v)| Box::new(move || grazing_case(s, v)) as Box<dyn FnOnce() -> GrazingRow + Send>)
        .collect();
    let r = rows(cases, Duration::from_secs(5));
    print_rows(&r);
    for row in r.iter().flatten() {
        assert!(row.found, "{}: not found\n{}", row.label, row.toml);
        let (dt, dv) = (row.time_error.unwrap(), row.speed_rel_error.unwrap());
        assert!(dt.abs() <= TIME_TOL, "{}: impact time off by {dt:e} s", row.label);
        assert!(dv.abs() <= SPEED_REL_TOL, "{}: approach speed off by {dv:e} relative", row.label);
    }
    assert_clean(&r);
}

/// Below 1e-6 m/s the dip beyond the line is under the positions' round-off: whether an impact is found is
/// decided by round-off (recorded), but the run must end promptly and every invariant must hold.
#[test]
fn grazing_below_round_off_ends_cleanly() {
    use targeted::grazing::*;
    let cases: Vec<Box<dyn FnOnce() -> GrazingRow + Send>> = GrazeShape::ALL
        .iter()
        .flat_map(|&s| SPEEDS.iter().filter(|&&v| v < REQUIRED_FROM).map(move |&v| (s, v)))
        .map(|(s, v)| Box::new(move || grazing_case(s, v)) as Box<dyn FnOnce() -> GrazingRow + Send>)
        .collect();
    // Each run takes well under a millisecond; 5 s only guards against a hang.
    let r = rows(cases, Duration::from_secs(5));
    print_rows(&r);
    assert_clean(&r);
}

/// Vertex and arc-end impacts: the right feature touches, a box landing flat (tilt <= 1e-10 rad) is one
/// simultaneous impact that leaves no spin, and every invariant holds.
#[test]
fn feature_impacts_vertices_and_arc_ends() {
    let r = rows(targeted::features::cases(), Duration::from_secs(10));
    print_rows(&r);
    let all = ok(r.to_vec());
    let first = |label: &str| -> String {
        let row = all.iter().find(|r| r.label == label).unwrap_or_else(|| panic!("no row {label}"));
        row.first.as_ref().map(|f| f.1.clone()).unwrap_or_default()
    };
    assert_eq!(first("feature-triangle-vertex"), "vertex 0");
    assert_eq!(first("feature-arc-right-end-m1e-3"), "arc", "inside the arc's normal cone the arc touches");
    assert_eq!(first("feature-arc-right-end-p1e-3"), "vertex 1", "beyond it the chord's end point touches");
    assert_eq!(first("feature-arc-left-end-p1e-3"), "vertex 0");
    for row in all.iter().filter(|r| r.label.starts_with("feature-box-tilt-")) {
        let tilt: f64 = row.label.trim_start_matches("feature-box-tilt-").trim_start_matches('p').parse().unwrap();
        if tilt <= 1e-10 {
            assert!(row.simultaneous, "{}: two corners within 1e-9 s are one simultaneous impact", row.label);
            // The exact answer has no spin; what is left is round-off of the symmetric solve.
            let w = row.omega_after.unwrap().abs();
            assert!(w < 1e-9, "{}: spin {w:e} rad/s after a flat landing", row.label);
        }
    }
    assert_clean(&r);
}

/// Bouncing bodies with e < 1 end as `Termination::Accumulation`, at the closed-form accumulation time where
/// there is one, within a bounded wall time (tolerances in `targeted::accumulation`).
#[test]
fn accumulation_ends_as_accumulation_in_bounded_time() {
    use targeted::accumulation::*;
    let r = rows(closures(), Duration::from_secs(10));
    print_rows(&r);
    for row in ok(r) {
        assert!(row.wall_seconds <= WALL_LIMIT, "{}: {} s", row.label, row.wall_seconds);
        if let Some(exact) = row.t_exact {
            assert_eq!(row.termination, "accumulation", "{}\n{}", row.label, row.toml);
            let e = (row.t_end - exact) / exact;
            assert!(e.abs() <= TIME_REL_TOL, "{}: accumulation time off by {e:e} relative", row.label);
        } else {
            assert!(row.termination == "accumulation" || row.termination == "duration", "{}", row.label);
        }
    }
}

/// The same runs satisfy every invariant, including the trajectory's tail between the last impact and the
/// extrapolated accumulation time (which `Trajectory::state_at` serves).
#[test]
fn accumulation_runs_satisfy_the_invariants() {
    let r = rows(targeted::accumulation::closures(), Duration::from_secs(10));
    print_rows(&r);
    assert_clean(&r);
}

/// Very fast bodies: the exact model has its one impact at the exact time at every speed up to 1e4 m/s; the
/// engine's tunnelling is recorded (printed) and its output is finite.
#[test]
fn fast_bodies_exact_impact_and_engine_tunnelling_recorded() {
    use targeted::fast::*;
    let r = rows(cases(impact_xcheck::engine::built()), Duration::from_secs(10));
    print_rows(&r);
    for row in r.iter().flatten() {
        assert_eq!(row.analytic_impacts, 1, "{}", row.label);
        assert!(row.analytic_time_error.unwrap().abs() <= TIME_TOL, "{}", row.label);
    }
    assert_clean(&r);
}

/// 10^4 elastic frictionless impacts: the exact model's energy drift stays below 1e-9 relative (justified in
/// `targeted::long_run`) for the disk and for a spinning box; the engine's drift is printed.
#[test]
fn ten_thousand_impacts_keep_the_exact_energy() {
    use targeted::long_run::*;
    let r = rows(cases(impact_xcheck::engine::built()), Duration::from_secs(30));
    print_rows(&r);
    let all = ok(r.to_vec());
    let disk = &all[0];
    assert_eq!(disk.analytic_impacts, DISK_IMPACTS);
    assert_eq!(disk.termination, "duration");
    for row in &all {
        assert!(row.analytic_drift_rel.abs() <= DRIFT_TOL, "{}: drift {:e}", row.label, row.analytic_drift_rel);
        assert!(row.analytic_max_drift_rel <= DRIFT_TOL, "{}: drift {:e}", row.label, row.analytic_max_drift_rel);
    }
    assert_clean(&r);
}

/// A very flat (p1 = 1e-4) and a very sharp (p1 = 1e3) parabola: no analytic penetration, no search failure.
#[test]
fn degenerate_parabolas_do_not_penetrate() {
    let r = rows(targeted::degenerate::cases(impact_xcheck::engine::built()), Duration::from_secs(10));
    print_rows(&r);
    for row in r.iter().flatten() {
        assert!(row.min_gap >= -stress::GAP_TOL, "{}: gap {:e} m", row.label, row.min_gap);
        assert_ne!(row.termination, "search-failed", "{}", row.label);
        assert!(row.impacts > 0, "{}: no impact", row.label);
    }
    assert_clean(&r);
}

/// Engine steps of 1e-5 s and 0.05 s: the engine runs every step and its output is finite (its errors are
/// printed: measurements).
#[test]
fn extreme_engine_steps_run_to_the_end() {
    let r = rows(targeted::extreme_dt::cases(impact_xcheck::engine::built()), Duration::from_secs(20));
    print_rows(&r);
    for row in r.iter().flatten() {
        let sc = Scene::parse(&row.toml, Path::new("x.toml")).unwrap();
        assert_eq!(row.steps, (sc.duration / row.dt).round() as usize, "{}", row.label);
        assert!(row.reference_impacts > 0 && row.engine_impacts > 0, "{}", row.label);
    }
    assert_clean(&r);
}

/// The stability maps, one per engine: a grid of cells, a figure with at least one band, SVG, PNG, CSV and JSON
/// written under the engine's name.
#[test]
fn stability_map_is_written() {
    for &engine in impact_xcheck::engine::built() {
        let dir = tempfile::tempdir().unwrap();
        let paths = stress::write_stability_map(engine, dir.path()).unwrap();
        let stem = format!("stability-map-{engine}");
        let csv = std::fs::read_to_string(dir.path().join(format!("{stem}.csv"))).unwrap();
        println!("{engine}:\n{csv}");
        let names: Vec<String> = paths.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
        for ext in ["svg", "png", "csv", "json"] {
            let n = format!("{stem}.{ext}");
            assert!(names.contains(&n), "{n} not written: {names:?}");
            assert!(std::fs::metadata(dir.path().join(&n)).unwrap().len() > 0, "{n} is empty");
        }
        let cells = stress::STABILITY_STEPS.len() * stress::STABILITY_SPEEDS.len();
        assert_eq!(csv.lines().count(), cells + 1);
        let svg = std::fs::read_to_string(dir.path().join(format!("{stem}.svg"))).unwrap();
        assert!(svg.contains("<svg") && svg.contains("Disk on a floor") && svg.contains(&engine.to_string()));
        // At the default step (1 ms) and moderate speeds the engine's impulse is within a few per cent.
        let cell = csv.lines().find(|l| l.starts_with("1e-3,1e0,")).expect("the 1 ms, 1 m/s cell");
        println!("{engine}, 1 ms, 1 m/s: {cell}");
        assert!(cell.contains(",true,"), "{engine} found the impact at 1 ms, 1 m/s");
        let worst: f64 = cell.rsplit(',').next().unwrap().parse().unwrap();
        assert!(worst < 0.05, "{engine}: worst error {worst} at 1 ms, 1 m/s");
    }
}

/// `stress::run` finishes within its time budget (plus the one-second grace) and says what it did not reach;
/// the same seed gives the same scenes.
#[test]
fn run_respects_its_time_budget_and_is_reproducible() {
    let budget = Duration::from_secs(2);
    let cfg = StressConfig {
        seed: 7,
        cases: 100_000,
        time_budget: Some(budget.as_secs_f64()),
        targeted: false,
        stability_map: true,
        ..StressConfig::default()
    };
    let start = Instant::now();
    let r = stress::run(&cfg);
    let took = start.elapsed();
    println!("{}", r.text());
    println!("took {:.2} s for a budget of {:.0} s", took.as_secs_f64(), budget.as_secs_f64());
    // The slowest random case measured took 0.4 s: budget + 1 s grace + 1 s slack.
    assert!(took <= budget + Duration::from_secs(2), "took {took:?}");
    assert!(r.cases_run < cfg.cases && r.cases_run > 0, "{} cases run", r.cases_run);
    assert!(r.not_reached.iter().any(|n| n.contains("random cases")), "{:?}", r.not_reached);

    let small = StressConfig { seed: 7, cases: 4, targeted: false, stability_map: false, ..StressConfig::default() };
    let (a, b) = (stress::run(&small), stress::run(&small));
    let strip = |r: &stress::StressReport| {
        r.cases
            .iter()
            .map(|c| (c.name.clone(), c.measurements.analytic_impacts, c.measurements.engines.clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(strip(&a), strip(&b));
    let text = |i| stress::random_scene(7, i, Choice::default()).unwrap().text;
    assert_eq!(text(3), text(3));
    assert!(a.not_reached.is_empty());
}
