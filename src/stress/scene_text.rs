//! Scenes as TOML text: every scene the stress run uses is built as a [`SceneFile`], written as TOML and parsed
//! back with [`Scene::parse`], so each one is a valid scene file that `xcheck run` reproduces exactly.

use std::path::Path;

use crate::model::{FrictionModel, ImpactLaw};
use crate::scene::file::{AnalyticFile, BodyFile, ContactFile, ObstacleFile, ObstacleKind, Pair, ShapeFile};
use crate::scene::{EngineFile, Scene, SceneError, SceneFile};

/// A scene file with one body and no obstacle yet, default analytic and engine settings, except that the
/// analytic side stops at an accumulation of impacts (`persistent_contact = false`): the stress invariants are
/// those of flight and impacts; persistent contact has its own closed-form tests (tests/it/persistent_contact.rs).
pub fn scene_file(name: &str, description: &str, duration: f64, gravity: [f64; 2], body: BodyFile) -> SceneFile {
    SceneFile {
        name: name.to_string(),
        description: description.to_string(),
        paper: None,
        duration,
        gravity: Pair(gravity),
        body,
        obstacles: Vec::new(),
        contact: contact(ImpactLaw::Newton, FrictionModel::None, 1.0, None),
        analytic: AnalyticFile { persistent_contact: false, ..AnalyticFile::default() },
        engine: EngineFile::default(),
        log: Default::default(),
    }
}

/// The body table.
pub fn body(
    mass: f64,
    inertia: f64,
    position: [f64; 2],
    angle: f64,
    velocity: [f64; 2],
    angular_velocity: f64,
    shape: ShapeFile,
) -> BodyFile {
    BodyFile { mass, inertia, position: Pair(position), angle, velocity: Pair(velocity), angular_velocity, shape }
}

/// An `[[obstacles]]` line.
pub fn line(name: &str, point: [f64; 2], direction: [f64; 2]) -> ObstacleFile {
    ObstacleFile {
        name: name.to_string(),
        kind: ObstacleKind::Line,
        point: Pair(point),
        direction: Pair(direction),
        motion: None,
    }
}

/// The `[contact]` table.
pub fn contact(law: ImpactLaw, friction: FrictionModel, restitution: f64, mu: Option<f64>) -> ContactFile {
    ContactFile { law, friction, restitution, mu }
}

/// The scene as TOML, after `# `-prefixed header lines (what made it, how to rerun it).
pub fn to_toml(file: &SceneFile, header: &str) -> String {
    let body = toml::to_string(file).expect("a scene file serializes as TOML");
    let mut out = String::new();
    for l in header.lines() {
        out.push_str("# ");
        out.push_str(l);
        out.push('\n');
    }
    out.push_str(&body);
    out
}

/// Parses scene text named `<name>.toml` in error messages.
pub fn parse(text: &str, name: &str) -> Result<Scene, SceneError> {
    Scene::parse(text, Path::new(&format!("{name}.toml")))
}

/// Writes and parses a scene file: the text and the validated scene.
pub fn build(file: &SceneFile, header: &str) -> Result<(String, Scene), SceneError> {
    let text = to_toml(file, header);
    let scene = parse(&text, &file.name)?;
    Ok((text, scene))
}
