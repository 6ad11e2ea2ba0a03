//! What the harness costs on top of Box2D, on every reference scene: `engine::simulate(EngineId::Box2d, ..)`
//! without samples, against
//!
//! - **outside**: a bare `boxdd` loop written here, as a user of Box2D would write it: the same world (every
//!   setting of `engine::box2d::world`), the same body and shapes (the pieces Box2D holds, read back once from a
//!   run: the fan of a dome is Box2D's own hull output), the same segments, and per step only what the
//!   simulation needs (each moving line's velocity set to its chord), reading nothing back;
//! - **adapter**: the adapter's own world (`box2d::build`) stepped with `Box2dWorld::step_native`, reading
//!   nothing (what the adapter's building costs beside the outside loop's).
//!
//! All include building the world. The three are timed interleaved (one of each in turn, `RUNS` times, medians
//! and the median of the per-turn ratios: a shared machine's slow spells fall on all alike), one scene after
//! the other, and printed as a table; criterion then measures the paper scene and the bouncing disk. With
//! `BOX2D_OVERHEAD_RUN` set it runs one variant of one scene only (see [`only`]), to count instructions.
//! (Needs the `box2d` feature, on by default.)

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

use boxdd::{shapes, BodyType, Foundation, Position, ShapeDef, SurfaceMaterial, Vec2, WorkerCount, World};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector2;

use impact_xcheck::engine::box2d::{self, limits};
use impact_xcheck::engine::{simulate, CollisionShape, EngineOptions};
use impact_xcheck::model::EngineId;
use impact_xcheck::scene::Scene;

/// Interleaved turns per scene.
const RUNS: usize = 21;

fn reference_scenes() -> Vec<(PathBuf, Scene)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("reference scenes")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files.into_iter().map(|f| (f.clone(), Scene::load(&f).expect("valid scene"))).collect()
}

fn v(x: Vector2<f64>) -> Vec2 {
    Vec2::new(x.x as f32, x.y as f32)
}

/// The scene's world built with `boxdd` alone, and its moving lines' bodies.
struct Outside {
    world: World,
    body: boxdd::BodyId,
    moving: Vec<(usize, boxdd::BodyId)>,
}

/// What the outside loop takes from the harness, once per scene: the body's pieces as Box2D holds them and the
/// segments.
struct Plan {
    pieces: CollisionShape,
    segments: Vec<limits::Segment>,
}

/// What the outside loop takes from the harness, checked: the outside loop ends where the adapter's run does.
fn plan(scene: &Scene) -> Plan {
    let run = simulate(EngineId::Box2d, scene, &EngineOptions::default());
    let plan = Plan { pieces: run.collision, segments: limits::check(scene).expect("a reference scene Box2D accepts") };
    let end = outside_run(scene, &plan);
    let want = run.final_state.position;
    assert_eq!([end[0] as f64, end[1] as f64], want, "{}: the outside loop is not the same simulation", scene.name);
    plan
}

fn outside_world(scene: &Scene, plan: &Plan) -> Outside {
    let f = Foundation::initialize_default().unwrap();
    let b = &scene.engine.own.box2d;
    let moving = scene.obstacles.iter().any(|l| l.is_moving());
    let hertz = if moving { 2.0 * b.contact_hertz } else { b.contact_hertz };
    let fan = matches!(plan.pieces, CollisionShape::Compound { .. });
    let def = f
        .world_builder()
        .gravity(v(scene.gravity))
        .restitution_threshold(0.0)
        .contact_hertz(hertz as f32)
        .contact_damping_ratio(b.damping_ratio as f32)
        .contact_speed(b.push_out_speed as f32)
        .maximum_linear_speed(box2d::MAX_LINEAR_SPEED)
        .enable_sleep(false)
        .enable_continuous(b.ccd || !fan)
        .enable_contact_softening(false)
        .worker_count(WorkerCount::default())
        .build()
        .unwrap();
    let mut world = f.create_world(def).unwrap();
    world.set_contact_recycle_distance(0.0).unwrap();
    let material = SurfaceMaterial::new()
        .with_friction(scene.contact.mu as f32)
        .and_then(|m| m.with_restitution(scene.contact.restitution as f32))
        .unwrap();
    let shape_def = |density| {
        ShapeDef::builder()
            .material(material)
            .density(density)
            .enable_contact_events(false)
            .enable_hit_events(false)
            .build()
            .unwrap()
    };
    let s = &scene.initial;
    let body_def = f
        .body_builder()
        .body_type(BodyType::Dynamic)
        .position(Position::new(s.position.x as f32, s.position.y as f32))
        .angle(s.angle as f32)
        .linear_velocity(v(s.velocity))
        .angular_velocity(s.omega as f32)
        .enable_sleep(false)
        .bullet(b.ccd || moving)
        .allow_fast_rotation(true)
        .enable_contact_recycling(false)
        .build()
        .unwrap();
    let body = world.create_body(body_def).unwrap();
    {
        let mut h = world.body(body).unwrap();
        let polygon = |vertices: &[nalgebra::Point2<f64>]| {
            shapes::polygon_from_points(vertices.iter().map(|p| Vec2::new(p.x as f32, p.y as f32)), 0.0).unwrap()
        };
        match &plan.pieces {
            CollisionShape::Ball { radius } => {
                h.create_circle(&shape_def(1.0), &shapes::circle(Vec2::new(0.0, 0.0), *radius as f32).unwrap())
            }
            CollisionShape::Cuboid { half_extents: x } => {
                h.create_polygon(&shape_def(1.0), &shapes::box_polygon(x[0] as f32, x[1] as f32).unwrap())
            }
            CollisionShape::Polygon { vertices } => h.create_polygon(&shape_def(1.0), &polygon(vertices)),
            CollisionShape::Compound { pieces } => {
                for p in pieces {
                    h.create_polygon(&shape_def(1.0), &polygon(p)).unwrap();
                }
                Ok(h.shapes().unwrap()[0])
            }
        }
        .unwrap();
        let mass = boxdd::MassData::new(scene.body.mass as f32, Vec2::new(0.0, 0.0), scene.body.inertia as f32);
        h.set_mass_data(mass.unwrap()).unwrap();
    }
    let mut lines = Vec::new();
    for (i, (line, seg)) in scene.obstacles.iter().zip(&plan.segments).enumerate() {
        let (at, centre) = if moving {
            (nalgebra::Point2::from(line.motion.displacement(0.0)), seg.centre.coords)
        } else {
            (seg.centre, Vector2::zeros())
        };
        let def = f
            .body_builder()
            .body_type(if moving { BodyType::Kinematic } else { BodyType::Static })
            .position(Position::new(at.x as f32, at.y as f32))
            .enable_sleep(false)
            .build()
            .unwrap();
        let id = world.create_body(def).unwrap();
        let a = line.tangent * seg.half_length;
        let segment = shapes::segment(v(centre - a), v(centre + a)).unwrap();
        world.body(id).unwrap().create_segment(&shape_def(0.0), &segment).unwrap();
        if line.is_moving() {
            lines.push((i, id));
        }
    }
    Outside { world, body, moving: lines }
}

/// Builds the outside world, steps it through the scene and reads where the body ended.
fn outside_run(scene: &Scene, plan: &Plan) -> [f32; 2] {
    let mut o = outside_world(scene, plan);
    let (dt, steps) = (scene.engine.dt, (scene.duration / scene.engine.dt).round() as usize);
    for k in 0..steps {
        for &(i, id) in &o.moving {
            let m = &scene.obstacles[i].motion;
            let u = (m.displacement((k + 1) as f64 * dt) - m.displacement(k as f64 * dt)) / dt;
            o.world.body(id).unwrap().set_linear_velocity(v(u)).unwrap();
        }
        drop(o.world.step(dt as f32, scene.engine.own.box2d.substeps as i32).unwrap());
    }
    let p = o.world.body(o.body).unwrap().position().unwrap();
    [p.x, p.y]
}

/// The adapter's world stepped natively, reading nothing.
fn adapter_run(scene: &Scene, options: &EngineOptions) {
    let mut world = box2d::build(scene, options).expect("Box2D world");
    for _ in 0..(scene.duration / scene.engine.dt).round() as usize {
        world.step_native().expect("Box2D step");
    }
    black_box(world.body);
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn table() {
    let options = EngineOptions::default();
    println!(
        "box2d_overhead, interleaved, medians of {RUNS} turns (ms); ratio: median of the per-turn simulate / outside"
    );
    println!(
        "{:<34} {:>6} {:>9} {:>9} {:>9} {:>8} {:>8}",
        "scene", "steps", "simulate", "outside", "adapter", "ratio", "adapter"
    );
    for (_, scene) in reference_scenes() {
        let plan = plan(&scene);
        let time = |f: &dyn Fn()| {
            let t = Instant::now();
            f();
            1e3 * t.elapsed().as_secs_f64()
        };
        let (mut sim, mut out, mut ada, mut ratio) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for _ in 0..RUNS {
            let a = time(&|| drop(black_box(simulate(EngineId::Box2d, black_box(&scene), &options))));
            let b = time(&|| {
                black_box(outside_run(black_box(&scene), &plan));
            });
            let c = time(&|| adapter_run(black_box(&scene), &options));
            sim.push(a);
            out.push(b);
            ada.push(c);
            ratio.push(a / b);
        }
        let (m_out, m_ada) = (median(&mut out), median(&mut ada));
        println!(
            "{:<34} {:>6} {:>9.3} {:>9.3} {:>9.3} {:>8.3} {:>8.3}",
            scene.name,
            (scene.duration / scene.engine.dt).round(),
            median(&mut sim),
            m_out,
            m_ada,
            median(&mut ratio),
            m_ada / m_out
        );
    }
}

/// `BOX2D_OVERHEAD_RUN=<scene>,<simulate|outside>,<n>`: only runs that, `n` times, and exits (for counting
/// instructions from outside, e.g. `perf stat -e instructions:u`, which a loaded machine does not disturb).
fn only(spec: &str) {
    let mut it = spec.split(',');
    let (name, variant) = (it.next().unwrap_or(""), it.next().unwrap_or(""));
    let n: usize = it.next().and_then(|n| n.parse().ok()).unwrap_or(1);
    let (_, scene) = reference_scenes().into_iter().find(|(_, s)| s.name == name).expect("a reference scene");
    let plan = plan(&scene);
    let options = EngineOptions::default();
    for _ in 0..n {
        match variant {
            "simulate" => drop(black_box(simulate(EngineId::Box2d, black_box(&scene), &options))),
            "outside" => {
                black_box(outside_run(black_box(&scene), &plan));
            }
            other => panic!("unknown variant {other}"),
        }
    }
}

fn overhead(c: &mut Criterion) {
    if let Ok(spec) = std::env::var("BOX2D_OVERHEAD_RUN") {
        only(&spec);
        std::process::exit(0);
    }
    table();
    let options = EngineOptions::default();
    let mut group = c.benchmark_group("box2d_overhead");
    for (_, scene) in reference_scenes()
        .into_iter()
        .filter(|(_, s)| matches!(s.name.as_str(), "paper-newton-frictionless" | "bouncing-disk"))
    {
        let plan = plan(&scene);
        group.bench_function(format!("{}/simulate", scene.name), |b| {
            b.iter(|| black_box(simulate(EngineId::Box2d, black_box(&scene), &options)))
        });
        group.bench_function(format!("{}/outside", scene.name), |b| {
            b.iter(|| black_box(outside_run(black_box(&scene), &plan)))
        });
    }
    group.finish();
}

criterion_group!(benches, overhead);
criterion_main!(benches);
