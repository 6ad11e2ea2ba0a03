//! What "the engine agrees with exact mechanics" means: one bound per metric, in the scene's own units
//! (steps of `dt`, the body's size, the approach speed, the energy scale), each with the physical reason for
//! it. A scene may override a bound, or limit the per-impact metrics to its first impacts, only with a reason.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::metric::{ImpactScope, Metric};

/// A gate file that cannot be used (exit code 2): the file, the field, what was expected.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}: {message}")]
pub struct GateFileError {
    /// The gate file that failed.
    pub file: PathBuf,
    /// Which field is wrong and what was expected there.
    pub message: String,
}

/// One agreement bound and why it is what it is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bound {
    /// In the metric's [`super::metric::Unit`].
    pub bound: f64,
    /// The physical reason for the bound (required, non-empty).
    pub reason: String,
}

/// `first_impacts = { count = N, reason = "..." }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scope {
    /// How many of the first reference impacts the per-impact metrics and impact counts look at.
    pub count: usize,
    /// Why only these impacts are comparable (required, non-empty).
    pub reason: String,
}

/// A scene's overrides.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneAgreement {
    /// The scene's `first_impacts` limit, if it sets one.
    pub first_impacts: Option<Scope>,
    /// The scene's own bounds, replacing the defaults of these metrics.
    pub bounds: BTreeMap<Metric, Bound>,
}

/// The agreement file (`reference/agreement.toml`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Agreement {
    /// The file the agreement was read from (named in error messages and reports).
    pub file: PathBuf,
    /// The `[default]` bound of every metric.
    pub default: BTreeMap<Metric, Bound>,
    /// Per-scene overrides, keyed by scene name.
    pub scenes: BTreeMap<String, SceneAgreement>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AgreementFile {
    default: BTreeMap<String, Bound>,
    #[serde(default)]
    scenes: BTreeMap<String, BTreeMap<String, toml::Value>>,
}

impl Agreement {
    /// Loads and checks an agreement file: every metric has a default, every bound is a number >= 0 with a
    /// reason, every override names a known metric and gives its reason.
    pub fn load(path: &Path) -> Result<Agreement, GateFileError> {
        let text = crate::files::read_text(path, crate::files::MAX_TABLE_BYTES)
            .map_err(|e| GateFileError { file: path.to_path_buf(), message: format!("cannot read: {e}") })?;
        Agreement::parse(&text, path)
    }

    /// Parses agreement text (`path` names it in errors).
    pub fn parse(text: &str, path: &Path) -> Result<Agreement, GateFileError> {
        let err = |message: String| GateFileError { file: path.to_path_buf(), message };
        let de = toml::Deserializer::parse(text).map_err(|e| err(e.to_string().trim().to_string()))?;
        let raw: AgreementFile = serde_path_to_error::deserialize(de)
            .map_err(|e| err(format!("`{}`: {}", e.path(), e.inner().to_string().trim())))?;
        let metric = |key: &str, table: &str| {
            key.parse::<Metric>().map_err(|_| {
                err(format!("[{table}] `{key}`: not a metric; expected one of {}", Metric::NAMES.join(", ")))
            })
        };
        let check = |m: Metric, b: &Bound, at: &str| {
            if m.is_coverage() && b.bound != 0.0 {
                return Err(err(format!(
                    "`{at}.bound` = {}: expected 0 (a run or a reference that did not cover the scene has compared \
                     nothing after its end)",
                    b.bound
                )));
            }
            // NaN is refused too.
            let non_negative = b.bound >= 0.0;
            if !non_negative {
                return Err(err(format!("`{at}.bound` = {}: expected a number >= 0 (or inf)", b.bound)));
            }
            if b.reason.trim().is_empty() {
                return Err(err(format!("`{at}.reason`: expected the physical reason for this bound")));
            }
            Ok(())
        };
        let mut out = Agreement { file: path.to_path_buf(), ..Agreement::default() };
        for (key, b) in raw.default {
            let m = metric(&key, "default")?;
            check(m, &b, &format!("default.{key}"))?;
            out.default.insert(m, b);
        }
        if let Some(m) = Metric::ALL.into_iter().find(|m| !out.default.contains_key(m)) {
            return Err(err(format!("[default] needs `{m}` = {{ bound = <number>, reason = \"...\" }}")));
        }
        for (scene, table) in raw.scenes {
            let mut s = SceneAgreement::default();
            for (key, value) in table {
                let at = format!("scenes.{scene}.{key}");
                let bad = |e: toml::de::Error| err(format!("`{at}`: {}", e.to_string().trim()));
                if key == "first_impacts" {
                    let scope: Scope = value.try_into().map_err(bad)?;
                    if scope.reason.trim().is_empty() {
                        return Err(err(format!("`{at}.reason`: expected why only these impacts are comparable")));
                    }
                    s.first_impacts = Some(scope);
                } else {
                    let m = metric(&key, &format!("scenes.{scene}"))?;
                    let b: Bound = value.try_into().map_err(bad)?;
                    check(m, &b, &at)?;
                    s.bounds.insert(m, b);
                }
            }
            out.scenes.insert(scene, s);
        }
        Ok(out)
    }

    /// Refuses a per-scene override of a scene that is not `known` (the scenes of the suite the file belongs to
    /// and those being judged): a typo (`[scenes.bouncing-disc]`) would leave the default bounds in force without
    /// a word. `suite` says in the error where the known scenes are.
    pub fn check_scenes(&self, known: &BTreeSet<String>, suite: &str) -> Result<(), GateFileError> {
        let Some(unknown) = self.scenes.keys().find(|s| !known.contains(*s)) else { return Ok(()) };
        let hint = crate::scene::nearest(unknown, known.iter().map(String::as_str))
            .map_or(String::new(), |k| format!(", did you mean `{k}`?"));
        Err(GateFileError {
            file: self.file.clone(),
            message: format!(
                "[scenes.{unknown}]: expected the name of a scene of {suite} or of a scene given (an override of a \
                 scene that is not judged is never used){hint}"
            ),
        })
    }

    /// The agreement bound of `metric` for `scene`: the scene's own, else the default.
    pub fn bound(&self, scene: &str, metric: Metric) -> &Bound {
        self.scenes.get(scene).and_then(|s| s.bounds.get(&metric)).unwrap_or(&self.default[&metric])
    }

    /// Which impacts of `scene` count.
    pub fn scope(&self, scene: &str) -> ImpactScope {
        ImpactScope { first_impacts: self.scenes.get(scene).and_then(|s| s.first_impacts.as_ref()).map(|s| s.count) }
    }
}
