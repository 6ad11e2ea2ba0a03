//! `xcheck diff BEFORE AFTER`: two sets of verdicts side by side, per engine, scene and metric: what changed and
//! which verdicts changed. For reviewing an engine upgrade, a scene's settings, or two engines of one run.
//! (Reading the sets from result folders is the command's: [`crate::suite::DiffPlan`].)

use std::collections::BTreeMap;
use std::path::PathBuf;

use super::deviations::RecordKey;
use super::verdict::{Status, Verdict};
use super::{Metric, Unit};
use crate::model::EngineId;

/// One side of a diff: the verdicts of every scene and engine found.
#[derive(Clone, Debug, Default)]
pub struct ResultSet {
    /// The folder or `summary.json` read.
    pub path: PathBuf,
    /// Each engine's version, as the summaries say (the last one read).
    pub versions: BTreeMap<EngineId, String>,
    /// Every verdict found.
    pub verdicts: BTreeMap<RecordKey, Verdict>,
    /// The scenes found, in the order read.
    pub scenes: Vec<String>,
}

impl ResultSet {
    /// Adds the verdicts of one summary (scene `scene`, its engines' versions and verdicts).
    pub fn add(&mut self, scene: &str, versions: &[(EngineId, String)], verdicts: Vec<Verdict>) {
        self.versions.extend(versions.iter().cloned());
        for v in verdicts {
            self.verdicts.insert(RecordKey::new(v.engine, &v.scene, v.metric), v);
        }
        self.scenes.push(scene.to_string());
    }
}

/// One (engine, scene, metric) in both sets (with [`diff_engines`], the engine of each set).
#[derive(Clone, Debug, PartialEq)]
pub struct Change {
    /// The engine in the `before` set.
    pub engine_before: EngineId,
    /// The engine in the `after` set.
    pub engine_after: EngineId,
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
    /// Engine runs `(engine, scene)` of scenes in both sets that only the `before` set has: an engine that
    /// disappeared (the `after` run left it out, or it no longer ran the scene). With [`diff_engines`], the
    /// `before` engine's runs that the `after` engine lacks.
    pub runs_only_before: Vec<(EngineId, String)>,
    /// Engine runs of scenes in both sets that only the `after` set has (with [`diff_engines`]: named by the
    /// `after` engine).
    pub runs_only_after: Vec<(EngineId, String)>,
    /// (engine, scene, metric) triples compared.
    pub compared: usize,
}

/// Compares two result sets, each engine with itself.
pub fn diff(before: &ResultSet, after: &ResultSet) -> Diff {
    compare(before, after, |k| Some(k.clone()), None)
}

/// Compares engine `b` of the `before` set with engine `a` of the `after` set (two engines of one run: give the
/// same folder twice), scene by scene and metric by metric.
pub fn diff_engines(before: &ResultSet, b: EngineId, after: &ResultSet, a: EngineId) -> Diff {
    compare(before, after, |k| (k.engine == b).then(|| RecordKey { engine: a, ..k.clone() }), Some(a))
}

/// Compares each verdict of `before` with the one of `after` that `counterpart` names.
/// `after_engine`: with two engines compared, the `after` engine (its other engines are nobody's counterpart).
fn compare(
    before: &ResultSet,
    after: &ResultSet,
    counterpart: impl Fn(&RecordKey) -> Option<RecordKey>,
    after_engine: Option<EngineId>,
) -> Diff {
    let mut d =
        Diff { before: before.path.display().to_string(), after: after.path.display().to_string(), ..Diff::default() };
    d.only_before = before.scenes.iter().filter(|s| !after.scenes.contains(s)).cloned().collect();
    d.only_after = after.scenes.iter().filter(|s| !before.scenes.contains(s)).cloned().collect();
    // Engine runs of the scenes both sets have, each named as the `after` set names its engines.
    let runs = |set: &ResultSet, map: &dyn Fn(&RecordKey) -> Option<RecordKey>| -> Vec<(EngineId, String)> {
        let mut r: Vec<(EngineId, String)> = set
            .verdicts
            .keys()
            .filter(|k| before.scenes.contains(&k.scene) && after.scenes.contains(&k.scene))
            .filter_map(map)
            .map(|k| (k.engine, k.scene))
            .collect();
        r.sort();
        r.dedup();
        r
    };
    let runs_before = runs(before, &counterpart);
    let runs_after = runs(after, &|k| after_engine.is_none_or(|e| e == k.engine).then(|| k.clone()));
    d.runs_only_before = runs_before.iter().filter(|r| !runs_after.contains(r)).cloned().collect();
    d.runs_only_after = runs_after.iter().filter(|r| !runs_before.contains(r)).cloned().collect();
    for (key, b) in &before.verdicts {
        let Some(other) = counterpart(key) else { continue };
        let Some(a) = after.verdicts.get(&other) else { continue };
        d.compared += 1;
        let c = Change {
            engine_before: key.engine,
            engine_after: other.engine,
            scene: key.scene.clone(),
            metric: key.metric,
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

    /// Engine runs in one set only, with the set's path: `(engine, scene, set)`.
    pub fn runs_only_in(&self) -> impl Iterator<Item = (crate::model::EngineId, &str, &str)> {
        let before = self.runs_only_before.iter().map(|(e, s)| (*e, s.as_str(), self.before.as_str()));
        before.chain(self.runs_only_after.iter().map(|(e, s)| (*e, s.as_str(), self.after.as_str())))
    }

    /// Verdicts that changed.
    pub fn verdict_changes(&self) -> impl Iterator<Item = &Change> {
        self.changes.iter().filter(|c| c.status_before != c.status_after)
    }
}
