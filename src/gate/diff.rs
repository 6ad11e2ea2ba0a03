//! `xcheck diff BEFORE AFTER`: two result folders (or two `summary.json` files) side by side, per scene and
//! metric: what changed and which verdicts changed. For reviewing an engine upgrade or a scene's settings.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::verdict::{Status, Verdict};
use super::{Metric, Unit};

/// What `diff` reads of a summary.
#[derive(Deserialize)]
struct SummaryVerdicts {
    scene: String,
    #[serde(default)]
    rapier_version: String,
    #[serde(default)]
    verdicts: Option<Vec<Verdict>>,
}

/// One side of a diff: the verdicts of every scene found.
#[derive(Clone, Debug, Default)]
pub struct ResultSet {
    /// The folder or `summary.json` read.
    pub path: PathBuf,
    /// The rapier version the summaries were written with (the last one read).
    pub rapier_version: String,
    /// Every verdict found, keyed by `(scene, metric)`.
    pub verdicts: BTreeMap<(String, Metric), Verdict>,
    /// The scenes found, in the order read.
    pub scenes: Vec<String>,
}

/// Input that `diff` cannot read (exit 2).
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct DiffError {
    /// The file or folder that cannot be read.
    pub path: PathBuf,
    /// What is wrong with it.
    pub message: String,
}

impl ResultSet {
    /// Reads `path`: a `summary.json`, or a folder whose `*/summary.json` are read.
    pub fn load(path: &Path) -> Result<ResultSet, DiffError> {
        let err = |p: &Path, m: String| DiffError { path: p.to_path_buf(), message: m };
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
        for f in files {
            let text = std::fs::read_to_string(&f).map_err(|e| err(&f, e.to_string()))?;
            let s: SummaryVerdicts =
                serde_json::from_str(&text).map_err(|e| err(&f, format!("not a summary.json: {e}")))?;
            let vs = s.verdicts.ok_or_else(|| {
                err(&f, "has no verdicts (written with --analytic-only, or without an agreement file)".into())
            })?;
            set.rapier_version = s.rapier_version;
            set.scenes.push(s.scene);
            for v in vs {
                set.verdicts.insert((v.scene.clone(), v.metric), v);
            }
        }
        Ok(set)
    }
}

/// One (scene, metric) in both sets.
#[derive(Clone, Debug, PartialEq)]
pub struct Change {
    /// The scene's name.
    pub scene: String,
    /// The metric.
    pub metric: Metric,
    /// The metric's unit (of `before` and `after`).
    pub unit: Unit,
    /// The value in the `before` set (in `unit`).
    pub before: f64,
    /// The value in the `after` set (in `unit`).
    pub after: f64,
    /// The verdict in the `before` set.
    pub status_before: Status,
    /// The verdict in the `after` set.
    pub status_after: Status,
}

impl Change {
    /// Whether the value moved by more than floating-point noise.
    pub fn value_changed(&self) -> bool {
        let scale = self.before.abs().max(self.after.abs());
        (self.after - self.before).abs() > 1e-9 * scale.max(1e-300) && self.before.to_bits() != self.after.to_bits()
    }
}

/// The whole diff.
#[derive(Clone, Debug, Default)]
pub struct Diff {
    /// Path of the `before` set, as given.
    pub before: String,
    /// Path of the `after` set, as given.
    pub after: String,
    /// Every (scene, metric) whose value or verdict changed, in key order.
    pub changes: Vec<Change>,
    /// Scenes in the `before` set only.
    pub only_before: Vec<String>,
    /// Scenes in the `after` set only.
    pub only_after: Vec<String>,
    /// (scene, metric) pairs compared.
    pub compared: usize,
}

/// Compares two result sets.
pub fn diff(before: &ResultSet, after: &ResultSet) -> Diff {
    let mut d =
        Diff { before: before.path.display().to_string(), after: after.path.display().to_string(), ..Diff::default() };
    d.only_before = before.scenes.iter().filter(|s| !after.scenes.contains(s)).cloned().collect();
    d.only_after = after.scenes.iter().filter(|s| !before.scenes.contains(s)).cloned().collect();
    for (key, b) in &before.verdicts {
        let Some(a) = after.verdicts.get(key) else { continue };
        d.compared += 1;
        let c = Change {
            scene: key.0.clone(),
            metric: key.1,
            unit: a.unit,
            before: b.measured.value,
            after: a.measured.value,
            status_before: b.status,
            status_after: a.status,
        };
        if c.value_changed() || c.status_before != c.status_after {
            d.changes.push(c);
        }
    }
    d
}

impl Diff {
    /// Scenes in one set only, with the set's path.
    pub fn only_in(&self) -> impl Iterator<Item = (&str, &str)> {
        let before = self.only_before.iter().map(|s| (s.as_str(), self.before.as_str()));
        before.chain(self.only_after.iter().map(|s| (s.as_str(), self.after.as_str())))
    }

    /// Verdicts that changed.
    pub fn verdict_changes(&self) -> impl Iterator<Item = &Change> {
        self.changes.iter().filter(|c| c.status_before != c.status_after)
    }
}
