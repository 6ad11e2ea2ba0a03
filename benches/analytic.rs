//! Cost of the analytic side: one paper run, free flight over 1 s and 100 s, the paper's RK4 method at
//! several steps beside the closed form (run time here, error printed once before measuring), and, in the
//! `contact` group, persistent contact (a box sliding to rest; the wedged damper with a vibrating platform over
//! its 0.5 s and over 2 s) with the exact model and the engine side by side on the same scene
//! (`contact/<scene>/exact` against `contact/<scene>/engine`), and before each pair the median ratio of 101
//! alternating runs of the two.

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};

use impact_xcheck::analytic::simulate;
use impact_xcheck::Scene;

const PAPER: &str = include_str!("../reference/scenes/paper-fitted-newton-frictionless.toml");
const SLIDE: &str = include_str!("../reference/scenes/box-slide-to-rest.toml");
const WEDGE: &str = include_str!("../reference/scenes/damper-wedge-vibrating.toml");

fn scene(text: &str) -> Scene {
    Scene::parse(text, Path::new("bench.toml")).expect("valid scene")
}

fn flight(duration: f64) -> Scene {
    scene(&format!(
        r#"
name = "flight"
duration = {duration}
[body]
mass = 1.0
inertia = 0.1
position = [0.0, 100.0]
velocity = [1.0, 30.0]
angular_velocity = 3.0
shape = {{ kind = "parabola", p1 = 2.0, p2 = 2.0, half_width = 1.0 }}
[[obstacles]]
name = "wall"
kind = "line"
point = [-50.0, 0.0]
direction = [0.0, 1.0]
[contact]
law = "newton"
friction = "none"
restitution = 1.0
"#
    ))
}

/// Medians of `n` runs of each side taken alternately, and the median of their ratios: a shared machine's
/// slow spells then fall on both sides alike (criterion measures one side after the other).
fn interleaved(s: &Scene, opts: &impact_xcheck::engine::EngineOptions, n: usize) -> (f64, f64, f64) {
    let time = |f: &dyn Fn()| {
        let t = Instant::now();
        f();
        t.elapsed().as_secs_f64()
    };
    let (mut exact, mut engine, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..n {
        let a = time(&|| drop(black_box(simulate(black_box(s)))));
        let b = time(&|| {
            drop(black_box(impact_xcheck::engine::simulate(
                impact_xcheck::model::EngineId::Rapier2d,
                black_box(s),
                opts,
            )))
        });
        exact.push(a);
        engine.push(b);
        ratio.push(a / b);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    (median(&mut exact), median(&mut engine), median(&mut ratio))
}

fn bench(c: &mut Criterion) {
    let paper = scene(PAPER);
    let mut g = c.benchmark_group("analytic");
    g.bench_function("paper 1 s, 3 impacts", |b| b.iter(|| simulate(black_box(&paper))));
    for d in [1.0, 100.0] {
        let s = flight(d);
        g.bench_function(format!("free flight {d} s"), |b| b.iter(|| simulate(black_box(&s))));
    }
    let exact = simulate(&paper);
    for h in [1e-2, 1e-3, 1e-4] {
        let s = scene(&format!("{PAPER}\n[analytic]\nflight = \"rk4\"\nrk4_step = {h}\n"));
        let rk = simulate(&s);
        let dt = rk.impacts.iter().zip(&exact.impacts).map(|(a, b)| (a.t - b.t).abs()).fold(0.0, f64::max);
        let dl =
            rk.impacts.iter().zip(&exact.impacts).map(|(a, b)| (a.lambda_n - b.lambda_n).abs()).fold(0.0, f64::max);
        println!(
            "rk4 h = {h:.0e}: {} steps, impacts {}, worst |dt| {dt:.2e} s, worst |dLambda_N| {dl:.2e} N s",
            rk.stats.rk4_steps,
            rk.impacts.len()
        );
        g.bench_function(format!("paper rk4 h={h:.0e}"), |b| b.iter(|| simulate(black_box(&s))));
    }
    g.finish();

    let mut g = c.benchmark_group("contact");
    let wedge_2s = WEDGE.replace("duration = 0.5", "duration = 2.0");
    for (name, text) in [
        ("box slide to rest 1 s", SLIDE),
        ("damper wedge vibrating 0.5 s", WEDGE),
        ("damper wedge vibrating 2 s", &wedge_2s),
    ] {
        let s = scene(text);
        let r = simulate(&s);
        println!(
            "{name}: {} contact phases, {} steps, {} right-hand sides, largest error ratio {:.2e}, drift {:.2e} m",
            r.stats.contact_phases,
            r.stats.contact_steps,
            r.stats.contact_evaluations,
            r.stats.contact_max_error,
            r.stats.contact_max_drift
        );
        let opts = impact_xcheck::engine::EngineOptions::default();
        let (exact, engine, ratio) = interleaved(&s, &opts, 101);
        println!(
            "{name}: interleaved, median of 101 alternating runs: exact {:.3} ms, engine {:.3} ms, exact / engine {ratio:.3}",
            exact * 1e3,
            engine * 1e3
        );
        g.bench_function(format!("{name}/exact"), |b| b.iter(|| simulate(black_box(&s))));
        g.bench_function(format!("{name}/engine"), |b| {
            b.iter(|| impact_xcheck::engine::simulate(impact_xcheck::model::EngineId::Rapier2d, black_box(&s), &opts))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
