//! Cost of the run log against the engine run it logs, on the frictionless paper scene (1 s, dt = 1 ms, both
//! sides): `engine::simulate` with samples (as the pipeline runs it), and the log written at 1 kHz (every
//! channel, uncompressed: the default) into memory and to a file (temporary file, fsync, rename); for scale,
//! 100 Hz, lz4 and zstd chunks, and one group of channels at a time.
//!
//! Before measuring, prints the median of a few timed runs of each and the ratio log / engine.

use std::hint::black_box;
use std::io::Cursor;
use std::path::Path;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};

use impact_xcheck::engine::{simulate, EngineOptions};
use impact_xcheck::record::{write_run, write_to, ChannelGroup, Channels, Compression, LogOptions};
use impact_xcheck::{run_scene, RunOptions, Scene};

const PAPER: &str = include_str!("../reference/scenes/paper-fitted-newton-frictionless.toml");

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

/// Mean CPU time (ms) of `f` over `n` runs, all threads counted.
fn cpu_ms(n: usize, mut f: impl FnMut()) -> Option<f64> {
    let start = process_cpu_ms()?;
    for _ in 0..n {
        f();
    }
    Some((process_cpu_ms()? - start) / n as f64)
}

fn bench(c: &mut Criterion) {
    let scene = Scene::parse(PAPER, Path::new("paper-fitted-newton-frictionless.toml")).expect("valid scene");
    let result = run_scene(&scene, &RunOptions::default());
    let engine_options = EngineOptions { record_samples: true, ..EngineOptions::default() };
    let at = |rate_hz: f64, channels: Channels| LogOptions { rate_hz, channels, ..LogOptions::default() };
    let compressed = |compression: Compression| LogOptions { compression, ..LogOptions::default() };
    let memory = |o: &LogOptions| write_to(&result, Cursor::new(Vec::with_capacity(1 << 20)), o).expect("written");
    let dir = tempfile::tempdir().expect("temporary folder");
    let file = dir.path().join("run.mcap");

    let engine_ms = median_ms(15, || drop(black_box(simulate(&scene, &engine_options))));
    let memory_ms = median_ms(15, || drop(black_box(memory(&LogOptions::default()))));
    let file_ms = median_ms(15, || {
        black_box(write_run(&result, &file, &LogOptions::default()).expect("written"));
    });
    let zstd_ms = median_ms(15, || drop(black_box(memory(&compressed(Compression::Zstd)))));
    let stats = write_run(&result, &file, &LogOptions::default()).expect("written");
    let zstd_bytes = write_run(&result, &file, &compressed(Compression::Zstd)).expect("written").bytes;
    println!(
        "median of 15: engine run {engine_ms:.2} ms; log at 1 kHz ({} messages, {} bytes): {memory_ms:.2} ms to memory \
         ({:.2}x the engine run), {file_ms:.2} ms to a file ({:.2}x); zstd ({zstd_bytes} bytes): {zstd_ms:.2} ms to \
         memory ({:.2}x)",
        stats.messages,
        stats.bytes,
        memory_ms / engine_ms,
        file_ms / engine_ms,
        zstd_ms / engine_ms
    );

    // CPU time, both threads of the log counted (10 ms clock ticks, so over some 200 runs).
    if let (Some(engine_cpu), Some(log_cpu)) = (
        cpu_ms(200, || drop(black_box(simulate(&scene, &engine_options)))),
        cpu_ms(200, || drop(black_box(memory(&LogOptions::default())))),
    ) {
        println!(
            "CPU time, mean of 200: engine run {engine_cpu:.2} ms; log at 1 kHz to memory {log_cpu:.2} ms ({:.2}x)",
            log_cpu / engine_cpu
        );
    }

    let mut g = c.benchmark_group("mcap_logging");
    g.bench_function("engine run, samples recorded", |b| b.iter(|| simulate(black_box(&scene), &engine_options)));
    g.bench_function("log 1 kHz, all channels, to memory", |b| b.iter(|| memory(&LogOptions::default())));
    g.bench_function("log 1 kHz, all channels, to a file", |b| {
        b.iter(|| write_run(black_box(&result), &file, &LogOptions::default()).expect("written"))
    });
    g.bench_function("log 100 Hz, all channels, to memory", |b| b.iter(|| memory(&at(100.0, Channels::ALL))));
    for c in [Compression::Lz4, Compression::Zstd] {
        let o = compressed(c);
        g.bench_function(format!("log 1 kHz, all channels, {c:?}, to memory"), |b| b.iter(|| memory(&o)));
    }
    for group in [ChannelGroup::Scene, ChannelGroup::Plots, ChannelGroup::Events] {
        let o = at(1000.0, Channels::only(&[group]));
        g.bench_function(format!("log 1 kHz, {group:?} only, to memory"), |b| b.iter(|| memory(&o)));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
