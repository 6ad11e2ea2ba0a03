//! `xcheck check`: every scene through every engine, each metric judged against the gate files; optionally the
//! deviation records re-measured (`--accept`) and the verdicts written as JUnit XML and Markdown.
//!
//! [`CheckPlan::run`] judges and writes the files asked for; what the terminal shows is made from its
//! [`CheckOutcome`] by [`crate::present::terminal::check_report`].

use std::fmt::Write as _;
use std::path::PathBuf;

use rayon::prelude::*;

use crate::files::write_atomic;
use crate::gate::{self, accept::Accepted, Gate, Status, Verdict};
use crate::model::EngineId;
use crate::present::terminal::{accepted_text, failures, reference_notes, scene_line, suite_line, verdict_row};
use crate::present::{junit, markdown, printable, words};
use crate::scene::Scene;
use crate::sides::{run_scene, RunOptions, RunResult};
use crate::Error;

/// What `xcheck check` was asked for.
#[derive(Clone, Debug)]
pub struct CheckSettings {
    /// Scene files or folders (none: the reference suite; then records of scenes not in it are stale).
    pub scenes: Vec<PathBuf>,
    /// The engines judged (their records only are accepted, and can be stale).
    pub engines: Vec<EngineId>,
    /// The agreement and deviations files.
    pub gate: super::GateFiles,
    /// Re-measure and rewrite the records of the scenes run, with bands of this relative half-width.
    pub accept: Option<f64>,
    /// Also write the verdicts as JUnit XML here.
    pub junit: Option<PathBuf>,
    /// Also write the verdicts as a Markdown table here.
    pub markdown: Option<PathBuf>,
    /// Test-only: the engine's restitution and friction coefficient instead of the scene's.
    pub overrides: crate::engine::EngineOverrides,
}

/// A validated check: gate files read, scenes loaded, flags checked.
#[derive(Debug)]
pub struct CheckPlan {
    settings: CheckSettings,
    gate: Gate,
    scenes: Vec<Scene>,
}

/// One scene's run and verdicts.
#[derive(Debug)]
pub struct SceneVerdicts {
    /// Both sides of the scene.
    pub result: RunResult,
    /// Every metric judged, in metric order.
    pub verdicts: Vec<Verdict>,
}

/// What a check found.
#[derive(Debug)]
pub struct CheckOutcome {
    /// The gate files as judged with (after `--accept`, the new records).
    pub gate: Gate,
    /// Per scene, in the order given.
    pub scenes: Vec<SceneVerdicts>,
    /// Scenes of the gate files' bounds that were not run (reported when the whole suite ran).
    pub unrun_bounds: usize,
    /// Scenes with records that are not in the suite (only when the whole suite ran): stale records.
    pub stale: Vec<String>,
    /// What `--accept` changed, when asked.
    pub accepted: Option<Accepted>,
    /// Files written, in order.
    pub written: Vec<PathBuf>,
}

impl CheckOutcome {
    /// What `xcheck check` prints: notes for standard error (bounds of scenes not in the suite), and for standard
    /// output the stale records, what `--accept` changed, one line per scene (and each metric with `verbose`), the
    /// failures with what to do, the gate line and the files written.
    pub fn report(&self, verbose: bool) -> (String, String) {
        let o = self;
        let (mut notes, mut text) = (String::new(), String::new());
        let files = &o.gate;
        if o.unrun_bounds > 0 {
            let _ = writeln!(
                notes,
                "note: {} has bounds for {} scenes that are not in the suite",
                files.agreement.file.display(),
                o.unrun_bounds
            );
        }
        for name in &o.stale {
            let _ = writeln!(
                text,
                "STALE {}: recorded in {} but not a scene of the suite: remove its records",
                printable(name),
                files.deviations.file.display()
            );
        }
        if let Some(a) = &o.accepted {
            text += &accepted_text(a, o.scenes.len(), &files.deviations.file);
        }
        let name_width = o.scenes.iter().map(|s| s.result.scene.name.chars().count()).max().unwrap_or(0).min(32);
        for s in &o.scenes {
            let _ = writeln!(text, "{}", scene_line(&s.result, Some(&s.verdicts), name_width));
            text += &crate::present::terminal::scene_notes(&s.result.scene);
            if verbose {
                for v in &s.verdicts {
                    let _ = writeln!(text, "{}", verdict_row(v));
                }
            }
        }
        let verdicts: Vec<Verdict> = o.verdicts().cloned().collect();
        let results: Vec<&RunResult> = o.scenes.iter().map(|s| &s.result).collect();
        text += &reference_notes(&o.gate, &results, &verdicts);
        let failures = failures(&verdicts, &o.gate);
        if !failures.is_empty() {
            let _ = write!(text, "\n{failures}");
        }
        if verdicts.is_empty() {
            let _ = write!(text, "\nNOTHING JUDGED: no scene was compared in any engine, so nothing can pass\n");
        }
        let statuses: Vec<Status> = o.scenes.iter().map(|s| crate::gate::verdict::worst(&s.verdicts)).collect();
        let failed = o.failed();
        let _ = writeln!(
            text,
            "\ngate: {}; {} metrics: {}. {}",
            suite_line(&statuses, statuses.len(), o.scenes.len()),
            verdicts.len(),
            words::counts(verdicts.iter().map(|v| v.status)),
            if failed == 0 {
                "No regression: every metric agrees with exact mechanics or is a known deviation.".to_string()
            } else {
                format!("FAILED: {failed} to act on (above).")
            }
        );
        for p in &o.written {
            let _ = writeln!(text, "wrote {}", p.display());
        }
        (notes, text)
    }

    /// Every verdict, scene by scene.
    pub fn verdicts(&self) -> impl Iterator<Item = &Verdict> {
        self.scenes.iter().flat_map(|s| s.verdicts.iter())
    }

    /// Metrics and records to act on: failing verdicts, records without a finding, stale records. The check
    /// fails (exit 1) when this is not zero.
    pub fn failed(&self) -> usize {
        // Nothing judged is not a pass (every scene yields a verdict per engine asked for, so this needs no scene
        // or no engine; both are refused before a run, this stays as the last guard).
        let nothing = usize::from(self.verdicts().next().is_none());
        self.verdicts().filter(|v| v.status.fails()).count()
            + self.gate.undocumented().len()
            + self.stale.len()
            + nothing
    }
}

impl CheckPlan {
    /// Loads and checks everything; writes nothing.
    pub fn new(settings: CheckSettings) -> Result<CheckPlan, Error> {
        super::check_engines(&settings.engines)?;
        if settings.engines.is_empty() {
            return Err(Error::Flag {
                flag: "--engines",
                expected: "at least one engine: the gate judges engines".into(),
                found: "none".into(),
            });
        }
        let gate = settings.gate.load()?;
        if let Some(m) = settings.accept {
            // A band of zero width cannot hold the next measurement of the same value once rounded.
            if !(m > 0.0 && m < 1.0) {
                return Err(Error::Input(format!("--band-margin: expected a number in (0, 1), found {m}")));
            }
        }
        let scenes = super::load_scenes(&settings.scenes, settings.gate.suite)?;
        settings.gate.check_overrides(&gate, &scenes)?;
        if settings.accept.is_some() && settings.gate.deviations.is_none() {
            check_accept_reference(&settings.gate, &gate, &scenes)?;
        }
        let g = &settings.gate;
        let gate_inputs = g.inputs();
        let inputs: Vec<&std::path::Path> =
            scenes.iter().map(|s| s.source.as_path()).chain(gate_inputs.iter().map(PathBuf::as_path)).collect();
        for (flag, out) in [("--junit", &settings.junit), ("--markdown", &settings.markdown)] {
            if let Some(p) = out {
                super::check_output(flag, p, &inputs)?;
            }
        }
        if settings.junit.is_some() && settings.junit == settings.markdown {
            return Err(Error::Input("--junit and --markdown: expected two different files".into()));
        }
        Ok(CheckPlan { settings, gate, scenes })
    }

    /// The scenes, in the order given.
    pub fn scenes(&self) -> &[Scene] {
        &self.scenes
    }

    /// Runs every scene (in parallel, one scene per task, results in the order given), judges it, accepts if
    /// asked, writes the JUnit and Markdown files. `done` is called after each scene.
    pub fn run(mut self, done: &(dyn Fn(&Scene) + Sync)) -> Result<CheckOutcome, Error> {
        let s = &self.settings;
        let whole_suite = s.scenes.is_empty();
        let is_run = |name: &str| self.scenes.iter().any(|s| s.name == name);
        let unrun_bounds =
            if whole_suite { self.gate.agreement.scenes.keys().filter(|n| !is_run(n)).count() } else { 0 };
        // Records of scenes not run: on the whole suite they are stale (the scene is gone); on a subset of it
        // they are simply not judged.
        let mut stale: Vec<String> = Vec::new();
        if whole_suite {
            for k in self.gate.deviations.records.keys() {
                if s.engines.contains(&k.engine) && !is_run(&k.scene) && !stale.contains(&k.scene) {
                    stale.push(k.scene.clone());
                }
            }
        }
        let options = RunOptions { engines: s.engines.clone(), engine: s.overrides.into(), ..RunOptions::default() };
        let results: Vec<RunResult> = self
            .scenes
            .par_iter()
            .with_max_len(1) // one scene per task, as in `run`
            .map(|scene| {
                let r = run_scene(scene, &options);
                done(scene);
                r
            })
            .collect();
        let judge = |gate: &Gate, r: &RunResult| -> Vec<Verdict> { gate.judge(r) };
        let mut per_scene: Vec<Vec<Verdict>> = results.iter().map(|r| judge(&self.gate, r)).collect();
        let mut written = Vec::new();
        let mut accepted = None;
        if let Some(margin) = s.accept {
            let all: Vec<Verdict> = per_scene.iter().flatten().cloned().collect();
            let file = s.gate.writable_deviations().ok_or_else(|| {
                Error::Input(
                    "--accept: the reference records are compiled into xcheck here (this folder is not an \
                     impact-xcheck checkout): give --deviations FILE to record the deviations in a file of your own"
                        .into(),
                )
            })?;
            accepted = Some(accept(&mut self.gate, &file, &all, margin)?);
            per_scene = results.iter().map(|r| judge(&self.gate, r)).collect();
            written.push(file);
        }
        let verdicts: Vec<Verdict> = per_scene.iter().flatten().cloned().collect();
        for (path, page) in
            [(&s.junit, junit::junit as fn(&[Verdict], &Gate) -> String), (&s.markdown, markdown::markdown)]
        {
            if let Some(p) = path {
                write_atomic(p, page(&verdicts, &self.gate).as_bytes()).map_err(Error::write(p))?;
                written.push(p.clone());
            }
        }
        let scenes =
            results.into_iter().zip(per_scene).map(|(result, verdicts)| SceneVerdicts { result, verdicts }).collect();
        Ok(CheckOutcome { gate: self.gate, scenes, unrun_bounds, stale, accepted, written })
    }
}

/// `--accept` without `--deviations` rewrites the reference records: only in a checkout (the compiled-in copy
/// has no file), and only for reference scenes, since the reference records never apply to any other scene.
fn check_accept_reference(files: &super::GateFiles, gate: &Gate, scenes: &[Scene]) -> Result<(), Error> {
    if files.writable_deviations().is_none() {
        return Err(Error::Input(
            "--accept: the reference records are compiled into xcheck here (this folder is not an impact-xcheck \
             checkout): give --deviations FILE to record the deviations in a file of your own (it is created)"
                .into(),
        ));
    }
    if let Some(s) = scenes.iter().find(|s| gate.membership(s) != Some(gate::Membership::Member)) {
        return Err(Error::Input(format!(
            "--accept: {} is not one of the reference scenes (the same name and content), so the reference \
             records never apply to it: give --deviations FILE to record its deviations in a file of your own",
            s.source.display()
        )));
    }
    Ok(())
}

/// Rewrites the deviations file from `verdicts` (the new file must load before it replaces the old one) and
/// puts its records in `gate`.
fn accept(gate: &mut Gate, path: &std::path::Path, verdicts: &[Verdict], margin: f64) -> Result<Accepted, Error> {
    let (text, new) = match crate::files::read_text(path, crate::files::MAX_TABLE_BYTES) {
        Ok(t) => (t, false),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => (String::new(), true),
        Err(e) => return Err(Error::Input(format!("{}: cannot read: {e}", path.display()))),
    };
    let (mut new_text, accepted) = gate::accept::accept(&text, path, verdicts, margin)?;
    if new {
        // A file of one's own starts with what it is for and how to write a finding.
        new_text = format!("{}\n{new_text}", crate::gate::STARTER);
    }
    let deviations = gate::Deviations::parse(&new_text, path)?;
    write_atomic(path, new_text.as_bytes()).map_err(Error::write(path))?;
    gate.deviations = deviations;
    Ok(accepted)
}
