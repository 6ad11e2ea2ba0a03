//! `xcheck run`: every scene through both sides, judged, written (summary, MCAP log, report pages), and an
//! index over them.
//!
//! Everything that can be wrong with the input (scene files, flags, gate files, log settings) is found by
//! [`RunPlan::new`], before the first file is written.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::files::{remove_orphans, write_atomic, Outputs, ReproducibleOutputs};
use crate::gate::{self, Gate, Status, Verdict};
use crate::model::EngineId;
use crate::scene::limits::check_name;
use crate::summary::Summary;
use std::fmt::Write as _;

use crate::present::terminal::suite_line;
use crate::present::{printable, tables, terminal};
use crate::record::{self, Channels, Compression, LogOptions};
use crate::report;
use crate::scene::Scene;
use crate::sides::{run_scene, RunOptions, RunResult};
use crate::Error;

/// What `xcheck run` was asked for.
#[derive(Clone, Debug)]
pub struct RunSettings {
    /// Scene files or folders (none: the reference suite).
    pub scenes: Vec<PathBuf>,
    /// Output folder; each scene writes into `out/<scene name>/`.
    pub out: PathBuf,
    /// The engines to run each scene in (none: the exact side only, no comparison and no verdicts).
    pub engines: Vec<EngineId>,
    /// Write the HTML pages and figures.
    pub report: bool,
    /// Write `run.mcap`, with these settings.
    pub log: Option<LogSettings>,
    /// The gate files (no verdicts if the agreement file does not exist).
    pub gate: super::GateFiles,
    /// Each scene's impact tables in its terminal text, as well as its line.
    pub verbose: bool,
}

/// How `run.mcap` is written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogSettings {
    /// Samples per simulated second (`None`: the scene's `[log] rate_hz`, else [`record::DEFAULT_RATE_HZ`]).
    pub rate_hz: Option<f64>,
    /// The channel groups written.
    pub channels: Channels,
    /// Chunk compression.
    pub compression: Compression,
}

/// A validated run: scenes loaded, gate files read, log settings checked.
#[derive(Debug)]
pub struct RunPlan {
    settings: RunSettings,
    scenes: Vec<Scene>,
    /// Each scene's output folder, index for index with `scenes`.
    dirs: Vec<PathBuf>,
    gate: Option<Gate>,
}

/// What one scene produced.
#[derive(Clone, Debug)]
pub struct SceneOutcome {
    /// The scene's output folder.
    pub dir: PathBuf,
    /// Its lines for the terminal (verdict line, contact line, tables when verbose).
    pub text: String,
    /// Its worst verdict, when judged.
    pub status: Option<Status>,
    /// Files written, in order.
    pub written: Vec<PathBuf>,

    /// Temporary files of an interrupted run removed from its folder.
    pub orphans: usize,
}

/// What the whole run produced.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// Per scene, in the order given.
    pub scenes: Vec<SceneOutcome>,
    /// The suite's index page, when reports are written.
    pub index: Option<PathBuf>,
}

impl RunPlan {
    /// Loads and checks everything the run needs; writes nothing.
    pub fn new(settings: RunSettings) -> Result<RunPlan, Error> {
        super::check_engines(&settings.engines)?;
        let scenes = super::load_scenes(&settings.scenes, settings.gate.suite)?;
        // The agreement bounds are the tool's own (compiled in): every run with an engine is judged.
        let gate = if settings.engines.is_empty() {
            None
        } else {
            let gate = settings.gate.load()?;
            settings.gate.check_overrides(&gate, &scenes)?;
            Some(gate)
        };
        let dirs: Vec<std::path::PathBuf> = scenes
            .iter()
            .map(|s| scene_dir(&settings.out, &s.name).map_err(|e| Error::Input(e.to_string())))
            .collect::<Result<_, _>>()?;
        for path in dirs.iter().cloned().chain(index_files(&settings.out)) {
            crate::files::check_confined(&settings.out, &path).map_err(Error::Input)?;
        }
        let gate_inputs = settings.gate.inputs();
        let inputs: Vec<&Path> =
            scenes.iter().map(|s| s.source.as_path()).chain(gate_inputs.iter().map(PathBuf::as_path)).collect();
        super::check_outputs("--out", &settings.out, &outputs(&settings, &dirs), &inputs)?;
        let plan = RunPlan { settings, scenes, dirs, gate };
        for scene in &plan.scenes {
            if let Some(log) = plan.log_options(scene) {
                log.validate().map_err(|e| Error::Input(format!("--log-rate: {e}")))?;
                // The scene's own rate is bounded at validation; the flag's is bounded here, per scene.
                let samples = log.rate_hz * scene.duration;
                if samples > crate::scene::limits::MAX_LOG_SAMPLES {
                    return Err(Error::Input(format!(
                        "--log-rate: {} Hz over the {} s of scene '{}' would log {} samples per side; \
                         at most {:e}",
                        log.rate_hz,
                        scene.duration,
                        printable(&scene.name),
                        crate::present::num(samples),
                        // A limit, a power of ten: written as one (1e8).
                        crate::scene::limits::MAX_LOG_SAMPLES
                    )));
                }
            }
        }
        Ok(plan)
    }

    /// The scenes, in the order given.
    pub fn scenes(&self) -> &[Scene] {
        &self.scenes
    }

    /// The settings the plan was made from.
    pub fn settings(&self) -> &RunSettings {
        &self.settings
    }

    fn log_options(&self, scene: &Scene) -> Option<LogOptions> {
        self.settings.log.map(|log| LogOptions {
            rate_hz: log.rate_hz.or(scene.log_rate_hz).unwrap_or(record::DEFAULT_RATE_HZ),
            channels: log.channels,
            compression: log.compression,
        })
    }

    /// Runs and writes every scene (in parallel, one scene per task), then the index. `done` is called after
    /// each scene (a progress bar).
    pub fn run(&self, done: &(dyn Fn() + Sync)) -> Result<RunOutcome, Error> {
        let out = &self.settings.out;
        // Regenerated by running again: renamed into place without an fsync each (0.3 s of the suite's wall time).
        let _unsynced = ReproducibleOutputs::begin();
        let name_width = self.scenes.iter().map(|s| s.name.chars().count()).max().unwrap_or(0).min(32);
        let outcomes: Vec<(SceneOutcome, Option<report::IndexRow>)> = self
            .scenes
            .par_iter()
            .zip(&self.dirs)
            .with_max_len(1) // one scene per task: a long scene does not hold back the short ones queued behind it
            .map(|(scene, dir)| {
                let r = self.run_one(scene, dir, name_width);
                done();
                r
            })
            .collect::<Result<_, Error>>()?;
        remove_orphans(out);
        let rows: Vec<report::IndexRow> = outcomes.iter().filter_map(|(_, row)| row.clone()).collect();
        let index =
            if self.settings.report { Some(report::write_index(out, &rows, self.gate.as_ref())?) } else { None };
        Ok(RunOutcome { scenes: outcomes.into_iter().map(|(o, _)| o).collect(), index })
    }

    /// One scene: run both sides, judge, write summary, log and page.
    fn run_one(
        &self,
        scene: &Scene,
        dir: &Path,
        name_width: usize,
    ) -> Result<(SceneOutcome, Option<report::IndexRow>), Error> {
        let options = RunOptions { engines: self.settings.engines.clone(), all_laws: true, ..RunOptions::default() };
        let result = run_scene(scene, &options);
        let verdicts = self.gate.as_ref().map(|g| g.judge(&result));
        let orphans = remove_orphans(dir);
        let written = self.write_scene(&result, verdicts.as_deref(), dir)?;
        let row = self.settings.report.then(|| report::index_row(&result, verdicts.as_deref()));
        let mut text = scene_text(&result, verdicts.as_deref(), name_width, self.settings.verbose);
        if let Some(g) = &self.gate {
            text += &terminal::impostor_note(g, scene);
        }
        let status = verdicts.as_deref().map(gate::verdict::worst);
        Ok((SceneOutcome { dir: dir.to_path_buf(), text, status, written, orphans }, row))
    }

    fn write_scene(&self, result: &RunResult, verdicts: Option<&[Verdict]>, dir: &Path) -> Result<Vec<PathBuf>, Error> {
        let mut written = Vec::new();
        let summary_path = dir.join("summary.json");
        let summary = Summary::new(result, verdicts);
        write_atomic(&summary_path, summary.to_json().as_bytes()).map_err(Error::write(&summary_path))?;
        written.push(summary_path);
        if let Some(log) = self.log_options(&result.scene) {
            let path = dir.join("run.mcap");
            record::write_run(result, &path, &log)?;
            written.push(path);
        }
        if self.settings.report {
            let findings = self.gate.as_ref().map(|g| &g.deviations);
            let files = report::write_scene(result, dir, verdicts, findings)?;
            written.push(files.last().expect("the page").clone());
        }
        Ok(written)
    }
}

/// Every file a run writes: each scene's summary, log, page and figures (named as the run goes: by extension),
/// and the suite's index with its figure.
fn outputs(settings: &RunSettings, dirs: &[PathBuf]) -> Outputs {
    let mut outputs = Outputs::default();
    for dir in dirs {
        outputs.file(dir.join("summary.json"));
        if settings.log.is_some() {
            outputs.file(dir.join("run.mcap"));
        }
        if settings.report {
            outputs.file(dir.join("index.html")).folder(dir.clone(), super::FIGURE_FILES);
        }
    }
    if settings.report {
        for path in index_files(&settings.out) {
            outputs.file(path);
        }
    }
    outputs
}

/// The suite index's files in `out`: the page and its findings figure.
fn index_files(out: &Path) -> [PathBuf; 4] {
    let figure = |ext: &str| out.join(format!("{}.{ext}", crate::report::findings::NAME));
    [out.join("index.html"), figure("svg"), figure("png"), figure("json")]
}

/// A scene's lines for the terminal.
fn scene_text(result: &RunResult, verdicts: Option<&[Verdict]>, name_width: usize, verbose: bool) -> String {
    let mut text = terminal::scene_line(result, verdicts, name_width) + "\n";
    text += &terminal::scene_notes(&result.scene);
    if let Some(line) = terminal::contact_line(result) {
        text += &(line + "\n");
    }
    if verbose {
        text += &tables::impact_table(&result.analytic.impacts);
        text += &tables::side_by_side(result);
    }
    text
}

impl RunOutcome {
    /// Temporary files of an interrupted run that the run removed, one note per folder (for standard error).
    pub fn orphan_notes(&self) -> String {
        let o = self;
        let mut s = String::new();
        for scene in o.scenes.iter().filter(|s| s.orphans > 0) {
            let _ = writeln!(
                s,
                "note: removed {} temporary files of an interrupted run in {}",
                scene.orphans,
                scene.dir.display()
            );
        }
        s
    }

    /// What `xcheck run` prints: each scene's lines (unless `quiet`), every path written (with `verbose`), the suite
    /// line and where the results are.
    pub fn report(&self, out: &std::path::Path, quiet: bool, verbose: bool, log: bool) -> String {
        let o = self;
        let mut s = String::new();
        let mut written = Vec::new();
        for scene in &o.scenes {
            if !quiet {
                s.push_str(&scene.text);
            }
            written.extend(scene.written.iter());
        }
        written.extend(o.index.iter());
        if verbose {
            s.push_str("\nwrote:\n");
            for p in &written {
                let _ = writeln!(s, "  {}", p.display());
            }
        }
        let statuses: Vec<Status> = o.scenes.iter().filter_map(|s| s.status).collect();
        let _ = writeln!(s, "\n{}", suite_line(&statuses, statuses.len(), o.scenes.len()));
        let _ = match &o.index {
            Some(p) => writeln!(
                s,
                "report: {} (summary.json{} and a page per scene under {}/<scene>/)",
                p.display(),
                if log { ", run.mcap" } else { "" },
                out.display()
            ),
            None => writeln!(s, "results: {}/<scene>/summary.json", out.display()),
        };
        s
    }
}

/// The output folder of scene `name` under `out`. Scene names are checked at validation
/// ([`check_name`]); this is the one place an output path is built from one, and it
/// refuses anything that is not a single plain path component, so no output can land outside `out`.
pub fn scene_dir(out: &Path, name: &str) -> std::io::Result<std::path::PathBuf> {
    let mut parts = Path::new(name).components();
    match (parts.next(), parts.next()) {
        (Some(std::path::Component::Normal(n)), None) if n == name && check_name(name).is_ok() => Ok(out.join(name)),
        _ => Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("scene name {name:?} is not a single plain path component"),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_folders_stay_inside_the_output_folder() {
        let out = Path::new("reports");
        assert_eq!(scene_dir(out, "disk").unwrap(), out.join("disk"));
        for bad in ["..", ".", "a/b", "/abs", "", "index.html", "a/../.."] {
            assert!(scene_dir(out, bad).is_err(), "{bad:?}");
        }
    }
}
