//! `xcheck`: the command line. Parses arguments, calls the library, maps errors to exit codes
//! (0 success, 1 a check failed, 2 bad input).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};

use impact_xcheck::gate::{self, render, Gate, GateFileError, Status};
use impact_xcheck::output::console;
use impact_xcheck::output::summary::Summary;
use impact_xcheck::output::{scene_dir, table, write_atomic};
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
        Some(Command::Check(args)) => check(args),
        Some(Command::Diff(args)) => diff(args),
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
            agreement: PathBuf::from("reference/agreement.toml"),
            deviations: PathBuf::from("reference/deviations.toml"),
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
                || e.downcast_ref::<GateFileError>().is_some()
                || e.downcast_ref::<gate::diff::DiffError>().is_some()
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
    // Validate every scene, flag and gate file before writing anything.
    let scenes = load_all(&files)?;
    let options = RunOptions { analytic_only: args.analytic_only, all_laws: true, ..RunOptions::default() };
    let gate = if args.agreement.is_file() && !args.analytic_only {
        Some(Gate::load(&args.agreement, &args.deviations)?)
    } else {
        None
    };
    let log_for = |scene: &Scene| impact_xcheck::record::LogOptions {
        rate_hz: args.log_rate.or(scene.log_rate_hz).unwrap_or(impact_xcheck::record::DEFAULT_RATE_HZ),
        channels: args.log_channels,
        compression: args.log_compression,
    };
    if !args.no_log {
        for scene in &scenes {
            log_for(scene).validate().map_err(|e| InputError(format!("--log-rate: {e}")))?;
        }
    }
    let name_width = scenes.iter().map(|s| s.name.chars().count()).max().unwrap_or(0).min(32);
    let bar = indicatif::ProgressBar::new(scenes.len() as u64)
        .with_style(indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} scenes").expect("valid template"));
    // Scenes are independent: run and write them on every core, then report them in the suite's order.
    use rayon::prelude::*;
    let done: Vec<SceneDone> = scenes
        .par_iter()
        .with_max_len(1) // one scene per task: a long scene does not hold back the short ones queued behind it
        .map(|scene| -> Result<SceneDone> {
            let result = run_scene(scene, &options);
            let verdicts = match (&gate, &result.comparison) {
                (Some(g), Some(c)) => Some(g.evaluate(&scene.name, c)),
                _ => None,
            };
            let dir = scene_dir(&args.out, &scene.name).map_err(|e| InputError(e.to_string()))?;
            let orphans = impact_xcheck::output::remove_orphans(&dir);
            let mut written = Vec::new();
            let summary_path = dir.join("summary.json");
            let summary = Summary::from_run(&result).with_verdicts(verdicts.as_deref());
            write_atomic(&summary_path, summary.to_json().as_bytes())
                .with_context(|| format!("writing {}", summary_path.display()))?;
            written.push(summary_path);
            if !args.no_log {
                let path = dir.join("run.mcap");
                impact_xcheck::record::write_run(&result, &path, &log_for(scene))?;
                written.push(path);
            }
            let mut row = None;
            if !args.no_report {
                let findings = gate.as_ref().map(|g| &g.deviations);
                let files = report::write_scene(&result, &dir, verdicts.as_deref(), findings)?;
                written.push(files.last().expect("the page").clone());
                row = Some(report::index_row(&result, verdicts.as_deref()));
            }
            let mut text = console::scene_line(&result, verdicts.as_deref(), name_width) + "\n";
            if let Some(line) = console::contact_line(&result) {
                text += &(line + "\n");
            }
            if args.verbose {
                text += &table::impact_table(&result.analytic.impacts);
                text += &table::side_by_side(&result);
            }
            bar.inc(1);
            Ok(SceneDone { text, status: verdicts.as_deref().map(gate::verdict::worst), row, written, orphans, dir })
        })
        .collect::<Result<Vec<_>>>()?;
    bar.finish_and_clear();
    let mut written = Vec::new();
    let mut rows = Vec::new();
    for d in &done {
        if d.orphans > 0 {
            eprintln!("note: removed {} temporary files of an interrupted run in {}", d.orphans, d.dir.display());
        }
        if !args.quiet {
            print!("{}", d.text);
        }
        written.extend(d.written.iter().cloned());
        rows.extend(d.row.clone());
    }
    let statuses: Vec<Status> = done.iter().filter_map(|d| d.status).collect();
    impact_xcheck::output::remove_orphans(&args.out);
    let index = if args.no_report {
        None
    } else {
        let p = report::write_index(&args.out, &rows, gate.as_ref())?;
        written.push(p.clone());
        Some(p)
    };
    if args.verbose {
        println!("\nwrote:");
        for p in &written {
            println!("  {}", display(p));
        }
    }
    println!("\n{}", console::suite_line(&statuses, statuses.len(), scenes.len()));
    match index {
        Some(p) => println!(
            "report: {} (summary.json{} and a page per scene under {}/<scene>/)",
            display(&p),
            if args.no_log { "" } else { ", run.mcap" },
            display(&args.out)
        ),
        None => println!("results: {}/<scene>/summary.json", display(&args.out)),
    }
    Ok(ExitCode::SUCCESS)
}

/// What one scene of `run` produced, to be reported in the suite's order.
struct SceneDone {
    /// Its lines for the terminal.
    text: String,
    status: Option<Status>,
    row: Option<report::html::IndexRow>,
    written: Vec<PathBuf>,
    /// Temporary files of an interrupted run removed from its folder.
    orphans: usize,
    dir: PathBuf,
}

fn check(args: CheckArgs) -> Result<ExitCode> {
    let mut gate = Gate::load(&args.gate.agreement, &args.gate.deviations)?;
    if !(args.band_margin >= 0.0 && args.band_margin < 1.0) {
        return Err(
            InputError(format!("--band-margin: expected a number in [0, 1), found {}", args.band_margin)).into()
        );
    }
    let files = scene_files(&args.scenes)?;
    let scenes = load_all(&files)?;
    let unrun_bounds = gate.agreement.scenes.keys().filter(|n| !scenes.iter().any(|s| &s.name == *n)).count();
    if unrun_bounds > 0 && args.scenes.is_empty() {
        eprintln!(
            "note: {} has bounds for {unrun_bounds} scenes that are not in the suite",
            args.gate.agreement.display()
        );
    }
    // Records of scenes that are not run: on the whole default suite they are stale (the scene is gone).
    let mut unrun: Vec<&str> = gate
        .deviations
        .records
        .keys()
        .map(|(s, _)| s.as_str())
        .filter(|name| !scenes.iter().any(|s| s.name == *name))
        .collect();
    unrun.dedup();
    let stale = if args.scenes.is_empty() { unrun.len() } else { 0 };
    // On a subset of the suite the other scenes' records are simply not judged.
    for name in unrun.iter().filter(|_| args.scenes.is_empty()) {
        println!(
            "STALE {}: recorded in {} but not a scene of the suite: remove its records",
            console::printable(name),
            args.gate.deviations.display()
        );
    }
    let mut options = RunOptions::default();
    options.engine.override_restitution = args.override_engine_restitution;
    options.engine.override_mu = args.override_engine_mu;
    let bar = indicatif::ProgressBar::new(scenes.len() as u64);
    let mut comparisons = Vec::new();
    for scene in &scenes {
        bar.set_message(console::printable(&scene.name));
        let result = run_scene(scene, &options);
        comparisons.push(result);
        bar.inc(1);
    }
    bar.finish_and_clear();
    let judge = |gate: &Gate| -> Vec<Vec<gate::Verdict>> {
        comparisons
            .iter()
            .map(|r| gate.evaluate(&r.scene.name, r.comparison.as_ref().expect("check runs the engine side")))
            .collect()
    };
    let mut per_scene = judge(&gate);
    let mut written = Vec::new();
    if args.accept {
        let path = &args.gate.deviations;
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
            Err(e) => return Err(InputError(format!("{}: cannot read: {e}", path.display())).into()),
        };
        let all: Vec<gate::Verdict> = per_scene.iter().flatten().cloned().collect();
        let (new_text, accepted) = gate::accept::accept(&text, path, &all, args.band_margin)?;
        // The new file must load before it replaces the old one.
        let deviations = gate::Deviations::parse(&new_text, path)?;
        write_atomic(path, new_text.as_bytes()).with_context(|| format!("writing {}", path.display()))?;
        let list = |v: &[(String, gate::Metric)]| {
            v.iter().map(|(s, m)| format!("{}/{m}", console::printable(s))).collect::<Vec<_>>().join(", ")
        };
        println!(
            "accepted {} scenes into {}: {} records updated, {} added, {} removed, {} unchanged",
            scenes.len(),
            display(path),
            accepted.updated.len(),
            accepted.added.len(),
            accepted.removed.len(),
            accepted.unchanged
        );
        for (what, v) in [("updated", &accepted.updated), ("added", &accepted.added), ("removed", &accepted.removed)] {
            if !v.is_empty() {
                println!("  {what}: {}", list(v));
            }
        }
        gate.deviations = deviations;
        per_scene = judge(&gate);
        written.push(path.clone());
    }
    let name_width = scenes.iter().map(|s| s.name.chars().count()).max().unwrap_or(0).min(32);
    for (r, vs) in comparisons.iter().zip(&per_scene) {
        println!("{}", console::scene_line(r, Some(vs), name_width));
        if args.verbose {
            for v in vs {
                println!(
                    "    {:<16} {:<20} {:>22}  agreement {:>18}  band {}",
                    v.status.name(),
                    v.metric,
                    v.unit.format(v.measured.value),
                    v.unit.format(v.agreement),
                    v.band.map_or("-".into(), |[lo, hi]| v.unit.format_range(lo, hi))
                );
            }
        }
    }
    let verdicts: Vec<gate::Verdict> = per_scene.iter().flatten().cloned().collect();
    let failures = render::failures(&verdicts, &gate);
    if !failures.is_empty() {
        println!();
        print!("{failures}");
    }
    if let Some(p) = &args.junit {
        write_atomic(p, render::junit(&verdicts, &gate).as_bytes())
            .with_context(|| format!("writing {}", p.display()))?;
        written.push(p.clone());
    }
    if let Some(p) = &args.markdown {
        write_atomic(p, render::markdown(&verdicts, &gate).as_bytes())
            .with_context(|| format!("writing {}", p.display()))?;
        written.push(p.clone());
    }
    let statuses: Vec<Status> = per_scene.iter().map(|vs| gate::verdict::worst(vs)).collect();
    let failed = verdicts.iter().filter(|v| v.status.fails()).count() + gate.undocumented().len() + stale;
    println!(
        "\ngate: {}; {} metrics: {}. {}",
        console::suite_line(&statuses, statuses.len(), scenes.len()),
        verdicts.len(),
        render::counts(verdicts.iter().map(|v| v.status)),
        if failed == 0 {
            "No regression: every metric agrees with exact mechanics or is a known deviation.".to_string()
        } else {
            format!("FAILED: {failed} to act on (above).")
        }
    );
    for p in &written {
        println!("wrote {}", display(p));
    }
    Ok(if failed == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

fn diff(args: DiffArgs) -> Result<ExitCode> {
    use impact_xcheck::gate::diff::{diff, ResultSet};
    let before = ResultSet::load(&args.before)?;
    let after = ResultSet::load(&args.after)?;
    let d = diff(&before, &after);
    print!("{}", d.text());
    if let Some(p) = &args.markdown {
        write_atomic(p, d.markdown().as_bytes()).with_context(|| format!("writing {}", p.display()))?;
        println!("wrote {}", display(p));
    }
    if let Some(p) = &args.html {
        write_atomic(p, d.html().as_bytes()).with_context(|| format!("writing {}", p.display()))?;
        println!("wrote {}", display(p));
    }
    Ok(ExitCode::SUCCESS)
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
            g.validate_for(scene.duration).map_err(|e| InputError(format!("{}: {e}", p.display())))?;
            g
        }
        None => impact_xcheck::sweep::Grid::default(),
    };
    if let Some(n) = args.threads {
        if n == 0 || n > MAX_THREADS {
            return Err(InputError(format!("--threads: expected 1 to {MAX_THREADS}, found {n}")).into());
        }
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
        .map(|p| impact_xcheck::sweep::read_csv(p).map(|rows| (p.clone(), rows)))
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
        if !(b > 0.0 && b <= MAX_TIME_BUDGET) {
            return Err(InputError(format!(
                "--time-budget: expected a positive number of seconds, at most {MAX_TIME_BUDGET}, found {b:e}"
            ))
            .into());
        }
    }
    if args.cases > MAX_STRESS_CASES {
        return Err(InputError(format!("--cases: expected at most {MAX_STRESS_CASES}, found {}", args.cases)).into());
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

/// Most worker threads `sweep` starts: far more than any machine's cores, far fewer than a thread bomb.
const MAX_THREADS: usize = 1024;

/// Most random scenes of one `stress` run.
const MAX_STRESS_CASES: usize = 1_000_000;

/// Longest `stress --time-budget` (s): a week; longer would overflow nothing but helps no one.
const MAX_TIME_BUDGET: f64 = 7.0 * 86400.0;

fn display(p: &Path) -> String {
    p.display().to_string()
}
