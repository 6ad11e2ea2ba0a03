//! Scenes: parsing a TOML file, validating it, and the validated model both sides consume.
//!
//! Every error names the file, the field (a dotted path such as `body.shape.p1` or `obstacles[1].direction`)
//! and what was expected.

mod errors;
pub(crate) mod file;
mod former;
pub mod limits;
pub mod schema;
mod serde_message;
mod structure;
pub mod template;
mod validate;

#[cfg(test)]
pub(crate) mod testing;

use std::path::{Path, PathBuf};

use nalgebra::Vector2;

use crate::body::RigidBody;
use crate::geometry::Line;
use crate::model::BodyState;
use crate::model::{ContactLaw, FlightMethod};
use errors::Place;
pub use errors::{Omitted, SceneError, SceneErrors, MAX_SHOWN_PER_KIND};
pub use file::{EngineFile, SceneFile, ShapeFile};
pub use former::SceneNote;
use serde_message::Said;
pub use structure::nearest;

/// Settings of the analytic side, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct AnalyticSettings {
    /// How flight between impacts is integrated.
    pub flight: FlightMethod,
    /// RK4 step (s), with `flight = rk4`.
    pub rk4_step: f64,
    /// The run stops after this many impacts.
    pub max_impacts: usize,
    /// Impacts accumulate (Zeno) when the post-impact normal velocity falls below this (m/s).
    pub zeno_speed: f64,
    /// Integrator tolerance in persistent contact.
    pub contact_tolerance: crate::model::Tolerance,
    /// Interval of contact-force samples (s).
    pub sample_interval: f64,
    /// Go on in persistent contact after an accumulation (else stop there).
    pub persistent_contact: bool,
}

/// A validated scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Scene name; also the name of its output folder.
    pub name: String,
    /// Free text shown in reports.
    pub description: String,
    /// The paper's table this scene is an example of (`paper`), if it is one.
    pub paper: Option<String>,
    /// Where it was loaded from (empty for scenes built in code).
    pub source: PathBuf,
    /// The file's text, for hashing and attachment.
    pub source_text: String,
    /// Simulated time (s).
    pub duration: f64,
    /// Gravity vector (m/s^2).
    pub gravity: Vector2<f64>,
    /// Mass, inertia and shape of the moving body.
    pub body: RigidBody,
    /// The body's state at `t = 0`.
    pub initial: BodyState,
    /// The obstacles (lines), in file order: indices into this list name them everywhere.
    pub obstacles: Vec<Line>,
    /// The scene's own contact law: impact law, friction model, `e` and `mu`.
    pub contact: ContactLaw,
    /// Settings of the analytic side.
    pub analytic: AnalyticSettings,
    /// Settings of the engines: those they share and each one's own.
    pub engine: EngineFile,
    /// `[log] rate_hz`, if the scene sets it.
    pub log_rate_hz: Option<f64>,
    /// What the file should change though it loads (a key of a former layout).
    pub notes: Vec<SceneNote>,
}

impl Scene {
    /// Loads and validates a scene file.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        Scene::load_checked(path).map_err(SceneErrors::first)
    }

    /// Loads and validates a scene file, returning every error found ([`Scene::check`]).
    pub fn load_checked(path: &Path) -> Result<Scene, SceneErrors> {
        let text = crate::files::read_text(path, crate::files::MAX_SCENE_BYTES).map_err(|e| SceneError {
            file: path.to_path_buf(),
            field: "(file)".into(),
            expected: "a readable TOML scene file".into(),
            found: e.to_string(),
            location: None,
        })?;
        Scene::check(&text, path)
    }

    /// Parses and validates scene text; `path` is used in error messages. The first error of [`Scene::check`].
    pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
        Scene::check(text, path).map_err(SceneErrors::first)
    }

    /// Parses and validates scene text, returning every error found (at least one on failure; of each kind the
    /// first [`MAX_SHOWN_PER_KIND`], the others counted): a syntax error alone; else every structural error
    /// (unknown, missing or mistyped fields, static ranges: see [`schema`]); else every field outside its static
    /// range; else the first error of each section's checks that depend on other fields. Linear in the size of
    /// the text (each error is placed by a binary search over the line starts, found once).
    pub fn check(text: &str, path: &Path) -> Result<Scene, SceneErrors> {
        let place = Place::new(path, text);
        let de = toml::Deserializer::parse(text).map_err(|e| {
            place.error(("(syntax)".into(), "valid TOML".into(), e.message().trim().to_string()), e.span())
        })?;
        // The schema's checks first: they see every field at once (serde stops at the first), and a table
        // written as an array (`body = [1.0, ...]`, which serde would read position by position) is a type error.
        if let Ok(table) = text.parse::<toml::Table>() {
            let structural = structure::errors(text, &table);
            if !structural.is_empty() {
                let (kept, omitted) = errors::bounded(structural, |e| errors::kind(&e.field, e.unknown));
                let errors = kept.into_iter().map(|e| place.error((e.field, e.expected, e.found), e.span)).collect();
                return Err(SceneErrors { errors, omitted });
            }
        }
        let raw = Scene::from_toml(de, text, &place)?;
        validate::validate(raw, text, &place)
    }

    fn from_toml(de: toml::Deserializer<'_>, text: &str, place: &Place<'_>) -> Result<SceneFile, SceneError> {
        let err = |field, expected, found, span| place.error((field, expected, found), span);
        let raw: SceneFile = serde_path_to_error::deserialize(de).map_err(|e| {
            let path_str = e.path().to_string();
            let inner = e.inner();
            let msg = inner.message();
            let field = if path_str == "." { String::new() } else { path_str };
            let at_top = |field: String| if field.is_empty() { "(top level)".into() } else { field };
            let (field, expected, found) = match serde_message::said(msg) {
                // serde reports a missing field at its parent; name the field itself.
                Said::Missing(name) if field.is_empty() => {
                    (name.to_string(), "this required field".into(), "nothing".into())
                }
                Said::Missing(name) => (format!("{field}.{name}"), "this required field".into(), "nothing".into()),
                Said::Mismatch { found, expected } => (at_top(field), expected.to_string(), found.to_string()),
                Said::Overflow => (
                    at_top(field),
                    "an f64 number (magnitude at most 1.8e308)".to_string(),
                    inner.span().and_then(|s| text.get(s)).unwrap_or(msg).trim().to_string(),
                ),
                Said::Other(msg) => (at_top(field), msg.to_string(), String::new()),
            };
            err(field, expected, found, inner.span())
        })?;
        Ok(raw)
    }

    /// The body's initial generalized state.
    pub fn initial_state(&self) -> BodyState {
        self.initial
    }

    /// True when the analytic side uses closed-form flight (persistent contact needs it).
    pub fn flight_closed_form(&self) -> bool {
        self.analytic.flight == FlightMethod::ClosedForm
    }

    /// SHA-256 of the scene file's text, hex.
    pub fn source_hash(&self) -> String {
        use sha2::{Digest, Sha256};
        Sha256::digest(self.source_text.as_bytes()).iter().map(|b| format!("{b:02x}")).collect()
    }
}
