//! `xcheck check --accept`: rewrites the recorded deviations from fresh verdicts, keeping every comment and
//! finding text of the file (it is edited in place with `toml_edit`, not re-serialised).

use std::path::Path;

use toml_edit::{Array, DocumentMut, Item, Table, Value};

use super::agreement::GateFileError;
use super::deviations::band;
use super::metric::Metric;
use super::verdict::Verdict;

/// What `--accept` changed, as `(scene, metric)`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Accepted {
    /// Records whose value or band changed.
    pub updated: Vec<(String, Metric)>,
    /// New records (their finding is empty until somebody writes it).
    pub added: Vec<(String, Metric)>,
    /// Records removed because the metric now agrees.
    pub removed: Vec<(String, Metric)>,
    /// Records re-measured at the value they already had.
    pub unchanged: usize,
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
fn set_keeping_decor(t: &mut Table, key: &str, mut v: Value) {
    if let Some(old) = t.get(key).and_then(Item::as_value) {
        *v.decor_mut() = old.decor().clone();
    }
    t.insert(key, Item::Value(v));
}

/// Applies `verdicts` (those of the scenes being accepted) to the deviations text; returns the new text.
pub fn accept(text: &str, path: &Path, verdicts: &[Verdict], margin: f64) -> Result<(String, Accepted), GateFileError> {
    let err = |message: String| GateFileError { file: path.to_path_buf(), message };
    let mut doc: DocumentMut = text.parse().map_err(|e: toml_edit::TomlError| err(e.to_string().trim().to_string()))?;
    let root = doc.as_table_mut();
    if !root.contains_key("deviations") {
        let mut t = Table::new();
        t.set_implicit(true);
        root.insert("deviations", Item::Table(t));
    }
    let all = root["deviations"].as_table_mut().ok_or_else(|| err("`deviations`: expected a table".into()))?;
    let mut out = Accepted::default();
    for v in verdicts {
        let key = (v.scene.clone(), v.metric);
        let name = v.metric.name();
        let agrees = v.measured.value <= v.agreement;
        if agrees {
            if let Some(scene) = all.get_mut(&v.scene).and_then(Item::as_table_mut) {
                if scene.remove(name).is_some() {
                    out.removed.push(key);
                }
            }
            continue;
        }
        if !all.contains_key(&v.scene) {
            let mut t = Table::new();
            t.set_implicit(true);
            all.insert(&v.scene, Item::Table(t));
        }
        let scene =
            all[&v.scene].as_table_mut().ok_or_else(|| err(format!("`deviations.{}`: expected a table", v.scene)))?;
        let measured = round4(v.measured.value);
        let [lo, hi] = band(v.metric, measured, margin);
        let band_value = Value::Array(Array::from_iter([round4(lo), round4(hi)]));
        match scene.get_mut(name).and_then(Item::as_table_mut) {
            Some(rec) => {
                let same = rec.get("measured").and_then(Item::as_float) == Some(measured);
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
                scene.insert(name, Item::Table(rec));
                out.added.push(key);
            }
        }
    }
    // Scenes left without records go too.
    let empty: Vec<String> =
        all.iter().filter(|(_, i)| i.as_table().is_some_and(|t| t.is_empty())).map(|(k, _)| k.to_string()).collect();
    for k in empty {
        all.remove(&k);
    }
    Ok((doc.to_string(), out))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gate::{Measurement, Status, Unit};

    fn verdict(scene: &str, metric: Metric, value: f64, agreement: f64) -> Verdict {
        Verdict {
            scene: scene.into(),
            metric,
            unit: Unit::Relative,
            measured: Measurement { value, raw: value, signed: None },
            agreement,
            agreement_reason: "r".into(),
            band: None,
            finding: None,
            status: Status::Agrees,
        }
    }

    #[test]
    fn accept_updates_adds_removes_and_keeps_comments_and_findings() {
        let text = "# header comment\n\n[findings.f]\ntext = \"why\" # kept\n\n# about this record\n\
                    [deviations.a.lambda_h_rel]\nfinding = \"f\"\nmeasured = 0.3\nband = [0.285, 0.315]\n\n\
                    [deviations.a.g_he]\nfinding = \"f\"\nmeasured = 0.1\nband = [0.095, 0.105]\n";
        let vs = [
            verdict("a", Metric::LambdaHRel, 0.4, 0.02),  // updated
            verdict("a", Metric::GHe, 0.01, 0.02),        // agrees now: removed
            verdict("b", Metric::ExtraImpacts, 3.0, 0.0), // new
        ];
        let (out, acc) = accept(text, Path::new("d.toml"), &vs, 0.05).unwrap();
        println!("{out}\n{acc:?}");
        assert_eq!(acc.updated, vec![("a".to_string(), Metric::LambdaHRel)]);
        assert_eq!(acc.removed, vec![("a".to_string(), Metric::GHe)]);
        assert_eq!(acc.added, vec![("b".to_string(), Metric::ExtraImpacts)]);
        for kept in ["# header comment", "# about this record", "text = \"why\" # kept", "finding = \"f\""] {
            assert!(out.contains(kept), "{kept}");
        }
        let d = crate::gate::Deviations::parse(&out, Path::new("d.toml")).unwrap();
        let r = d.record("a", Metric::LambdaHRel).unwrap();
        assert_eq!((r.measured, r.band), (0.4, [0.38, 0.42]));
        assert!(d.record("a", Metric::GHe).is_none());
        let b = d.record("b", Metric::ExtraImpacts).unwrap();
        assert_eq!((b.finding.as_str(), b.band), ("", [2.0, 4.0]));
    }
}
