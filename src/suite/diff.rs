//! `xcheck diff BEFORE AFTER`: two result folders (or two summary.json files) side by side.

use std::path::{Path, PathBuf};

use crate::files::write_atomic;
use crate::gate::diff::{diff, diff_engines, Diff, ResultSet};
use crate::model::EngineId;
use crate::present;
use crate::summary::SummaryVerdicts;
use crate::Error;

/// What `xcheck diff` was asked for.
#[derive(Clone, Debug, Default)]
pub struct DiffSettings {
    /// The earlier results: an output folder of `xcheck run` or one summary.json.
    pub before: PathBuf,
    /// The later results, the same way.
    pub after: PathBuf,
    /// Also write the changes as a Markdown table here.
    pub markdown: Option<PathBuf>,
    /// Also write the changes as an HTML page here.
    pub html: Option<PathBuf>,
    /// Compare this engine of `before` with `after`'s (`None`: each engine with itself).
    pub engines: Option<(EngineId, EngineId)>,
}

/// Both result sets read.
#[derive(Debug)]
pub struct DiffPlan {
    settings: DiffSettings,
    before: ResultSet,
    after: ResultSet,
}

/// What `diff` found and wrote.
#[derive(Debug)]
pub struct DiffOutcome {
    /// The changes.
    pub diff: Diff,
    /// Files written.
    pub written: Vec<PathBuf>,
}

impl DiffPlan {
    /// Reads both result sets; writes nothing.
    pub fn new(settings: DiffSettings) -> Result<DiffPlan, Error> {
        let (before, before_files) = load(&settings.before)?;
        let (after, after_files) = load(&settings.after)?;
        let inputs: Vec<&Path> = before_files.iter().chain(&after_files).map(PathBuf::as_path).collect();
        for (flag, out) in [("--markdown", &settings.markdown), ("--html", &settings.html)] {
            if let Some(p) = out {
                super::check_output(flag, p, &inputs)?;
            }
        }
        Ok(DiffPlan { settings, before, after })
    }

    /// Compares the sets and writes the pages asked for.
    pub fn run(self) -> Result<DiffOutcome, Error> {
        let d = match self.settings.engines {
            None => diff(&self.before, &self.after),
            Some((b, a)) => diff_engines(&self.before, b, &self.after, a),
        };
        // Two sets with nothing in common are not "no change": they were not compared at all.
        if d.compared == 0 {
            let list = |s: &ResultSet| s.scenes.join(", ");
            return Err(Error::Input(format!(
                "diff: nothing to compare: no (engine, scene, metric) is in both sets ({}: {}; {}: {}); give two \
                 results of the same scenes{}",
                self.before.path.display(),
                list(&self.before),
                self.after.path.display(),
                list(&self.after),
                if self.settings.engines.is_some() { " with both engines judged" } else { "" }
            )));
        }
        let mut written = Vec::new();
        for (path, page) in
            [(&self.settings.markdown, present::diff::markdown(&d)), (&self.settings.html, present::diff::html(&d))]
        {
            if let Some(p) = path {
                write_atomic(p, page.as_bytes()).map_err(Error::write(p))?;
                written.push(p.clone());
            }
        }
        Ok(DiffOutcome { diff: d, written })
    }
}

/// Reads `path`: a `summary.json`, or a folder whose `*/summary.json` are read; returns the set and the files
/// read.
fn load(path: &Path) -> Result<(ResultSet, Vec<PathBuf>), Error> {
    let err = |p: &Path, message: String| Error::InputFile { path: p.to_path_buf(), message };
    let files: Vec<PathBuf> = if path.is_dir() {
        let mut f: Vec<PathBuf> = std::fs::read_dir(path)
            .map_err(|e| err(path, e.to_string()))?
            .filter_map(|e| e.ok().map(|e| e.path().join("summary.json")))
            .filter(|p| p.is_file())
            .collect();
        f.sort();
        if f.is_empty() {
            return Err(err(path, "no <scene>/summary.json in this folder".into()));
        }
        f
    } else if path.is_file() {
        vec![path.to_path_buf()]
    } else {
        return Err(err(path, "no such folder or summary.json".into()));
    };
    let mut set = ResultSet { path: path.to_path_buf(), ..ResultSet::default() };
    for f in &files {
        let f = f.as_path();
        let text = crate::files::read_text(f, crate::files::MAX_TABLE_BYTES).map_err(|e| err(f, e.to_string()))?;
        let s = SummaryVerdicts::parse(&text).map_err(|m| err(f, m))?;
        if set.scenes.contains(&s.scene) {
            return Err(err(f, format!("scene '{}' is in this set twice", s.scene)));
        }
        let judged: Vec<_> = s.engines.into_iter().chain(s.not_run).filter(|e| e.verdicts.is_some()).collect();
        if judged.is_empty() {
            return Err(err(f, "has no verdicts (written with --analytic-only, or without an agreement file)".into()));
        }
        let versions: Vec<(EngineId, String)> = judged.iter().map(|e| (e.engine, e.version.clone())).collect();
        let verdicts = judged.into_iter().flat_map(|e| e.verdicts.unwrap_or_default()).collect();
        set.add(&s.scene, &versions, verdicts);
    }
    Ok((set, files))
}
