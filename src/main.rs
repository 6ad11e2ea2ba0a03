//! `xcheck`: the command line. Parses arguments, calls the library, maps errors to exit codes
//! (0 success, 1 a check failed, 2 bad input).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};

use impact_xcheck::gate::{self, render, ToleranceError, Tolerances};
use impact_xcheck::output::summary::Summary;
use impact_xcheck::output::{table, write_atomic};
use impact_xcheck::report;
use impact_xcheck::{run_scene, RunOptions, Scene};

/// Cross-checks rapier2d against exact event-based impact mechanics.
///
/// With no command, runs the whole reference suite (every scene under reference/scenes/) and writes the
/// reports to reports/.
#[derive(Parser)]
#[command(name = "xcheck", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Run scenes and write DIR/<scene>/summary.json for each.
    Run(RunArgs),
    /// Run scenes on both sides and gate the engine's agreement with the exact model: exit 0 when every
    /// metric is within its tolerance, 1 when any is not, 2 on bad input.
    Check(CheckArgs),
    /// Run one scene over a grid of engine and analytic settings: run time against error, as CSV and figures.
    Sweep(SweepArgs),
    /// Join sweep CSVs (shards) into one table, with its figures.
    Merge(MergeArgs),
    /// List an MCAP log's channels, schemas, message counts and time range (and check its CRCs).
    Inspect(InspectArgs),
    /// Random and targeted stress scenes through both sides, checking the exact model's invariants; exit 1 on a
    /// violation (each written as a scene file that reproduces it).
    Stress(StressArgs),
}

#[derive(Args)]
struct InspectArgs {
    /// The MCAP file.
    file: PathBuf,
}

#[derive(Args)]
struct StressArgs {
    /// Seed of the random scenes (the same seed gives the same scenes).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Random scenes to run.
    #[arg(long, default_value_t = 200)]
    cases: usize,
    /// Wall-clock budget in seconds; what it does not reach is reported.
    #[arg(long)]
    time_budget: Option<f64>,
    /// Skip the engine side of the random scenes.
    #[arg(long)]
    no_engine: bool,
    /// Skip the targeted cases and the stability map.
    #[arg(long)]
    random_only: bool,
    /// Output folder.
    #[arg(long, default_value = "reports/stress")]
    out: PathBuf,
}

#[derive(Args)]
struct SweepArgs {
    /// The scene file.
    scene: PathBuf,
    /// Grid file (TOML: [engine] dt, solver_iterations, polygon_vertices, precision, ccd; [analytic]
    /// closed_form, rk4_step; repeats). Default: the built-in grid (README).
    #[arg(long)]
    grid: Option<PathBuf>,
    /// Run only share i of n of the grid (1 <= i <= n), e.g. for a CI matrix or Slurm array job.
    #[arg(long)]
    shard: Option<impact_xcheck::sweep::Shard>,
    /// Output folder. Default: reports/sweep/<scene name>/.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Impact-time target for the "cheapest setting" line (s).
    #[arg(long, default_value_t = 1e-3)]
    target_time: f64,
    /// Relative impulse target for the "cheapest setting" line.
    #[arg(long, default_value_t = 0.01)]
    target_impulse: f64,
    /// Worker threads (default: every core).
    #[arg(long)]
    threads: Option<usize>,
    /// Count only the first N impacts in the per-impact errors (later ones follow diverged trajectories).
    #[arg(long)]
    first_impacts: Option<usize>,
}

#[derive(Args)]
struct MergeArgs {
    /// Sweep CSV files (the shards).
    inputs: Vec<PathBuf>,
    /// The merged CSV; its figures are written beside it.
    #[arg(long, short, default_value = "sweep.csv")]
    out: PathBuf,
}

#[derive(Args)]
struct CheckArgs {
    /// Scene files (TOML) or folders of them. Default: reference/scenes/.
    scenes: Vec<PathBuf>,
    /// Tolerance file.
    #[arg(long, default_value = "reference/tolerances.toml")]
    tolerances: PathBuf,
    /// Also write the verdicts as JUnit XML here.
    #[arg(long)]
    junit: Option<PathBuf>,
    /// Also write the verdicts as a Markdown table here (e.g. $GITHUB_STEP_SUMMARY).
    #[arg(long)]
    markdown: Option<PathBuf>,
    /// Print every verdict, not only failures.
    #[arg(long, short)]
    verbose: bool,
    /// Test-only: give the engine this restitution instead of the scene's.
    #[arg(long, hide = true)]
    override_engine_restitution: Option<f64>,
    /// Test-only: give the engine this friction coefficient instead of the scene's.
    #[arg(long, hide = true)]
    override_engine_mu: Option<f64>,
}

#[derive(Args, Default)]
struct RunArgs {
    /// Scene files (TOML) or folders of them. Default: reference/scenes/.
    scenes: Vec<PathBuf>,
    /// Output folder; each scene writes into DIR/<scene name>/.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    /// Skip the engine side.
    #[arg(long)]
    analytic_only: bool,
    /// Print only the paths written, no impact tables.
    #[arg(long, short)]
    quiet: bool,
    /// Do not write the HTML reports and figures.
    #[arg(long)]
    no_report: bool,
    /// Tolerance file for the verdicts shown in the reports (skipped if the file does not exist).
    #[arg(long, default_value = "reference/tolerances.toml")]
    tolerances: PathBuf,
    /// Do not write DIR/<scene>/run.mcap.
    #[arg(long)]
    no_log: bool,
    /// Logging rate of run.mcap in samples per simulated second (default: the scene's [log] rate_hz, else 1000).
    #[arg(long)]
    log_rate: Option<f64>,
    /// Channel groups written to run.mcap: all, none, or a list of scene,plots,events.
    #[arg(long, default_value = "all")]
    log_channels: impact_xcheck::record::Channels,
    /// Chunk compression of run.mcap.
    #[arg(long, value_enum, default_value = "none")]
    log_compression: impact_xcheck::record::Compression,
}

/// Errors that mean the input was bad (exit code 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct InputError(String);

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Run(args)) => run(args),
        Some(Command::Check(args)) => check(args),
        Some(Command::Sweep(args)) => sweep(args),
        Some(Command::Merge(args)) => merge(args),
        Some(Command::Stress(args)) => stress(args),
        Some(Command::Inspect(args)) => match impact_xcheck::record::inspect(&args.file) {
            Ok(text) => {
                print!("{text}");
                Ok(ExitCode::SUCCESS)
            }
            Err(e) => Err(InputError(e.to_string()).into()),
        },
        None => run(RunArgs {
            out: PathBuf::from("reports"),
            tolerances: PathBuf::from("reference/tolerances.toml"),
            log_channels: impact_xcheck::record::Channels::ALL,
            ..RunArgs::default()
        }),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            if e.downcast_ref::<InputError>().is_some()
                || e.downcast_ref::<impact_xcheck::SceneError>().is_some()
                || e.downcast_ref::<ToleranceError>().is_some()
                || e.downcast_ref::<clap::Error>().is_some()
            {
                ExitCode::from(2)
            } else {
                ExitCode::from(3)
            }
        }
    }
}

/// Expands files and folders into scene files (a folder gives its `*.toml`, sorted).
fn scene_files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let defaults = [PathBuf::from("reference/scenes")];
    let inputs = if inputs.is_empty() { &defaults[..] } else { inputs };
    let mut files = Vec::new();
    for p in inputs {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .with_context(|| format!("reading folder {}", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "toml"))
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(InputError(format!("{}: no *.toml scene files in this folder", p.display())).into());
            }
            files.extend(found);
        } else if p.is_file() {
            files.push(p.clone());
        } else {
            return Err(InputError(format!("{}: no such scene file or folder", p.display())).into());
        }
    }
    Ok(files)
}

fn load_all(files: &[PathBuf]) -> Result<Vec<Scene>> {
    let mut scenes: Vec<Scene> = Vec::new();
    for f in files {
        let s = Scene::load(f)?;
        if let Some(prev) = scenes.iter().find(|p| p.name == s.name) {
            return Err(InputError(format!(
                "{}: scene name '{}' is also used by {}; output folders would collide",
                f.display(),
                s.name,
                prev.source.display()
            ))
            .into());
        }
        scenes.push(s);
    }
    Ok(scenes)
}

fn run(args: RunArgs) -> Result<ExitCode> {
    let files = scene_files(&args.scenes)?;
    // Validate every scene before writing anything.
    let scenes = load_all(&files)?;
    let options = RunOptions { analytic_only: args.analytic_only, all_laws: true, ..RunOptions::default() };
    let tolerances =
        if args.tolerances.is_file() && !args.analytic_only { Some(Tolerances::load(&args.tolerances)?) } else { None };
    let mut rows = Vec::new();
    let bar = indicatif::ProgressBar::new(scenes.len() as u64)
        .with_style(indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}").expect("valid template"));
    let mut written = Vec::new();
    for scene in &scenes {
        bar.set_message(scene.name.clone());
        let result = run_scene(scene, &options);
        let dir = args.out.join(&scene.name);
        let summary_path = dir.join("summary.json");
        write_atomic(&summary_path, Summary::from_run(&result).to_json().as_bytes())
            .with_context(|| format!("writing {}", summary_path.display()))?;
        bar.suspend(|| {
            if !args.quiet {
                let a = &result.analytic;
                println!(
                    "\n{} ({}, {} friction, e = {}, mu = {}): {} impacts, {}",
                    scene.name,
                    a.law.law.name(),
                    a.law.friction.name(),
                    a.law.restitution,
                    a.law.mu,
                    a.impacts.len(),
                    a.termination.describe()
                );
                print!("{}", table::impact_table(&a.impacts));
                print!("{}", table::side_by_side(&result));
            }
        });
        written.push(summary_path);
        if !args.no_log {
            let log = impact_xcheck::record::LogOptions {
                rate_hz: args.log_rate.or(scene.log_rate_hz).unwrap_or(impact_xcheck::record::DEFAULT_RATE_HZ),
                channels: args.log_channels,
                compression: args.log_compression,
            };
            log.validate().map_err(|e| InputError(format!("--log-rate: {e}")))?;
            let path = dir.join("run.mcap");
            impact_xcheck::record::write_run(&result, &path, &log)?;
            written.push(path);
        }
        if !args.no_report {
            let verdicts = match (&tolerances, &result.comparison) {
                (Some(t), Some(c)) => Some(gate::evaluate(&scene.name, c, t)),
                _ => None,
            };
            let files = report::write_scene(&result, &dir, verdicts.as_deref())?;
            written.push(files.last().expect("the page").clone());
            rows.push(report::index_row(&result, verdicts.as_deref()));
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    if !args.no_report {
        written.push(report::write_index(&args.out, &rows)?);
    }
    println!("\nwrote:");
    for p in &written {
        println!("  {}", display(p));
    }
    Ok(ExitCode::SUCCESS)
}

fn check(args: CheckArgs) -> Result<ExitCode> {
    let tolerances = Tolerances::load(&args.tolerances)?;
    let files = scene_files(&args.scenes)?;
    let scenes = load_all(&files)?;
    for name in tolerances.scenes.keys() {
        if !scenes.iter().any(|s| &s.name == name) {
            eprintln!("note: {} has tolerances for scene '{name}', which is not run", args.tolerances.display());
        }
    }
    let mut options = RunOptions::default();
    options.engine.override_restitution = args.override_engine_restitution;
    options.engine.override_mu = args.override_engine_mu;
    let bar = indicatif::ProgressBar::new(scenes.len() as u64);
    let mut verdicts = Vec::new();
    for scene in &scenes {
        let result = run_scene(scene, &options);
        let comparison = result.comparison.as_ref().expect("check runs the engine side");
        verdicts.extend(gate::evaluate(&scene.name, comparison, &tolerances));
        bar.inc(1);
    }
    bar.finish_and_clear();
    let failed = verdicts.iter().filter(|v| !v.pass).count();
    if args.verbose {
        for v in &verdicts {
            println!(
                "{} {:<36} {:<16} {:>12.4e} <= {:>10}",
                if v.pass { "ok  " } else { "FAIL" },
                v.scene,
                v.metric,
                v.value,
                if v.bound.is_infinite() { "off".to_string() } else { format!("{:.3e}", v.bound) }
            );
        }
    }
    print!("{}", render::failures(&verdicts));
    let mut written = Vec::new();
    if let Some(p) = &args.junit {
        write_atomic(p, render::junit(&verdicts).as_bytes()).with_context(|| format!("writing {}", p.display()))?;
        written.push(p.clone());
    }
    if let Some(p) = &args.markdown {
        write_atomic(p, render::markdown(&verdicts).as_bytes()).with_context(|| format!("writing {}", p.display()))?;
        written.push(p.clone());
    }
    println!(
        "gate: {} scenes, {} checks, {failed} failed (tolerances {})",
        scenes.len(),
        verdicts.len(),
        args.tolerances.display()
    );
    for p in &written {
        println!("wrote {}", display(p));
    }
    Ok(if failed == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

fn write_sweep(
    rows: &[impact_xcheck::sweep::Row],
    csv_path: &Path,
    scene: &str,
    figures: bool,
) -> Result<Vec<PathBuf>> {
    let csv = impact_xcheck::sweep::to_csv(rows).map_err(|e| anyhow::anyhow!("{e}"))?;
    write_atomic(csv_path, csv.as_bytes()).with_context(|| format!("writing {}", csv_path.display()))?;
    let mut written = vec![csv_path.to_path_buf()];
    if figures {
        let dir = csv_path.parent().unwrap_or(Path::new("."));
        for f in impact_xcheck::sweep::figures::sweep_figures(scene, rows) {
            written.extend(
                report::write_figure(&f, dir)?.into_iter().filter(|p| p.extension().is_some_and(|x| x == "svg")),
            );
        }
    }
    Ok(written)
}

fn print_cheapest(rows: &[impact_xcheck::sweep::Row], time: f64, impulse: f64) {
    let exact = rows.iter().find(|r| r.method == "closed-form");
    if let Some(e) = exact {
        println!("exact model (closed form): {:.3e} s per simulated second", e.wall_time_per_sim_s);
    }
    match impact_xcheck::sweep::cheapest(rows, time, impulse) {
        Some(r) => println!(
            "cheapest engine setting with impact time within {time:e} s and impulses within {:.1} %: {} dt {} s, {} iterations, {} arc points, ccd {}: {:.3e} s per simulated second (errors: time {:.2e} s, Lambda_N {:.2e}, Lambda_H {:.2e})",
            100.0 * impulse, r.method, r.dt, r.solver_iterations, r.polygon_vertices, r.ccd, r.wall_time_per_sim_s, r.impact_time_err, r.lambda_n_rel_err, r.lambda_h_rel_err
        ),
        None => println!("no engine setting of this grid reaches impact time within {time:e} s and impulses within {:.1} %", 100.0 * impulse),
    }
}

fn sweep(args: SweepArgs) -> Result<ExitCode> {
    let scene = Scene::load(&args.scene)?;
    let grid = match &args.grid {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| InputError(format!("{}: {e}", p.display())))?;
            let g: impact_xcheck::sweep::Grid =
                toml::from_str(&text).map_err(|e| InputError(format!("{}: {}", p.display(), e.to_string().trim())))?;
            g.validate().map_err(|e| InputError(format!("{}: {e}", p.display())))?;
            g
        }
        None => impact_xcheck::sweep::Grid::default(),
    };
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new().num_threads(n).build_global().map_err(|e| InputError(e.to_string()))?;
    }
    let total = grid.points().iter().enumerate().filter(|(k, _)| args.shard.is_none_or(|s| s.contains(*k))).count();
    let bar = indicatif::ProgressBar::new(total as u64).with_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} grid points, {elapsed} (eta {eta})")
            .expect("valid template"),
    );
    let rows = impact_xcheck::sweep::run(&scene, &grid, args.shard, args.first_impacts, &|| bar.inc(1));
    bar.finish_and_clear();
    let dir = args.out.clone().unwrap_or_else(|| PathBuf::from("reports/sweep").join(&scene.name));
    let csv_path = match args.shard {
        Some(s) => dir.join(format!("sweep.shard-{}-of-{}.csv", s.index, s.count)),
        None => dir.join("sweep.csv"),
    };
    let written = write_sweep(&rows, &csv_path, &scene.name, args.shard.is_none())?;
    print_cheapest(&rows, args.target_time, args.target_impulse);
    println!("{} grid points of {}", rows.len(), grid.points().len());
    for p in &written {
        println!("wrote {}", display(p));
    }
    Ok(ExitCode::SUCCESS)
}

fn merge(args: MergeArgs) -> Result<ExitCode> {
    if args.inputs.is_empty() {
        return Err(InputError("merge: give the sweep CSV files to join".into()).into());
    }
    let tables = args
        .inputs
        .iter()
        .map(|p| impact_xcheck::sweep::read_csv(p))
        .collect::<Result<Vec<_>, _>>()
        .map_err(InputError)?;
    let rows = impact_xcheck::sweep::merge(tables).map_err(InputError)?;
    let name = args.out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let written = write_sweep(&rows, &args.out, &name, true)?;
    println!("merged {} rows from {} files", rows.len(), args.inputs.len());
    for p in &written {
        println!("wrote {}", display(p));
    }
    Ok(ExitCode::SUCCESS)
}

fn stress(args: StressArgs) -> Result<ExitCode> {
    use impact_xcheck::stress::{self, StressConfig};
    if let Some(b) = args.time_budget {
        if !(b > 0.0 && b.is_finite()) {
            return Err(InputError(format!("--time-budget: expected a positive number of seconds, found {b}")).into());
        }
    }
    let config = StressConfig {
        seed: args.seed,
        cases: args.cases,
        time_budget: args.time_budget.map(std::time::Duration::from_secs_f64),
        engine: !args.no_engine,
        targeted: !args.random_only,
        stability_map: !args.random_only,
        ..StressConfig::default()
    };
    let spinner = indicatif::ProgressBar::new_spinner().with_message(format!("stress: {} random scenes", args.cases));
    spinner.enable_steady_tick(std::time::Duration::from_millis(200));
    let report = stress::run(&config);
    spinner.finish_and_clear();
    print!("{}", report.text());
    let written = report.write(&args.out).map_err(|e| anyhow::anyhow!("{e}"))?;
    for p in &written {
        println!("wrote {}", display(p));
    }
    Ok(if report.passed() { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

fn display(p: &Path) -> String {
    p.display().to_string()
}
