//! Known deviations: for each (engine, scene, metric) where a pinned engine is outside agreement, the value
//! measured and the band it is held to (both written by `xcheck check --accept`), and the finding that explains
//! it (written by people, kept by `--accept`). In the file: `[deviations.<engine>.<scene>.<metric>]`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::agreement::GateFileError;
use super::metric::Metric;
use crate::model::EngineId;

/// What a record is of: one metric of one scene on one engine.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RecordKey {
    /// The engine.
    pub engine: EngineId,
    /// The scene's name.
    pub scene: String,
    /// The metric.
    pub metric: Metric,
}

impl RecordKey {
    /// The key of `metric` on `scene` in `engine`.
    pub fn new(engine: EngineId, scene: &str, metric: Metric) -> RecordKey {
        RecordKey { engine, scene: scene.to_string(), metric }
    }
}

/// What differs and why, shared by every record it explains.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Finding {
    /// One line: what differs and why.
    pub text: String,
    /// An upstream issue or document, where one exists.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub upstream: Option<String>,
    /// Where it sits in each engine's source (file and function), for the engines it applies to.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub source: BTreeMap<EngineId, String>,
}

/// One recorded deviation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// Key into the findings; `None` until somebody writes it (then `check` reports the record undocumented).
    /// `xcheck check --accept` writes a new record with `finding = ""` to fill in, which reads as `None`.
    #[serde(default, deserialize_with = "written", skip_serializing_if = "Option::is_none")]
    pub finding: Option<String>,
    /// The value measured when the record was accepted, in the metric's unit.
    pub measured: f64,
    /// `[low, high]`: inside it the deviation is known; above it the engine regressed, below it improved.
    #[serde(deserialize_with = "two_numbers")]
    pub band: [f64; 2],
}

/// A finding key as written: blank (the `""` a new record gets) is none yet.
fn written<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<String>, D::Error> {
    let key = Option::<String>::deserialize(d)?;
    Ok(key.filter(|k| !k.trim().is_empty()))
}

/// Exactly two numbers: serde's `[f64; 2]` reads the first two of a longer array and drops the rest, so that
/// `band = [0.01, 0.02, 0.5, 9]` passed as the band `[0.01, 0.02]`.
fn two_numbers<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    match v[..] {
        [low, high] => Ok([low, high]),
        _ => Err(serde::de::Error::custom(format!(
            "expected a band of exactly two numbers [low, high], found {} number{}",
            v.len(),
            if v.len() == 1 { "" } else { "s" }
        ))),
    }
}

/// The deviations file (`reference/deviations.toml`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Deviations {
    /// The file the deviations were read from (`xcheck check --accept` rewrites it).
    pub file: PathBuf,
    /// The findings, keyed by the id records refer to.
    pub findings: BTreeMap<String, Finding>,
    /// The recorded deviations.
    pub records: BTreeMap<RecordKey, Record>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DeviationsFile {
    #[serde(default)]
    findings: BTreeMap<String, Finding>,
    #[serde(default)]
    deviations: BTreeMap<String, BTreeMap<String, BTreeMap<String, Record>>>,
}

impl Deviations {
    /// Loads a deviations file; a file that does not exist has no records.
    pub fn load(path: &Path) -> Result<Deviations, GateFileError> {
        match crate::files::read_text(path, crate::files::MAX_TABLE_BYTES) {
            Ok(text) => Deviations::parse(&text, path),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                Ok(Deviations { file: path.to_path_buf(), ..Deviations::default() })
            }
            Err(e) => Err(GateFileError { file: path.to_path_buf(), message: format!("cannot read: {e}") }),
        }
    }

    /// Parses deviations text (`path` names it in errors).
    pub fn parse(text: &str, path: &Path) -> Result<Deviations, GateFileError> {
        let err = |message: String| GateFileError { file: path.to_path_buf(), message };
        let de = toml::Deserializer::parse(text).map_err(|e| err(e.to_string().trim().to_string()))?;
        let raw: DeviationsFile = serde_path_to_error::deserialize(de)
            .map_err(|e| err(format!("`{}`: {}", e.path(), e.inner().to_string().trim())))?;
        let mut out = Deviations { file: path.to_path_buf(), findings: raw.findings, ..Deviations::default() };
        for (id, f) in &out.findings {
            if f.text.trim().is_empty() {
                return Err(err(format!("`findings.{id}.text`: expected one line saying what differs and why")));
            }
            // The texts reach terminals, pages, JUnit and Markdown: no escape sequences or other control
            // characters (a line break inside a finding is written as a space).
            let texts = [("text", Some(&f.text)), ("upstream", f.upstream.as_ref())];
            let sources = f.source.iter().map(|(e, s)| (e.name(), Some(s)));
            for (field, s) in texts.into_iter().chain(sources) {
                if let Some(c) = s.and_then(|s| s.chars().find(|c| c.is_control())) {
                    return Err(err(format!(
                        "`findings.{id}.{field}`: expected text without control characters, found {}",
                        c.escape_unicode()
                    )));
                }
            }
        }
        for (engine_name, scenes) in raw.deviations {
            let engine: EngineId = engine_name.parse().map_err(|_| {
                err(format!(
                    "`deviations.{engine_name}`: not an engine; expected one of {} (records are \
                     [deviations.<engine>.<scene>.<metric>])",
                    EngineId::NAMES.join(", ")
                ))
            })?;
            for (scene, metrics) in scenes {
                for (key, r) in metrics {
                    let at = format!("deviations.{engine}.{scene}.{key}");
                    let m = key.parse::<Metric>().map_err(|_| {
                        err(format!("`{at}`: not a metric; expected one of {}", Metric::NAMES.join(", ")))
                    })?;
                    if m.is_coverage() {
                        return Err(err(format!(
                            "`{at}`: a scene that was not simulated or not compared is a failure, not a deviation \
                             to record"
                        )));
                    }
                    let [lo, hi] = r.band;
                    if !(lo.is_finite() && hi.is_finite() && r.measured.is_finite()) {
                        return Err(err(format!(
                            "`{at}`: expected finite numbers, found measured = {}, band = [{lo}, {hi}]",
                            r.measured
                        )));
                    }
                    if lo > hi {
                        return Err(err(format!("`{at}.band` = [{lo}, {hi}]: expected [low, high] with low <= high")));
                    }
                    if !(lo >= 0.0 && lo <= r.measured && r.measured <= hi) {
                        return Err(err(format!(
                            "`{at}.band` = [{lo}, {hi}]: expected 0 <= low <= measured ({}) <= high",
                            r.measured
                        )));
                    }
                    if let Some(id) = r.finding.as_ref().filter(|id| !out.findings.contains_key(*id)) {
                        return Err(err(format!("`{at}.finding` = \"{id}\": no [findings.{id}] in this file")));
                    }
                    out.records.insert(RecordKey::new(engine, &scene, m), r);
                }
            }
        }
        Ok(out)
    }

    /// The record of `metric` on `scene` in `engine`, if any.
    pub fn record(&self, engine: EngineId, scene: &str, metric: Metric) -> Option<&Record> {
        self.records.get(&RecordKey::new(engine, scene, metric))
    }
}

/// The text of a deviations file of one's own before any record: comments saying what it holds and how to
/// write a finding. `check --accept --deviations FILE` starts a missing FILE with it, `xcheck init` writes it.
pub const STARTER: &str = "\
# Known deviations of your engines on your scenes, for `xcheck check SCENES --deviations THIS_FILE`.
#
# Each record is where an engine is outside agreement with exact mechanics on one metric of one scene:
# [deviations.<engine>.<scene>.<metric>] with the value measured and the band it is held to, both written by
# `xcheck check SCENES --accept --deviations THIS_FILE` (which keeps every comment and finding here), and a
# finding that says why, written by you. A record without a finding fails the check until you write one:
#
#   [findings.my-finding]
#   text = \"What differs and why, in one line.\"
#   upstream = \"https://... (an issue or a document, where one exists)\"
#
# and name it in each record it explains: finding = \"my-finding\". A record whose value leaves its band fails as
# regressed (worse) or improved (better): run --accept again once the change is understood.
";

/// Relative half-width of a band written by `--accept`: a change of the engine's deviation by more than this
/// fraction of itself is a regression (or an improvement). The engine is deterministic on one build, so the
/// band only has to absorb floating-point differences between compilers and machines; 5 % also keeps a
/// physically meaningless wobble (e.g. the last digit of a chattering count) from failing a pipeline.
pub const BAND_MARGIN: f64 = 0.05;

/// The band `--accept` records around a measured value: `value (1 -/+ margin)`, and for counts at least one
/// event either side.
pub fn band(metric: Metric, value: f64, margin: f64) -> [f64; 2] {
    if metric.is_count() {
        let d = (margin * value).ceil().max(1.0);
        [(value - d).max(0.0), value + d]
    } else {
        [value * (1.0 - margin), value * (1.0 + margin)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_starter_file_loads_with_no_record() {
        let d = Deviations::parse(STARTER, Path::new("deviations.toml")).unwrap();
        assert!(d.records.is_empty() && d.findings.is_empty());
        // Its example, uncommented, is a valid finding.
        let example: String =
            STARTER.lines().filter_map(|l| l.strip_prefix("#   ")).map(|l| format!("{l}\n")).collect();
        println!("{example}");
        let d = Deviations::parse(&example, Path::new("example.toml")).unwrap();
        assert_eq!(d.findings.len(), 1);
    }

    /// Regression (issue 24): a control character in a finding reached the terminal raw and made the JUnit XML
    /// malformed; the gate file is refused, naming the field.
    #[test]
    fn control_characters_in_a_finding_are_refused() {
        let text = "[findings.f]\ntext = \"red \\u001b[31m text\"\n";
        let e = Deviations::parse(text, Path::new("d.toml")).unwrap_err();
        println!("{e}");
        assert!(e.message.contains("findings.f.text") && e.message.contains("control characters"), "{e}");
    }

    /// A record's finding not written yet is `None`, however it is left: absent, `""` (what `--accept` writes) or
    /// blank; a written one is its key.
    #[test]
    fn a_finding_not_written_yet_is_none() {
        let record = |finding: &str| {
            let text = format!(
                "[findings.f]\ntext = \"why\"\n[deviations.rapier2d.s.lambda_n_rel]\n{finding}measured = 0.1\n\
                 band = [0.09, 0.11]\n"
            );
            let d = Deviations::parse(&text, Path::new("d.toml")).unwrap();
            d.record(EngineId::Rapier2d, "s", Metric::LambdaNRel).unwrap().finding.clone()
        };
        for (line, expected) in
            [("", None), ("finding = \"\"\n", None), ("finding = \"  \"\n", None), ("finding = \"f\"\n", Some("f"))]
        {
            let found = record(line);
            println!("{line:?}: {found:?}");
            assert_eq!(found.as_deref(), expected, "{line:?}");
        }
    }
}
