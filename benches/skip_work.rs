//! Work scales with what a scene asks for: each pair runs the same scene with and without a feature.
//!
//! - analytic side, frictionless vs Coulomb with `mu = 0` vs Coulomb with `mu = 0.5` (an oblique bouncing disk,
//!   24 impacts on each: its normal motion does not depend on friction): no friction work when `mu = 0`;
//! - engine side without and with per-step samples (the paper scene, 1000 steps);
//! - closed-form flight vs the paper's RK4 at 1 ms (no stepping in closed form);
//! - one line in reach vs the same scene with 20 more lines far out of reach (the event search skips a line
//!   until the centre of mass comes within the body's bounding radius of it), analytic side and engine side.
//!
//! The facts that make each pair comparable (impacts, searches, steps) are printed once before measuring.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};

use impact_xcheck::analytic::laws::resolve;
use impact_xcheck::analytic::simulate;
use impact_xcheck::engine::{self, EngineOptions};
use impact_xcheck::model::FlightMethod;
use impact_xcheck::model::{ContactLaw, FrictionModel, ImpactLaw};
use impact_xcheck::scene::ShapeFile;
use impact_xcheck::scene::{Scene, SceneFile};
use impact_xcheck::stress::scene_text;

const PAPER: &str = include_str!("../reference/scenes/paper-fitted-newton-frictionless.toml");

/// A disk dropped from 5 m, moving sideways at 2 m/s, e = 0.5: 24 impacts, then accumulation (3.03 s).
fn disk_file() -> SceneFile {
    let body = scene_text::body(1.0, 0.125, [0.0, 5.5], 0.0, [2.0, 0.0], 0.0, ShapeFile::Circle { radius: 0.5 });
    let mut f = scene_text::scene_file("bench-disk", "oblique bouncing disk", 4.0, [0.0, -9.81], body);
    f.obstacles.push(scene_text::line("floor", [0.0, 0.0], [1.0, 0.0]));
    f.contact = scene_text::contact(ImpactLaw::Newton, FrictionModel::None, 0.5, None);
    f
}

fn scene(f: &SceneFile) -> Scene {
    Scene::parse(&scene_text::to_toml(f, "bench"), Path::new("bench.toml")).expect("valid bench scene")
}

fn with_friction(friction: FrictionModel, mu: Option<f64>) -> Scene {
    let mut f = disk_file();
    f.contact = scene_text::contact(ImpactLaw::Newton, friction, 0.5, mu);
    scene(&f)
}

/// The disk scene with 20 more lines, 100 m to 290 m from the disk in every direction (never reached).
fn with_far_lines() -> Scene {
    let mut f = disk_file();
    for k in 0..20 {
        let a = std::f64::consts::TAU * k as f64 / 20.0 + 0.1;
        let (n, d) = ((a.cos(), a.sin()), 100.0 + 10.0 * k as f64);
        f.obstacles.push(scene_text::line(&format!("far{k}"), [n.0 * d, 5.5 + n.1 * d], [-n.1, n.0]));
    }
    scene(&f)
}

fn bench(c: &mut Criterion) {
    // Friction.
    let none = with_friction(FrictionModel::None, None);
    let mu0 = with_friction(FrictionModel::Coulomb, Some(0.0));
    let mu = with_friction(FrictionModel::Coulomb, Some(0.5));
    for (name, s) in [("none", &none), ("coulomb mu=0", &mu0), ("coulomb mu=0.5", &mu)] {
        let r = simulate(s);
        let regimes: std::collections::BTreeSet<&str> = r.impacts.iter().map(|i| i.regime.name()).collect();
        println!("friction {name}: {} impacts, regimes {regimes:?}, {}", r.impacts.len(), r.termination);
    }
    let mut g = c.benchmark_group("friction");
    g.bench_function("analytic none", |b| b.iter(|| simulate(black_box(&none))));
    g.bench_function("analytic coulomb mu=0", |b| b.iter(|| simulate(black_box(&mu0))));
    g.bench_function("analytic coulomb mu=0.5", |b| b.iter(|| simulate(black_box(&mu))));
    g.finish();

    // The impact map alone: Coulomb with mu = 0 (returns before any friction work), a slip that sticks, and a
    // slip that reverses (B large against mu C), on the same G and approach.
    let g = nalgebra::Matrix2::new(2.0, 0.9, 0.9, 3.0);
    let approach = nalgebra::Vector2::new(-3.0, 1.0);
    let law = |mu: f64| ContactLaw { law: ImpactLaw::Newton, friction: FrictionModel::Coulomb, restitution: 0.5, mu };
    for (name, l) in [
        ("mu=0", law(0.0)),
        ("mu=0.2", law(0.2)),
        ("mu=0.5", law(0.5)),
        ("none", ContactLaw { friction: FrictionModel::None, ..law(0.0) }),
    ] {
        println!("impact map {name}: regime {:?}", resolve(&l, &g, &approach).regime);
    }
    let mut g_ = c.benchmark_group("impact map");
    for (name, l) in [
        ("none", ContactLaw { friction: FrictionModel::None, ..law(0.0) }),
        ("coulomb mu=0", law(0.0)),
        ("coulomb mu=0.2", law(0.2)),
        ("coulomb mu=0.5", law(0.5)),
    ] {
        g_.bench_function(name, |b| b.iter(|| resolve(black_box(&l), black_box(&g), black_box(&approach))));
    }
    g_.finish();

    // Engine samples.
    let paper = Scene::parse(PAPER, Path::new("paper.toml")).expect("paper scene");
    let (off, on) = (EngineOptions::default(), EngineOptions { record_samples: true, ..EngineOptions::default() });
    println!(
        "engine: {} steps; samples off: {}, on: {}",
        engine::simulate(impact_xcheck::model::EngineId::Rapier2d, &paper, &off).steps,
        engine::simulate(impact_xcheck::model::EngineId::Rapier2d, &paper, &off).samples.len(),
        engine::simulate(impact_xcheck::model::EngineId::Rapier2d, &paper, &on).samples.len()
    );
    let mut g = c.benchmark_group("engine samples");
    g.bench_function("off", |b| {
        b.iter(|| engine::simulate(impact_xcheck::model::EngineId::Rapier2d, black_box(&paper), &off))
    });
    g.bench_function("on", |b| {
        b.iter(|| engine::simulate(impact_xcheck::model::EngineId::Rapier2d, black_box(&paper), &on))
    });
    g.finish();

    // Flight.
    let closed = none.clone();
    let mut rk4 = none.clone();
    rk4.analytic.flight = FlightMethod::Rk4;
    rk4.analytic.rk4_step = 1e-3;
    for (name, s) in [("closed form", &closed), ("rk4 1 ms", &rk4)] {
        let r = simulate(s);
        println!(
            "flight {name}: {} impacts, {} searches, {} rk4 steps",
            r.impacts.len(),
            r.stats.searches,
            r.stats.rk4_steps
        );
    }
    let mut g = c.benchmark_group("flight");
    g.bench_function("closed form", |b| b.iter(|| simulate(black_box(&closed))));
    g.bench_function("rk4 1 ms", |b| b.iter(|| simulate(black_box(&rk4))));
    g.finish();

    // Lines out of reach.
    let far = with_far_lines();
    for (name, s) in [("1 line", &none), ("21 lines", &far)] {
        let r = simulate(s);
        println!("reach {name}: {} impacts, {} searches, {}", r.impacts.len(), r.stats.searches, r.termination);
    }
    let mut g = c.benchmark_group("lines in reach");
    g.bench_function("analytic 1 line", |b| b.iter(|| simulate(black_box(&none))));
    g.bench_function("analytic 1 line + 20 out of reach", |b| b.iter(|| simulate(black_box(&far))));
    g.bench_function("engine 1 line", |b| {
        b.iter(|| engine::simulate(impact_xcheck::model::EngineId::Rapier2d, black_box(&none), &off))
    });
    g.bench_function("engine 1 line + 20 out of reach", |b| {
        b.iter(|| engine::simulate(impact_xcheck::model::EngineId::Rapier2d, black_box(&far), &off))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default();
    targets = bench
}
criterion_main!(benches);
