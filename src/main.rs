//! `xcheck`: the command line. Parses flags into the library's settings, shows progress, prints the outcome and
//! maps the one error type to the exit code (0 success, 1 a check failed, 2 bad input, 3 an output could not be
//! written; [`impact_xcheck::Error::exit_code`]).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use impact_xcheck::output::{console, write_atomic};
use impact_xcheck::suite::{CheckPlan, CheckSettings, RunPlan, RunSettings};
use impact_xcheck::{gate, record, report, stress, sweep, Error, Scene};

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
    /// Run scenes on both sides and judge every metric: agrees, known deviation, improved, new deviation or
    /// regressed. Exit 0 when everything agrees or is a known deviation, 1 on regressed / improved / new
    /// deviation (or a recorded deviation without a finding), 2 on bad input.
    Check(CheckArgs),
    /// Compare two result folders (or two summary.json files): which metrics and verdicts changed.
    Diff(DiffArgs),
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
    shard: Option<sweep::Shard>,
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
struct DiffArgs {
    /// The earlier results: an output folder of `xcheck run` (with <scene>/summary.json) or one summary.json.
    before: PathBuf,
    /// The later results, the same way.
    after: PathBuf,
    /// Also write the changes as a Markdown table here.
    #[arg(long)]
    markdown: Option<PathBuf>,
    /// Also write the changes as an HTML page here.
    #[arg(long)]
    html: Option<PathBuf>,
}

#[derive(Args)]
struct GateFiles {
    /// What agreement with exact mechanics means: a bound per metric, each with its reason.
    #[arg(long, default_value = "reference/agreement.toml")]
    agreement: PathBuf,
    /// The known deviations of the pinned engine: measured value, band, finding.
    #[arg(long, default_value = "reference/deviations.toml")]
    deviations: PathBuf,
}

#[derive(Args)]
struct CheckArgs {
    /// Scene files (TOML) or folders of them. Default: reference/scenes/.
    scenes: Vec<PathBuf>,
    #[command(flatten)]
    gate: GateFiles,
    /// Re-measure the scenes given and rewrite their records in the deviations file: new values and bands,
    /// records removed where the metric now agrees, records added (with an empty finding to write) for new
    /// deviations. Comments and findings are kept.
    #[arg(long)]
    accept: bool,
    /// Relative half-width of the bands --accept writes.
    #[arg(long, default_value_t = gate::deviations::BAND_MARGIN)]
    band_margin: f64,
    /// Also write the verdicts as JUnit XML here.
    #[arg(long)]
    junit: Option<PathBuf>,
    /// Also write the verdicts as a Markdown table here (e.g. $GITHUB_STEP_SUMMARY).
    #[arg(long)]
    markdown: Option<PathBuf>,
    /// Print every metric's verdict, not only the scene lines and failures.
    #[arg(long, short)]
    verbose: bool,
    /// Test-only: give the engine this restitution instead of the scene's.
    #[arg(long, hide = true)]
    override_engine_restitution: Option<f64>,
    /// Test-only: give the engine this friction coefficient instead of the scene's.
    #[arg(long, hide = true)]
    override_engine_mu: Option<f64>,
}

#[derive(Parser)]
struct RunArgs {
    /// Scene files (TOML) or folders of them. Default: reference/scenes/.
    scenes: Vec<PathBuf>,
    /// Output folder; each scene writes into DIR/<scene name>/.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    /// Skip the engine side.
    #[arg(long)]
    analytic_only: bool,
    /// Print only the summary line and the index path.
    #[arg(long, short)]
    quiet: bool,
    /// Print each scene's impact tables and every path written, as well as its line.
    #[arg(long, short)]
    verbose: bool,
    /// Do not write the HTML reports and figures.
    #[arg(long)]
    no_report: bool,
    /// Agreement file for the verdicts (no verdicts if it does not exist).
    #[arg(long, default_value = "reference/agreement.toml")]
    agreement: PathBuf,
    /// Known deviations for the verdicts.
    #[arg(long, default_value = "reference/deviations.toml")]
    deviations: PathBuf,
    /// Do not write DIR/<scene>/run.mcap.
    #[arg(long)]
    no_log: bool,
    /// Logging rate of run.mcap in samples per simulated second (default: the scene's [log] rate_hz, else 1000).
    #[arg(long)]
    log_rate: Option<f64>,
    /// Channel groups written to run.mcap: all, none, or a list of scene,plots,events.
    #[arg(long, default_value = "all")]
    log_channels: record::Channels,
    /// Chunk compression of run.mcap.
    #[arg(long, value_enum, default_value = "none")]
    log_compression: record::Compression,
}

type Result<T> = std::result::Result<T, Error>;

fn main() -> ExitCode {
    // A closed pipe (`xcheck run | head`) ends the process quietly, as it does for any Unix filter, instead of
    // a panic in `println!`.
    #[cfg(unix)]
    // SAFETY: restores the default disposition of one signal before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Run(args)) => run(args),
        // No command: the whole reference suite with every default.
        None => run(RunArgs::parse_from(["xcheck-run"])),
        Some(Command::Check(args)) => check(args),
        Some(Command::Diff(args)) => diff(args),
        Some(Command::Sweep(args)) => sweep(args),
        Some(Command::Merge(args)) => merge(args),
        Some(Command::Stress(args)) => stress(args),
        Some(Command::Inspect(args)) => inspect(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

fn progress(len: usize, template: &str) -> indicatif::ProgressBar {
    indicatif::ProgressBar::new(len as u64)
        .with_style(indicatif::ProgressStyle::with_template(template).expect("valid template"))
}

fn run(args: RunArgs) -> Result<ExitCode> {
    let plan = RunPlan::new(RunSettings {
        scenes: args.scenes,
        out: args.out,
        analytic_only: args.analytic_only,
        report: !args.no_report,
        log: (!args.no_log).then_some((args.log_rate, args.log_channels, args.log_compression)),
        agreement: args.agreement,
        deviations: args.deviations,
        verbose: args.verbose,
    })?;
    let bar = progress(plan.scenes().len(), "{bar:30} {pos}/{len} scenes");
    let outcome = plan.run(&|| bar.inc(1))?;
    bar.finish_and_clear();
    let mut written = Vec::new();
    for s in &outcome.scenes {
        if s.orphans > 0 {
            eprintln!("note: removed {} temporary files of an interrupted run in {}", s.orphans, s.dir.display());
        }
        if !args.quiet {
            print!("{}", s.text);
        }
        written.extend(s.written.iter().cloned());
    }
    written.extend(outcome.index.iter().cloned());
    if args.verbose {
        println!("\nwrote:");
        for p in &written {
            println!("  {}", p.display());
        }
    }
    let statuses: Vec<gate::Status> = outcome.scenes.iter().filter_map(|s| s.status).collect();
    println!("\n{}", console::suite_line(&statuses, statuses.len(), outcome.scenes.len()));
    let out = &plan.settings().out;
    match &outcome.index {
        Some(p) => println!(
            "report: {} (summary.json{} and a page per scene under {}/<scene>/)",
            p.display(),
            if args.no_log { "" } else { ", run.mcap" },
            out.display()
        ),
        None => println!("results: {}/<scene>/summary.json", out.display()),
    }
    Ok(ExitCode::SUCCESS)
}

fn check(args: CheckArgs) -> Result<ExitCode> {
    let plan = CheckPlan::new(CheckSettings {
        scenes: args.scenes,
        agreement: args.gate.agreement,
        deviations: args.gate.deviations,
        accept: args.accept.then_some(args.band_margin),
        junit: args.junit,
        markdown: args.markdown,
        verbose: args.verbose,
        override_engine: (args.override_engine_restitution, args.override_engine_mu),
    })?;
    let bar = indicatif::ProgressBar::new(plan.scenes().len() as u64);
    let outcome = plan.run(&|scene: &Scene| {
        bar.set_message(console::printable(&scene.name));
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    eprint!("{}", outcome.notes);
    print!("{}", outcome.text);
    Ok(if outcome.failed == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

fn diff(args: DiffArgs) -> Result<ExitCode> {
    use gate::diff::{diff, ResultSet};
    let d = diff(&ResultSet::load(&args.before)?, &ResultSet::load(&args.after)?);
    print!("{}", d.text());
    for (path, page) in [(&args.markdown, d.markdown()), (&args.html, d.html())] {
        if let Some(p) = path {
            write_atomic(p, page.as_bytes()).map_err(Error::write(p))?;
            println!("wrote {}", p.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn inspect(args: InspectArgs) -> Result<ExitCode> {
    let text = record::inspect(&args.file).map_err(|e| Error::Input(e.to_string()))?;
    print!("{text}");
    Ok(ExitCode::SUCCESS)
}

/// Writes a sweep table and, for a whole (unsharded) table, its figures; returns the files written.
fn write_sweep(rows: &[sweep::Row], csv_path: &Path, scene: &str, figures: bool) -> Result<Vec<PathBuf>> {
    let csv =
        sweep::to_csv(rows).map_err(|e| Error::Write { path: csv_path.into(), cause: std::io::Error::other(e) })?;
    write_atomic(csv_path, csv.as_bytes()).map_err(Error::write(csv_path))?;
    let mut written = vec![csv_path.to_path_buf()];
    if figures {
        let dir = csv_path.parent().unwrap_or(Path::new("."));
        for f in sweep::figures::sweep_figures(scene, rows) {
            written.extend(
                report::write_figure(&f, dir)?.into_iter().filter(|p| p.extension().is_some_and(|x| x == "svg")),
            );
        }
    }
    Ok(written)
}

fn sweep(args: SweepArgs) -> Result<ExitCode> {
    let scene = Scene::load(&args.scene)?;
    let grid = match &args.grid {
        Some(p) => sweep::Grid::load(p, scene.duration).map_err(Error::Input)?,
        None => sweep::Grid::default(),
    };
    if let Some(n) = args.threads {
        if n == 0 || n > MAX_THREADS {
            return Err(Error::Input(format!("--threads: expected 1 to {MAX_THREADS}, found {n}")));
        }
        rayon::ThreadPoolBuilder::new().num_threads(n).build_global().map_err(|e| Error::Input(e.to_string()))?;
    }
    let total = grid.points().iter().enumerate().filter(|(k, _)| args.shard.is_none_or(|s| s.contains(*k))).count();
    let bar = progress(total, "{bar:30} {pos}/{len} grid points, {elapsed} (eta {eta})");
    let rows = sweep::run(&scene, &grid, args.shard, args.first_impacts, &|| bar.inc(1));
    bar.finish_and_clear();
    let dir = args.out.clone().unwrap_or_else(|| PathBuf::from("reports/sweep").join(&scene.name));
    let csv_path = match args.shard {
        Some(s) => dir.join(format!("sweep.shard-{}-of-{}.csv", s.index, s.count)),
        None => dir.join("sweep.csv"),
    };
    let written = write_sweep(&rows, &csv_path, &scene.name, args.shard.is_none())?;
    print!("{}", sweep::cheapest_text(&rows, args.target_time, args.target_impulse));
    println!("{} grid points of {}", rows.len(), grid.points().len());
    for p in &written {
        println!("wrote {}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn merge(args: MergeArgs) -> Result<ExitCode> {
    if args.inputs.is_empty() {
        return Err(Error::Input("merge: give the sweep CSV files to join".into()));
    }
    let tables = args
        .inputs
        .iter()
        .map(|p| sweep::read_csv(p).map(|rows| (p.clone(), rows)))
        .collect::<std::result::Result<Vec<_>, _>>()
        .map_err(Error::Input)?;
    let rows = sweep::merge(tables).map_err(Error::Input)?;
    let name = args.out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let written = write_sweep(&rows, &args.out, &name, true)?;
    println!("merged {} rows from {} files", rows.len(), args.inputs.len());
    for p in &written {
        println!("wrote {}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn stress(args: StressArgs) -> Result<ExitCode> {
    if let Some(b) = args.time_budget {
        if !(b > 0.0 && b <= MAX_TIME_BUDGET) {
            return Err(Error::Input(format!(
                "--time-budget: expected a positive number of seconds, at most {MAX_TIME_BUDGET}, found {b:e}"
            )));
        }
    }
    if args.cases > MAX_STRESS_CASES {
        return Err(Error::Input(format!("--cases: expected at most {MAX_STRESS_CASES}, found {}", args.cases)));
    }
    let config = stress::StressConfig {
        seed: args.seed,
        cases: args.cases,
        time_budget: args.time_budget.map(std::time::Duration::from_secs_f64),
        engine: !args.no_engine,
        targeted: !args.random_only,
        stability_map: !args.random_only,
        ..stress::StressConfig::default()
    };
    let spinner = indicatif::ProgressBar::new_spinner().with_message(format!("stress: {} random scenes", args.cases));
    spinner.enable_steady_tick(std::time::Duration::from_millis(200));
    let report = stress::run(&config);
    spinner.finish_and_clear();
    print!("{}", report.text());
    let written = report
        .write(&args.out)
        .map_err(|e| Error::Write { path: args.out.clone(), cause: std::io::Error::other(e) })?;
    for p in &written {
        println!("wrote {}", p.display());
    }
    Ok(if report.passed() { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

/// Most worker threads `sweep` starts: far more than any machine's cores, far fewer than a thread bomb.
const MAX_THREADS: usize = 1024;

/// Most random scenes of one `stress` run.
const MAX_STRESS_CASES: usize = 1_000_000;

/// Longest `stress --time-budget` (s): a week; longer would overflow nothing but helps no one.
const MAX_TIME_BUDGET: f64 = 7.0 * 86400.0;
