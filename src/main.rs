//! `xcheck`: the command line. Parses flags into the library's settings ([`impact_xcheck::suite`]), shows
//! progress, prints the outcome ([`impact_xcheck::present::terminal`]) and maps the one error type to the exit
//! code (0 success, 1 a check failed, 2 bad input, 3 an output could not be written;
//! [`impact_xcheck::Error::exit_code`]).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use impact_xcheck::engine::EngineOverrides;
use impact_xcheck::model::EngineId;
use impact_xcheck::present::printable;
use impact_xcheck::suite::{self, GateFiles};
use impact_xcheck::{gate, record, sweep, Error, Scene};

/// Cross-checks rigid-body engines (rapier2d, Box2D v3) against exact event-based impact mechanics.
///
/// With no command, runs the whole reference suite (in an impact-xcheck checkout every scene under
/// reference/scenes/, anywhere else the suite built into xcheck) and writes the reports to reports/.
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
    /// Run scenes on every side and judge every metric: agrees, known deviation, improved, new deviation or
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
    /// Random and targeted stress scenes through every side, checking the exact model's invariants; exit 1 on a
    /// violation (each written as a scene file that reproduces it).
    Stress(StressArgs),
    /// Check scene files without running them: syntax, fields, ranges and limits; one line per file, every error
    /// with file:line:col. Exit 0 when every file is valid, 2 otherwise.
    Validate(ValidateArgs),
    /// Write a commented starting scene NAME.toml (or a copy of an existing scene under a new name) that
    /// validates and runs; never overwrites.
    New(NewArgs),
    /// Run the reference suite built into xcheck (its scenes, agreement bounds and deviation records) in any
    /// folder: both sides, summaries, MCAP logs and reports, as `cargo run --release` does in a checkout.
    Reference(ReferenceArgs),
    /// Print the agreement bounds built into xcheck (one bound per metric, each with its reason): the start of a
    /// file of your own for `--agreement FILE`.
    Agreement,
    /// Write a folder a team can commit: scenes/ with a starting scene, deviations.toml (no records yet), a
    /// sweep grid and a GitHub Actions workflow that judges the scenes and sweeps one over a job matrix. Never
    /// overwrites.
    Init(InitArgs),
    /// Print the scene file's JSON Schema (reference/scene.schema.json), for editors and other tools.
    Schema(SchemaArgs),
}

#[derive(Args)]
struct ValidateArgs {
    /// Scene files or folders of them (default: reference/scenes).
    paths: Vec<PathBuf>,
    /// `text` (one line per file) or `json` (an array of {file, ok, errors}) for tools.
    #[arg(long, default_value = "text")]
    format: suite::ValidateFormat,
}

#[derive(Args)]
struct NewArgs {
    /// The scene's name (its file is NAME.toml, and its output folder NAME).
    name: String,
    /// Copy this scene instead of the starting one (its name replaced).
    #[arg(long)]
    from: Option<PathBuf>,
    /// The folder to write NAME.toml into.
    #[arg(long, default_value = ".")]
    dir: PathBuf,
}

#[derive(Args)]
struct SchemaArgs {
    /// Write the schema to this file instead of standard output: a new file, or an earlier output of this
    /// command (anything else, a link, a device or a FIFO is refused).
    #[arg(long, short)]
    out: Option<PathBuf>,
    /// Print the table of every field (docs/scene-format.md, "Every field") instead of the schema.
    #[arg(long)]
    fields: bool,
}

/// The gate's files.
#[derive(Args, Clone)]
struct GateArgs {
    /// What agreement with exact mechanics means: a bound per metric, each with its reason (default: xcheck's own,
    /// `xcheck agreement` prints them; in an impact-xcheck checkout, its reference/agreement.toml).
    #[arg(long)]
    agreement: Option<PathBuf>,
    /// Your known deviations: measured value, band, finding (default: the reference suite's records, which apply
    /// to the reference scenes only; `check --accept --deviations FILE` creates a file of your own).
    #[arg(long)]
    deviations: Option<PathBuf>,
}

impl From<GateArgs> for GateFiles {
    fn from(g: GateArgs) -> Self {
        GateFiles { agreement: g.agreement, deviations: g.deviations, ..GateFiles::default() }
    }
}

/// Which engines run.
#[derive(Args)]
struct EngineArgs {
    /// The engines to run, comma-separated (default: every engine built in).
    #[arg(long, value_delimiter = ',')]
    engines: Option<Vec<EngineId>>,
}

impl EngineArgs {
    fn engines(self) -> Vec<EngineId> {
        self.engines.unwrap_or_else(|| impact_xcheck::engine::built().to_vec())
    }
}

#[derive(Parser)]
struct RunArgs {
    /// Scene files (TOML) or folders of them. Default: reference/scenes/.
    scenes: Vec<PathBuf>,
    /// Output folder; each scene writes into DIR/<scene name>/.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    #[command(flatten)]
    engines: EngineArgs,
    /// Skip every engine (the exact side only).
    #[arg(long, conflicts_with = "engines")]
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
    #[command(flatten)]
    gate: GateArgs,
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
    #[arg(long, value_enum, default_value = "zstd")]
    log_compression: record::Compression,
}

#[derive(Args)]
struct ReferenceArgs {
    /// Output folder; each scene writes into DIR/<scene name>/, the suite's page is DIR/index.html.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    #[command(flatten)]
    engines: EngineArgs,
    /// Print only the summary line and the index path.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Args)]
struct InitArgs {
    /// The folder to fill (created if missing).
    #[arg(default_value = ".")]
    dir: PathBuf,
}

#[derive(Args)]
struct CheckArgs {
    /// Scene files (TOML) or folders of them. Default: reference/scenes/.
    scenes: Vec<PathBuf>,
    #[command(flatten)]
    engines: EngineArgs,
    #[command(flatten)]
    gate: GateArgs,
    /// Re-measure the scenes given and rewrite their records in the deviations file: new values and bands,
    /// records removed where the metric now agrees, records added (with an empty finding to write) for new
    /// deviations. Comments and findings are kept.
    #[arg(long)]
    accept: bool,
    /// Relative half-width of the bands --accept writes.
    #[arg(long, default_value_t = gate::BAND_MARGIN)]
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
    /// Compare this engine of BEFORE with --after-engine of AFTER (two engines of one run: give one folder
    /// twice). Default: each engine with itself.
    #[arg(long, requires = "after_engine")]
    before_engine: Option<EngineId>,
    /// The engine of AFTER that --before-engine is compared with.
    #[arg(long, requires = "before_engine")]
    after_engine: Option<EngineId>,
}

#[derive(Args)]
struct SweepArgs {
    /// The scene file.
    scene: PathBuf,
    /// Grid file (TOML: engines; [engine] dt, polygon_vertices; [engine.rapier2d] solver_iterations, precision,
    /// ccd; [engine.box2d] substeps, contact_hertz; [analytic] closed_form, rk4_step; repeats). Default: the
    /// built-in grid (docs/performance.md).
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
    /// The engines to sweep, comma-separated (default: the grid's `engines`, every engine built in).
    #[arg(long, value_delimiter = ',')]
    engines: Option<Vec<EngineId>>,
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
    #[command(flatten)]
    engines: EngineArgs,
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
        Some(Command::Validate(args)) => validate(args),
        Some(Command::New(args)) => new_scene(args),
        Some(Command::Schema(args)) => schema(args),
        Some(Command::Reference(args)) => reference(args),
        Some(Command::Agreement) => {
            print!("{}", impact_xcheck::embedded::agreement());
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Init(args)) => init(args),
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

fn print_written(written: &[PathBuf]) {
    for p in written {
        println!("wrote {}", p.display());
    }
}

fn run(args: RunArgs) -> Result<ExitCode> {
    let gate = args.gate.clone().into();
    run_with(args, gate)
}

/// The reference suite compiled in, wherever xcheck runs (in a checkout too: the copy built from its files).
fn reference(args: ReferenceArgs) -> Result<ExitCode> {
    let mut run_args = RunArgs::parse_from(["xcheck-run"]);
    (run_args.out, run_args.engines, run_args.quiet) = (args.out, args.engines, args.quiet);
    run_with(run_args, GateFiles { suite: suite::ReferenceSuite::Builtin, ..GateFiles::default() })
}

fn init(args: InitArgs) -> Result<ExitCode> {
    let written = suite::init(&suite::InitSettings { dir: args.dir.clone() })?;
    print_written(&written);
    let dir = args.dir.display();
    println!(
        "\nNext, in {dir}: `xcheck check scenes --deviations deviations.toml` judges the scenes; once a deviation \
         is understood, `--accept` records it there (write its finding), and commit the folder: \
         {} runs the same check on every push.",
        suite::WORKFLOW
    );
    Ok(ExitCode::SUCCESS)
}

fn run_with(args: RunArgs, gate: GateFiles) -> Result<ExitCode> {
    let log = (!args.no_log).then_some(suite::LogSettings {
        rate_hz: args.log_rate,
        channels: args.log_channels,
        compression: args.log_compression,
    });
    let plan = suite::RunPlan::new(suite::RunSettings {
        scenes: args.scenes,
        out: args.out,
        engines: if args.analytic_only { Vec::new() } else { args.engines.engines() },
        report: !args.no_report,
        log,
        gate,
        verbose: args.verbose,
    })?;
    let bar = progress(plan.scenes().len(), "{bar:30} {pos}/{len} scenes");
    let outcome = plan.run(&|| bar.inc(1))?;
    bar.finish_and_clear();
    eprint!("{}", outcome.orphan_notes());
    print!("{}", outcome.report(&plan.settings().out, args.quiet, args.verbose, !args.no_log));
    Ok(ExitCode::SUCCESS)
}

fn check(args: CheckArgs) -> Result<ExitCode> {
    let plan = suite::CheckPlan::new(suite::CheckSettings {
        scenes: args.scenes,
        engines: args.engines.engines(),
        gate: args.gate.into(),
        accept: args.accept.then_some(args.band_margin),
        junit: args.junit,
        markdown: args.markdown,
        overrides: EngineOverrides { restitution: args.override_engine_restitution, mu: args.override_engine_mu },
    })?;
    let bar = indicatif::ProgressBar::new(plan.scenes().len() as u64);
    let outcome = plan.run(&|scene: &Scene| {
        bar.set_message(printable(&scene.name));
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    let (notes, text) = outcome.report(args.verbose);
    eprint!("{notes}");
    print!("{text}");
    Ok(if outcome.failed() == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

fn diff(args: DiffArgs) -> Result<ExitCode> {
    let outcome = suite::DiffPlan::new(suite::DiffSettings {
        before: args.before,
        after: args.after,
        markdown: args.markdown,
        html: args.html,
        engines: args.before_engine.zip(args.after_engine),
    })?
    .run()?;
    print!("{}", impact_xcheck::present::diff::text(&outcome.diff));
    print_written(&outcome.written);
    Ok(ExitCode::SUCCESS)
}

fn inspect(args: InspectArgs) -> Result<ExitCode> {
    print!("{}", suite::inspect(&suite::InspectSettings { file: args.file })?);
    Ok(ExitCode::SUCCESS)
}

fn sweep(args: SweepArgs) -> Result<ExitCode> {
    let (time, impulse) = (args.target_time, args.target_impulse);
    let plan = suite::SweepPlan::new(suite::SweepSettings {
        scene: args.scene,
        grid: args.grid,
        shard: args.shard,
        out: args.out,
        target_time: time,
        target_impulse: impulse,
        threads: args.threads,
        first_impacts: args.first_impacts,
        engines: args.engines,
    })?;
    let bar = progress(plan.points(), "{bar:30} {pos}/{len} grid points, {elapsed} (eta {eta})");
    let outcome = plan.run(&|| bar.inc(1))?;
    bar.finish_and_clear();
    print!("{}", outcome.report(time, impulse));
    print_written(&outcome.written);
    Ok(ExitCode::SUCCESS)
}

fn merge(args: MergeArgs) -> Result<ExitCode> {
    let n = args.inputs.len();
    let outcome = suite::merge(&suite::MergeSettings { inputs: args.inputs, out: args.out })?;
    println!("merged {} rows from {n} files", outcome.rows.len());
    print_written(&outcome.written);
    Ok(ExitCode::SUCCESS)
}

fn stress(args: StressArgs) -> Result<ExitCode> {
    let config = suite::StressConfig {
        seed: args.seed,
        cases: args.cases,
        time_budget: args.time_budget,
        engines: args.engines.engines(),
        random_engines: !args.no_engine,
        targeted: !args.random_only,
        stability_map: !args.random_only,
        ..suite::StressConfig::default()
    };
    let plan = suite::StressPlan::new(config, args.out)?;
    let spinner = indicatif::ProgressBar::new_spinner().with_message(format!("stress: {} random scenes", plan.cases()));
    spinner.enable_steady_tick(std::time::Duration::from_millis(200));
    let outcome = plan.run()?;
    spinner.finish_and_clear();
    print!("{}", outcome.report.text());
    print_written(&outcome.written);
    Ok(if outcome.report.passed() { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

fn validate(args: ValidateArgs) -> Result<ExitCode> {
    let outcome = suite::validate(&args.paths)?;
    print!("{}", outcome.render(args.format));
    Ok(if outcome.all_valid() { ExitCode::SUCCESS } else { ExitCode::from(2) })
}

fn new_scene(args: NewArgs) -> Result<ExitCode> {
    let written = suite::new_scene(&suite::NewSettings { name: args.name, from: args.from, dir: args.dir })?;
    print_written(&written);
    Ok(ExitCode::SUCCESS)
}

fn schema(args: SchemaArgs) -> Result<ExitCode> {
    match suite::schema(&suite::SchemaSettings { out: args.out, fields: args.fields })? {
        suite::SchemaOutcome::Printed(text) => print!("{text}"),
        suite::SchemaOutcome::Written(p) => print_written(&[p]),
    }
    Ok(ExitCode::SUCCESS)
}
