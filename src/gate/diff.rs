//! `xcheck diff BEFORE AFTER`: two result folders (or two `summary.json` files) side by side, per scene and
//! metric: what changed and which verdicts changed. For reviewing an engine upgrade or a scene's settings.

use std::collections::BTreeMap;
use std::fmt::Write;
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

fn relative(c: &Change) -> String {
    if c.before.abs() > 0.0 {
        format!("{:+.1} %", 100.0 * (c.after - c.before) / c.before.abs())
    } else {
        "new".into()
    }
}

impl Diff {
    /// Scenes in one set only, with the set's path.
    fn only_in(&self) -> impl Iterator<Item = (&str, &str)> {
        let before = self.only_before.iter().map(|s| (s.as_str(), self.before.as_str()));
        before.chain(self.only_after.iter().map(|s| (s.as_str(), self.after.as_str())))
    }

    /// Verdicts that changed.
    pub fn verdict_changes(&self) -> impl Iterator<Item = &Change> {
        self.changes.iter().filter(|c| c.status_before != c.status_after)
    }

    /// Terminal text: verdict changes first, then every changed value.
    pub fn text(&self) -> String {
        let mut s = format!(
            "diff {} -> {}: {} metrics compared, {} changed",
            self.before,
            self.after,
            self.compared,
            self.changes.len()
        );
        let _ = writeln!(s, ", {} verdicts changed", self.verdict_changes().count());
        for c in self.verdict_changes() {
            let _ = writeln!(
                s,
                "  verdict  {}: {}: {} -> {} ({} -> {})",
                c.scene,
                c.metric,
                c.status_before,
                c.status_after,
                c.unit.format(c.before),
                c.unit.format(c.after)
            );
        }
        for c in self.changes.iter().filter(|c| c.status_before == c.status_after) {
            let _ = writeln!(
                s,
                "  value    {}: {}: {} -> {} ({}), still {}",
                c.scene,
                c.metric,
                c.unit.format(c.before),
                c.unit.format(c.after),
                relative(c),
                c.status_after
            );
        }
        for (sc, set) in self.only_in() {
            let _ = writeln!(s, "  scene {sc} only in {set}");
        }
        s
    }

    /// A Markdown table of the changes.
    pub fn markdown(&self) -> String {
        let mut s = format!(
            "### xcheck diff\n\n`{}` -> `{}`: {} metrics compared, {} changed, {} verdicts changed.\n\n",
            self.before,
            self.after,
            self.compared,
            self.changes.len(),
            self.verdict_changes().count()
        );
        if !self.changes.is_empty() {
            s.push_str("| scene | metric | before | after | change | verdict before | verdict after |\n|---|---|---:|---:|---:|---|---|\n");
            for c in &self.changes {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {} | {} | {} | {}{}{} |",
                    c.scene,
                    c.metric,
                    c.unit.format(c.before),
                    c.unit.format(c.after),
                    relative(c),
                    c.status_before,
                    if c.status_before != c.status_after { "**" } else { "" },
                    c.status_after,
                    if c.status_before != c.status_after { "**" } else { "" }
                );
            }
        }
        for (sc, set) in self.only_in() {
            let _ = writeln!(s, "- scene {sc} only in `{set}`");
        }
        s
    }

    /// A self-contained HTML page of the changes.
    pub fn html(&self) -> String {
        let esc = crate::report::html::esc;
        let mut b = format!(
            "<h1>xcheck diff</h1>\n<p><code>{}</code> &#8594; <code>{}</code>: {} metrics compared, {} changed, {} verdicts \
             changed.</p>\n<table>\n<tr><th class=\"l\">scene</th><th class=\"l\">metric</th><th>before</th><th>after</th>\
             <th>change</th><th class=\"l\">verdict before</th><th class=\"l\">verdict after</th></tr>\n",
            esc(&self.before),
            esc(&self.after),
            self.compared,
            self.changes.len(),
            self.verdict_changes().count()
        );
        for c in &self.changes {
            let _ = writeln!(
                b,
                "<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td>\
                 <td class=\"l {}\">{}</td><td class=\"l {}\">{}</td></tr>",
                esc(&c.scene),
                c.metric,
                esc(&c.unit.format(c.before)),
                esc(&c.unit.format(c.after)),
                esc(&relative(c)),
                c.status_before.css(),
                c.status_before,
                c.status_after.css(),
                c.status_after
            );
        }
        b.push_str("</table>\n");
        for (sc, set) in self.only_in() {
            let _ = writeln!(b, "<p>scene {} only in <code>{}</code></p>", esc(sc), esc(set));
        }
        crate::report::html::page("xcheck diff", &b)
    }
}
