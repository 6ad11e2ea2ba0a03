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
        None => run(RunArgs {
            out: PathBuf::from("reports"),
            tolerances: PathBuf::from("reference/tolerances.toml"),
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

fn display(p: &Path) -> String {
    p.display().to_string()
}
