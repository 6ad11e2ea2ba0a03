//! What the harness costs on top of rapier: `engine::simulate` on the paper scene without samples, against a
//! bare loop that builds the same world (with the harness's own builder) and only calls
//! `PhysicsPipeline::step` (through `PhysicsWorld::step`) the same number of times. Both `f64`; both include
//! building the world.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};

use impact_xcheck::engine::rapier::rapier_f64;
use impact_xcheck::engine::{simulate, EngineOptions};
use impact_xcheck::model::EngineId;
use impact_xcheck::model::Precision;
use impact_xcheck::scene::Scene;

const PAPER: &str = include_str!("../reference/scenes/paper-newton-frictionless.toml");

fn overhead(c: &mut Criterion) {
    let mut scene = Scene::parse(PAPER, Path::new("paper-newton-frictionless.toml")).expect("valid scene");
    scene.engine.own.rapier2d.precision = Precision::F64;
    let options = EngineOptions::default();
    let steps = (scene.duration / scene.engine.dt).round() as usize;

    let mut group = c.benchmark_group("engine_overhead");
    group.bench_function("simulate", |b| {
        b.iter(|| black_box(simulate(EngineId::Rapier2d, black_box(&scene), &options)))
    });
    group.bench_function("bare_step_loop", |b| {
        b.iter(|| {
            let mut world = rapier_f64::build(black_box(&scene), &options);
            for _ in 0..steps {
                world.physics.step();
            }
            black_box(world.physics.bodies[world.body].translation())
        })
    });
    group.finish();
}

criterion_group!(benches, overhead);
criterion_main!(benches);
