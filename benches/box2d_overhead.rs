//! What the harness costs on top of Box2D: `engine::simulate(EngineId::Box2d, ..)` on the paper scene without samples,
//! against a bare loop that builds the same world (with the adapter's own builder) and only calls
//! `b2World_Step` (through `Box2dWorld::step_native`) the same number of times, reading nothing. Both include
//! building the world. The paper scene has no moving line, so the bare loop is the same simulation.
//! (Needs the `box2d` feature, on by default.)

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};

use impact_xcheck::engine::box2d;
use impact_xcheck::engine::{simulate, EngineOptions};
use impact_xcheck::model::EngineId;
use impact_xcheck::scene::Scene;

const PAPER: &str = include_str!("../reference/scenes/paper-newton-frictionless.toml");

fn overhead(c: &mut Criterion) {
    let scene = Scene::parse(PAPER, Path::new("paper-newton-frictionless.toml")).expect("valid scene");
    let options = EngineOptions::default();
    let steps = (scene.duration / scene.engine.dt).round() as usize;

    let mut group = c.benchmark_group("box2d_overhead");
    group.bench_function("simulate", |b| b.iter(|| black_box(simulate(EngineId::Box2d, black_box(&scene), &options))));
    group.bench_function("bare_step_loop", |b| {
        b.iter(|| {
            let mut world = box2d::build(black_box(&scene), &options).expect("Box2D world");
            for _ in 0..steps {
                world.step_native().expect("Box2D step");
            }
            black_box(world.body)
        })
    });
    group.finish();
}

criterion_group!(benches, overhead);
criterion_main!(benches);
