//! `xcheck check`: every scene through both sides, each metric judged against the gate files; optionally the
//! deviation records re-measured (`--accept`) and the verdicts written as JUnit XML and Markdown.

use std::fmt::Write as _;
use std::path::PathBuf;

use crate::gate::{self, accept::Accepted, render, Gate, Status, Verdict};
use crate::output::{console, write_atomic};
use crate::pipeline::{run_scene, RunOptions, RunResult};
use crate::scene::Scene;
use crate::Error;

/// What `xcheck check` was asked for.
#[derive(Clone, Debug, Default)]
pub struct CheckSettings {
    /// Scene files or folders (none: the reference suite; then records of scenes not in it are stale).
    pub scenes: Vec<PathBuf>,
    /// The agreement file.
    pub agreement: PathBuf,
    /// The deviations file.
    pub deviations: PathBuf,
    /// Re-measure and rewrite the records of the scenes run, with bands of this relative half-width.
    pub accept: Option<f64>,
    /// Also write the verdicts as JUnit XML here.
    pub junit: Option<PathBuf>,
    /// Also write the verdicts as a Markdown table here.
    pub markdown: Option<PathBuf>,
    /// Every metric's verdict in the text, not only the scene lines and failures.
    pub verbose: bool,
    /// Test-only: the engine's restitution and friction coefficient instead of the scene's.
    pub override_engine: (Option<f64>, Option<f64>),
}

/// A validated check: gate files read, scenes loaded, flags checked.
#[derive(Debug)]
pub struct CheckPlan {
    settings: CheckSettings,
    gate: Gate,
    scenes: Vec<Scene>,
}

/// What a check found.
#[derive(Debug)]
pub struct CheckOutcome {
    /// Notes for standard error (bounds of scenes not in the suite).
    pub notes: String,
    /// The text for the terminal: stale records, scene lines, failures, the gate line and the files written.
    pub text: String,
    /// Metrics and records to act on: failing verdicts, records without a finding, stale records.
    pub failed: usize,
}

impl CheckPlan {
    /// Loads and checks everything; writes nothing.
    pub fn new(settings: CheckSettings) -> Result<CheckPlan, Error> {
        let gate = Gate::load(&settings.agreement, &settings.deviations)?;
        if let Some(m) = settings.accept {
            if !(0.0..1.0).contains(&m) {
                return Err(Error::Input(format!("--band-margin: expected a number in [0, 1), found {m}")));
            }
        }
        let scenes = super::load_scenes(&settings.scenes)?;
        Ok(CheckPlan { settings, gate, scenes })
    }

    /// The scenes, in the order given.
    pub fn scenes(&self) -> &[Scene] {
        &self.scenes
    }

    /// Runs every scene, judges it, accepts if asked, writes the JUnit and Markdown files. `done` is called after
    /// each scene.
    pub fn run(mut self, done: &dyn Fn(&Scene)) -> Result<CheckOutcome, Error> {
        let s = &self.settings;
        let (mut notes, mut text) = (String::new(), String::new());
        let whole_suite = s.scenes.is_empty();
        let unrun_bounds =
            self.gate.agreement.scenes.keys().filter(|n| !self.scenes.iter().any(|s| &s.name == *n)).count();
        if unrun_bounds > 0 && whole_suite {
            let _ = writeln!(
                notes,
                "note: {} has bounds for {unrun_bounds} scenes that are not in the suite",
                s.agreement.display()
            );
        }
        // Records of scenes not run: on the whole suite they are stale (the scene is gone); on a subset of it
        // they are simply not judged.
        let mut unrun: Vec<&str> = self
            .gate
            .deviations
            .records
            .keys()
            .map(|(s, _)| s.as_str())
            .filter(|name| !self.scenes.iter().any(|s| s.name == *name))
            .collect();
        unrun.dedup();
        let stale = if whole_suite { unrun.len() } else { 0 };
        for name in unrun.iter().filter(|_| whole_suite) {
            let _ = writeln!(
                text,
                "STALE {}: recorded in {} but not a scene of the suite: remove its records",
                console::printable(name),
                s.deviations.display()
            );
        }
        let mut options = RunOptions::default();
        (options.engine.override_restitution, options.engine.override_mu) = s.override_engine;
        let results: Vec<RunResult> = self
            .scenes
            .iter()
            .map(|scene| {
                let r = run_scene(scene, &options);
                done(scene);
                r
            })
            .collect();
        let judge = |gate: &Gate| -> Vec<Vec<Verdict>> {
            results
                .iter()
                .map(|r| gate.evaluate(&r.scene.name, r.comparison.as_ref().expect("check runs the engine side")))
                .collect()
        };
        let mut per_scene = judge(&self.gate);
        let mut written = Vec::new();
        if let Some(margin) = s.accept {
            let all: Vec<Verdict> = per_scene.iter().flatten().cloned().collect();
            let accepted = accept(&mut self.gate, &s.deviations, &all, margin)?;
            let _ = write!(text, "{}", accepted_text(&accepted, self.scenes.len(), &s.deviations));
            per_scene = judge(&self.gate);
            written.push(s.deviations.clone());
        }
        let s = &self.settings;
        let name_width = self.scenes.iter().map(|s| s.name.chars().count()).max().unwrap_or(0).min(32);
        for (r, vs) in results.iter().zip(&per_scene) {
            let _ = writeln!(text, "{}", console::scene_line(r, Some(vs), name_width));
            if s.verbose {
                for v in vs {
                    let _ = writeln!(
                        text,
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
        let verdicts: Vec<Verdict> = per_scene.iter().flatten().cloned().collect();
        let failures = render::failures(&verdicts, &self.gate);
        if !failures.is_empty() {
            let _ = write!(text, "\n{failures}");
        }
        for (path, page) in
            [(&s.junit, render::junit as fn(&[Verdict], &Gate) -> String), (&s.markdown, render::markdown)]
        {
            if let Some(p) = path {
                write_atomic(p, page(&verdicts, &self.gate).as_bytes()).map_err(Error::write(p))?;
                written.push(p.clone());
            }
        }
        let statuses: Vec<Status> = per_scene.iter().map(|vs| gate::verdict::worst(vs)).collect();
        let failed = verdicts.iter().filter(|v| v.status.fails()).count() + self.gate.undocumented().len() + stale;
        let _ = writeln!(
            text,
            "\ngate: {}; {} metrics: {}. {}",
            console::suite_line(&statuses, statuses.len(), self.scenes.len()),
            verdicts.len(),
            render::counts(verdicts.iter().map(|v| v.status)),
            if failed == 0 {
                "No regression: every metric agrees with exact mechanics or is a known deviation.".to_string()
            } else {
                format!("FAILED: {failed} to act on (above).")
            }
        );
        for p in &written {
            let _ = writeln!(text, "wrote {}", p.display());
        }
        Ok(CheckOutcome { notes, text, failed })
    }
}

/// Rewrites the deviations file from `verdicts` (the new file must load before it replaces the old one) and
/// puts its records in `gate`.
fn accept(gate: &mut Gate, path: &std::path::Path, verdicts: &[Verdict], margin: f64) -> Result<Accepted, Error> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
        Err(e) => return Err(Error::Input(format!("{}: cannot read: {e}", path.display()))),
    };
    let (new_text, accepted) = gate::accept::accept(&text, path, verdicts, margin)?;
    let deviations = gate::Deviations::parse(&new_text, path)?;
    write_atomic(path, new_text.as_bytes()).map_err(Error::write(path))?;
    gate.deviations = deviations;
    Ok(accepted)
}

/// What `--accept` changed, for the terminal.
fn accepted_text(a: &Accepted, scenes: usize, path: &std::path::Path) -> String {
    let list = |v: &[(String, gate::Metric)]| {
        v.iter().map(|(s, m)| format!("{}/{m}", console::printable(s))).collect::<Vec<_>>().join(", ")
    };
    let mut text = format!(
        "accepted {scenes} scenes into {}: {} records updated, {} added, {} removed, {} unchanged\n",
        path.display(),
        a.updated.len(),
        a.added.len(),
        a.removed.len(),
        a.unchanged
    );
    for (what, v) in [("updated", &a.updated), ("added", &a.added), ("removed", &a.removed)] {
        if !v.is_empty() {
            let _ = writeln!(text, "  {what}: {}", list(v));
        }
    }
    text
}
