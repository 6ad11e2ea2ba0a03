//! `xcheck check --accept`: rewrites the recorded deviations from fresh verdicts, keeping every comment and
//! finding text of the file (it is edited in place with `toml_edit`, not re-serialised).

use std::path::Path;

use toml_edit::{Array, DocumentMut, InlineTable, Item, Table, TableLike, Value};

use super::agreement::GateFileError;
use super::deviations::{band, RecordKey};
use super::verdict::{Status, Verdict};

/// What `--accept` changed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Accepted {
    /// Records whose value or band changed.
    pub updated: Vec<RecordKey>,
    /// New records (their finding is empty until somebody writes it).
    pub added: Vec<RecordKey>,
    /// Records removed because the metric now agrees.
    pub removed: Vec<RecordKey>,
    /// Records re-measured at the value they already had.
    pub unchanged: usize,
    /// Runs that did not cover their scene (the engine stopped, was not run, or the exact reference ended early):
    /// their coverage is a failure, never a record (an engine that stopped has nothing else accepted either).
    pub not_run: Vec<RecordKey>,
}

/// Four significant digits: what a record keeps of a measurement (the band absorbs the rest).
fn round4(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e = x.abs().log10().floor() as i32 - 3;
    let p = 10f64.powi(-e);
    (x * p).round() / p
}

/// Replaces a value and keeps the comments around the old one.
fn set_keeping_decor(t: &mut dyn TableLike, key: &str, mut v: Value) {
    if let Some(old) = t.get(key).and_then(Item::as_value) {
        *v.decor_mut() = old.decor().clone();
    }
    t.insert(key, Item::Value(v));
}

/// The table `key` of `parent` (`inline`: whether `parent` is written inline), made (implicit, so that only its
/// children are written; inline inside an inline table) if it is not there, and whether it is inline. A table
/// written inline (`bouncing-disk = { speed = { ... } }`) is edited as it is written.
fn table<'a>(
    (parent, inline): (&'a mut dyn TableLike, bool),
    key: &str,
    at: &str,
    path: &Path,
) -> Result<(&'a mut dyn TableLike, bool), GateFileError> {
    if !parent.contains_key(key) {
        let item = if inline {
            Item::Value(Value::InlineTable(InlineTable::new()))
        } else {
            let mut t = Table::new();
            t.set_implicit(true);
            Item::Table(t)
        };
        parent.insert(key, item);
    }
    let item = parent.get_mut(key).expect("inserted above");
    let inline = item.is_inline_table();
    let t = item
        .as_table_like_mut()
        .ok_or_else(|| GateFileError { file: path.to_path_buf(), message: format!("`{at}`: expected a table") })?;
    Ok((t, inline))
}

/// Removes the tables of `t` left without entries.
fn prune(t: &mut dyn TableLike) {
    let empty: Vec<String> =
        t.iter().filter(|(_, i)| i.as_table_like().is_some_and(|t| t.is_empty())).map(|(k, _)| k.to_string()).collect();
    for k in empty {
        t.remove(&k);
    }
}

/// Applies `verdicts` (those of the scenes and engines being accepted) to the deviations text; returns the new
/// text.
pub fn accept(text: &str, path: &Path, verdicts: &[Verdict], margin: f64) -> Result<(String, Accepted), GateFileError> {
    let err = |message: String| GateFileError { file: path.to_path_buf(), message };
    let mut doc: DocumentMut = text.parse().map_err(|e: toml_edit::TomlError| err(e.to_string().trim().to_string()))?;
    // A file of comments only (the starter `xcheck init` writes) holds them as the document's trailing text,
    // which would come after the records added: they stay on top.
    let header = if doc.as_table().is_empty() {
        let h = doc.trailing().as_str().unwrap_or_default().to_string();
        doc.set_trailing("");
        h
    } else {
        String::new()
    };
    let (all, _) = table((doc.as_table_mut(), false), "deviations", "deviations", path)?;
    let mut out = Accepted::default();
    for v in verdicts {
        let key = RecordKey::new(v.engine, &v.scene, v.metric);
        if matches!(v.status, Status::EngineFailed | Status::NotCompared) {
            out.not_run.push(key);
            continue;
        }
        if v.metric.is_coverage() {
            // A complete run and a complete comparison: nothing to record, nothing recordable.
            continue;
        }
        let name = v.metric.name();
        let engine = v.engine.name();
        let agrees = v.measured.value <= v.agreement;
        if agrees {
            let scene = all.get_mut(engine).and_then(Item::as_table_like_mut).and_then(|e| e.get_mut(&v.scene));
            if let Some(scene) = scene.and_then(Item::as_table_like_mut) {
                if scene.remove(name).is_some() {
                    out.removed.push(key);
                }
            }
            continue;
        }
        let at = format!("deviations.{engine}");
        let engine_table = table((&mut *all, false), engine, &at, path)?;
        let (scene, inline) = table(engine_table, &v.scene, &format!("{at}.{}", v.scene), path)?;
        let measured = round4(v.measured.value);
        let [lo, hi] = band(v.metric, measured, margin);
        let band_value = Value::Array(Array::from_iter([round4(lo), round4(hi)]));
        // A record written inline (`speed = { finding = "...", ... }`) keeps its finding and comments too.
        match scene.get_mut(name).and_then(Item::as_table_like_mut) {
            Some(rec) => {
                let old_band: Option<Vec<f64>> =
                    rec.get("band").and_then(Item::as_array).map(|a| a.iter().filter_map(Value::as_float).collect());
                let same = rec.get("measured").and_then(Item::as_float) == Some(measured)
                    && old_band == Some(vec![round4(lo), round4(hi)]);
                set_keeping_decor(rec, "measured", measured.into());
                set_keeping_decor(rec, "band", band_value);
                if same {
                    out.unchanged += 1;
                } else {
                    out.updated.push(key);
                }
            }
            None => {
                let mut rec = Table::new();
                rec.insert("finding", Item::Value("".into()));
                rec.insert("measured", Item::Value(measured.into()));
                rec.insert("band", Item::Value(band_value));
                let rec =
                    if inline { Item::Value(Value::InlineTable(rec.into_inline_table())) } else { Item::Table(rec) };
                scene.insert(name, rec);
                out.added.push(key);
            }
        }
    }
    // Scenes and engines left without records go too.
    for (_, e) in all.iter_mut() {
        if let Some(t) = e.as_table_like_mut() {
            prune(t);
        }
    }
    prune(all);
    let records = doc.to_string();
    let sep = if header.is_empty() || records.is_empty() { "" } else { "\n" };
    Ok((format!("{header}{sep}{records}"), out))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gate::{Measurement, Metric, Status, Unit};
    use crate::model::EngineId;

    const E: EngineId = EngineId::Rapier2d;

    fn verdict(scene: &str, metric: Metric, value: f64, agreement: f64) -> Verdict {
        Verdict {
            engine: E,
            scene: scene.into(),
            metric,
            unit: Unit::Relative,
            measured: Measurement { value, raw: value, signed: None },
            agreement,
            agreement_reason: "r".into(),
            band: None,
            finding: None,
            status: Status::Agrees,
            uncovered: None,
        }
    }

    #[test]
    fn accept_updates_adds_removes_and_keeps_comments_and_findings() {
        let text = "# header comment\n\n[findings.f]\ntext = \"why\" # kept\n\n# about this record\n\
                    [deviations.rapier2d.a.lambda_h_rel]\nfinding = \"f\"\nmeasured = 0.3\nband = [0.285, 0.315]\n\n\
                    [deviations.rapier2d.a.g_he]\nfinding = \"f\"\nmeasured = 0.1\nband = [0.095, 0.105]\n";
        let vs = [
            verdict("a", Metric::LambdaHRel, 0.4, 0.02),  // updated
            verdict("a", Metric::GHe, 0.01, 0.02),        // agrees now: removed
            verdict("b", Metric::ExtraImpacts, 3.0, 0.0), // new
        ];
        let (out, acc) = accept(text, Path::new("d.toml"), &vs, 0.05).unwrap();
        println!("{out}\n{acc:?}");
        assert_eq!(acc.updated, vec![RecordKey::new(E, "a", Metric::LambdaHRel)]);
        assert_eq!(acc.removed, vec![RecordKey::new(E, "a", Metric::GHe)]);
        assert_eq!(acc.added, vec![RecordKey::new(E, "b", Metric::ExtraImpacts)]);
        for kept in ["# header comment", "# about this record", "text = \"why\" # kept", "finding = \"f\""] {
            assert!(out.contains(kept), "{kept}");
        }
        let d = crate::gate::Deviations::parse(&out, Path::new("d.toml")).unwrap();
        let r = d.record(E, "a", Metric::LambdaHRel).unwrap();
        assert_eq!((r.measured, r.band), (0.4, [0.38, 0.42]));
        assert!(d.record(E, "a", Metric::GHe).is_none());
        let b = d.record(E, "b", Metric::ExtraImpacts).unwrap();
        // Written `finding = ""` for a person to fill in: no finding yet.
        assert!(out.contains("[deviations.rapier2d.b.extra_impacts]\nfinding = \"\""), "{out}");
        assert_eq!((b.finding.as_deref(), b.band), (None, [2.0, 4.0]));
    }

    /// Regression: records accepted into a file of comments only (the starter) came after the comments.
    #[test]
    fn records_accepted_into_a_starter_file_come_after_its_comments() {
        let verdict = Verdict { status: Status::NewDeviation, ..verdict("a", Metric::LambdaHRel, 0.3, 0.02) };
        let (out, accepted) = accept(crate::gate::STARTER, Path::new("d.toml"), &[verdict], 0.05).unwrap();
        println!("{out}");
        assert_eq!(accepted.added.len(), 1);
        assert!(out.starts_with(crate::gate::STARTER) && out.contains("[deviations.rapier2d.a.lambda_h_rel]"));
    }

    /// Regression (issue 24): a record written as an inline table lost its finding and comment on `--accept`
    /// (it was replaced by a new, empty record), and a band changed by another margin counted as unchanged.
    #[test]
    fn inline_records_keep_their_finding_and_a_new_band_counts_as_updated() {
        let text = "[findings.f]\ntext = \"why\"\n\n[deviations.rapier2d]\n# the disk\n\
                    a = { lambda_h_rel = { finding = \"f\", measured = 0.4, band = [0.38, 0.42] } }\n";
        let vs = [verdict("a", Metric::LambdaHRel, 0.4, 0.02), verdict("a", Metric::GHe, 0.3, 0.02)];
        let (out, acc) = accept(text, Path::new("d.toml"), &vs, 0.10).unwrap();
        println!("{out}\n{acc:?}");
        assert!(out.contains("# the disk") && out.contains("finding = \"f\""), "{out}");
        let d = crate::gate::Deviations::parse(&out, Path::new("d.toml")).unwrap();
        let r = d.record(E, "a", Metric::LambdaHRel).unwrap();
        assert_eq!((r.finding.as_deref(), r.measured, r.band), (Some("f"), 0.4, [0.36, 0.44]));
        assert_eq!(acc.updated, vec![RecordKey::new(E, "a", Metric::LambdaHRel)], "the band changed");
        assert_eq!(acc.added, vec![RecordKey::new(E, "a", Metric::GHe)]);
        assert!(d.record(E, "a", Metric::GHe).is_some());
    }
}
