//! Cost and size of the run log against the engine runs it logs (every engine built in), on the frictionless
//! paper scene (1 s) and on bouncing-disk (12 s simulated, the analytic side up to its accumulation point).
//!
//! Per scene: `engine::simulate` with samples (as the pipeline runs it), and the log written at 1 kHz with every
//! channel into memory, uncompressed and with lz4 and zstd chunks: the time relative to the engine run and the
//! bytes per simulated second. On the paper scene also, for scale: into a file (temporary file, fsync, rename),
//! 100 Hz, and one group of channels at a time.
//!
//! Before measuring, prints a table: per scene and compression the median wall time of 15 runs and the mean CPU
//! time (all threads: the log encodes on one and writes on another) over some 2 s of runs, each against the
//! engine run's, measured in the same process one after the other; and the bytes. The machine may be shared:
//! compare ratios, not times.

use std::hint::black_box;
use std::io::Cursor;
use std::path::Path;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};

use impact_xcheck::engine::{simulate, EngineOptions};
use impact_xcheck::model::EngineId;
use impact_xcheck::record::{write_run, write_to, ChannelGroup, Channels, Compression, LogOptions};
use impact_xcheck::{run_scene, RunOptions, RunResult, Scene};

const PAPER: (&str, &str) = (
    "paper-fitted-newton-frictionless.toml",
    include_str!("../reference/scenes/paper-fitted-newton-frictionless.toml"),
);
const BOUNCING: (&str, &str) = ("bouncing-disk.toml", include_str!("../reference/scenes/bouncing-disk.toml"));

const COMPRESSIONS: [Compression; 3] = [Compression::None, Compression::Lz4, Compression::Zstd];

fn median_ms(n: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..n)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[n / 2]
}

/// CPU time of this process (user + system, all threads), where /proc tells it (Linux), in ms.
fn process_cpu_ms() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which may hold spaces): utime and stime are the 12th and 13th.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks * 10.0) // USER_HZ = 100 on Linux
}

/// Mean CPU time (ms, all threads) of `f` over as many runs as fill about `budget_ms` of wall time (the clock
/// ticks are 10 ms), or None where /proc does not tell.
fn cpu_ms(budget_ms: f64, mut f: impl FnMut()) -> Option<f64> {
    let start = (process_cpu_ms()?, Instant::now());
    let mut n = 0;
    while n < 3 || start.1.elapsed().as_secs_f64() * 1e3 < budget_ms {
        f();
        n += 1;
    }
    Some((process_cpu_ms()? - start.0) / n as f64)
}

fn load((name, text): (&str, &str)) -> (Scene, RunResult) {
    let scene = Scene::parse(text, Path::new(name)).expect("valid scene");
    let result = run_scene(&scene, &RunOptions::default());
    (scene, result)
}

fn engine_options() -> EngineOptions {
    EngineOptions { record_samples: true, ..EngineOptions::default() }
}

fn to_memory(result: &RunResult, options: &LogOptions) -> Vec<u8> {
    write_to(result, Cursor::new(Vec::with_capacity(1 << 20)), options).expect("written").0.into_inner()
}

fn compressed(compression: Compression) -> LogOptions {
    LogOptions { compression, ..LogOptions::default() }
}

/// Simulated time the log spans (s): the longer of the two sides.
fn simulated(result: &RunResult) -> f64 {
    let engine_end = result.engines.iter().map(|e| e.run.final_state.t).fold(0.0, f64::max);
    engine_end.max(result.analytic.trajectory.end)
}

/// One table row per compression: time against the engine run, bytes per simulated second.
fn table(name: &str, scene: &Scene, result: &RunResult) {
    // The log holds every engine of the run, so it is measured against all of their runs together.
    let engines: Vec<EngineId> = result.engines.iter().map(|e| e.engine).collect();
    let engine = || {
        for &id in &engines {
            drop(black_box(simulate(id, scene, &engine_options())));
        }
    };
    let engine_ms = median_ms(15, engine);
    let engine_cpu = cpu_ms(2000.0, engine).unwrap_or(f64::NAN);
    let seconds = simulated(result);
    println!(
        "{name}: engine runs ({}) {engine_ms:.2} ms wall (median of 15), {engine_cpu:.2} ms CPU (mean over 2 s), \
         {seconds:.3} s simulated",
        engines.iter().map(|e| e.to_string()).collect::<Vec<_>>().join(" + ")
    );
    println!(
        "  {:<6} {:>9} {:>8} {:>9} {:>8} {:>10} {:>13} {:>13}",
        "chunks", "wall (ms)", "x engine", "CPU (ms)", "x engine", "bytes", "bytes / sim s", "MB / sim 10 s"
    );
    for c in COMPRESSIONS {
        let o = compressed(c);
        let log = || drop(black_box(to_memory(result, &o)));
        let ms = median_ms(15, log);
        let cpu = cpu_ms(2000.0, log).unwrap_or(f64::NAN);
        let bytes = to_memory(result, &o).len();
        let per_s = bytes as f64 / seconds;
        println!(
            "  {:<6} {ms:>9.2} {:>8.2} {cpu:>9.2} {:>8.2} {bytes:>10} {per_s:>13.0} {:>13.2}",
            format!("{c:?}").to_lowercase(),
            ms / engine_ms,
            cpu / engine_cpu,
            per_s * 10.0 / 1e6
        );
    }
}

fn bench(c: &mut Criterion) {
    let (paper, paper_run) = load(PAPER);
    let (bouncing, bouncing_run) = load(BOUNCING);
    table("paper", &paper, &paper_run);
    table("bouncing-disk", &bouncing, &bouncing_run);
    // rapier2d alone: the lighter engine run, so the harder ratio.
    let rapier = RunOptions { engines: vec![EngineId::Rapier2d], ..RunOptions::default() };
    table("paper, rapier2d only", &paper, &run_scene(&paper, &rapier));
    table("bouncing-disk, rapier2d only", &bouncing, &run_scene(&bouncing, &rapier));

    let dir = tempfile::tempdir().expect("temporary folder");
    let file = dir.path().join("run.mcap");
    let at = |rate_hz: f64, channels: Channels| LogOptions { rate_hz, channels, ..LogOptions::default() };

    let mut g = c.benchmark_group("mcap_logging");
    for (name, scene, result) in [("paper", &paper, &paper_run), ("bouncing-disk", &bouncing, &bouncing_run)] {
        for side in &result.engines {
            g.bench_function(format!("{name}: {} run, samples recorded", side.engine), |b| {
                b.iter(|| simulate(side.engine, black_box(scene), &engine_options()))
            });
        }
        for c in COMPRESSIONS {
            let o = compressed(c);
            g.bench_function(format!("{name}: log 1 kHz, all channels, {c:?}, to memory"), |b| {
                b.iter(|| to_memory(result, &o))
            });
        }
    }
    g.bench_function("paper: log 1 kHz, all channels, default, to a file", |b| {
        b.iter(|| write_run(black_box(&paper_run), &file, &LogOptions::default()).expect("written"))
    });
    g.bench_function("paper: log 100 Hz, all channels, default, to memory", |b| {
        b.iter(|| to_memory(&paper_run, &at(100.0, Channels::ALL)))
    });
    for group in [ChannelGroup::Scene, ChannelGroup::Plots, ChannelGroup::Events] {
        let o = at(1000.0, Channels::only(&[group]));
        g.bench_function(format!("paper: log 1 kHz, {group:?} only, default, to memory"), |b| {
            b.iter(|| to_memory(&paper_run, &o))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
