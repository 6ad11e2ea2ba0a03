//! The messages of a run log, as serde types, and their JSON schemas (`jsonschema` encoding).
//!
//! Two families:
//!
//! - `foxglove.*`: the Foxglove types that its panels recognise by schema name (3D scene, transforms, log
//!   lines). The types here follow the official definitions field for field (every field written, enums as
//!   integers); the test suite validates every message against the official schemas of `@foxglove/schemas`.
//! - `xcheck.*`: this project's numeric and event messages, flat so that a plot panel addresses each number
//!   by path (`/analytic/state.total_energy`).
//!
//! Schemas are generated from the types with `schemars` (draft 7, every subschema inlined) and then
//! simplified to the subset Foxglove's JSON-schema reader understands: one `type` per field (no `null`
//! alternatives: an absent value is an absent field), no `format`, enums as `oneOf` of integer constants.

use schemars::generate::SchemaSettings;
use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use serde::Serialize;
use serde_json::Value;

use crate::trace::ImpactRecord;

/// A point in time, `{sec, nsec}` (Foxglove's `time`). Here: simulated time since the run's start.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, JsonSchema)]
pub struct Time {
    pub sec: u32,
    pub nsec: u32,
}

impl Time {
    pub fn from_ns(ns: u64) -> Time {
        Time { sec: (ns / 1_000_000_000) as u32, nsec: (ns % 1_000_000_000) as u32 }
    }
}

/// Simulated time (s) to log time (ns), rounded to the nanosecond (negative times clamp to 0).
pub fn time_ns(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

/// A signed span of time, `{sec, nsec}` (Foxglove's `duration`); zero means "forever" for a lifetime.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, JsonSchema)]
pub struct Duration {
    pub sec: i32,
    pub nsec: u32,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, JsonSchema)]
pub struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// A point in the x-y plane (z = 0 throughout: the scenes are planar).
pub fn xy(x: f64, y: f64) -> Vector3 {
    Vector3 { x, y, z: 0.0 }
}

/// `foxglove.Quaternion`; all four components are always written (a missing `w` would read as 0).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Quaternion {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

impl Quaternion {
    /// Rotation by `angle` (rad) about the z axis.
    pub fn about_z(angle: f64) -> Quaternion {
        let (s, c) = (0.5 * angle).sin_cos();
        Quaternion { x: 0.0, y: 0.0, z: s, w: c }
    }

    pub const IDENTITY: Quaternion = Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 };
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Pose {
    pub position: Vector3,
    pub orientation: Quaternion,
}

impl Pose {
    pub fn at(position: Vector3, angle: f64) -> Pose {
        Pose { position, orientation: Quaternion::about_z(angle) }
    }

    pub const IDENTITY: Pose = Pose { position: Vector3 { x: 0.0, y: 0.0, z: 0.0 }, orientation: Quaternion::IDENTITY };
}

/// RGBA, each in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Color {
    pub r: f64,
    pub g: f64,
    pub b: f64,
    pub a: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct KeyValuePair {
    pub key: String,
    pub value: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct ArrowPrimitive {
    /// The arrow starts at the pose's position and points along its +x axis.
    pub pose: Pose,
    pub shaft_length: f64,
    pub shaft_diameter: f64,
    pub head_length: f64,
    pub head_diameter: f64,
    pub color: Color,
}

#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct CubePrimitive {
    pub pose: Pose,
    pub size: Vector3,
    pub color: Color,
}

#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct SpherePrimitive {
    pub pose: Pose,
    /// Diameters along x, y and z.
    pub size: Vector3,
    pub color: Color,
}

#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct CylinderPrimitive {
    pub pose: Pose,
    pub size: Vector3,
    pub bottom_scale: f64,
    pub top_scale: f64,
    pub color: Color,
}

/// `foxglove.LineType`: connected points.
pub const LINE_STRIP: u8 = 0;
/// `foxglove.LineType`: connected points, closed.
pub const LINE_LOOP: u8 = 1;
/// `foxglove.LineType`: each pair of points is a segment.
pub const LINE_LIST: u8 = 2;

fn line_type_schema(_: &mut SchemaGenerator) -> Schema {
    enum_schema("foxglove.LineType", &[(0, "LINE_STRIP"), (1, "LINE_LOOP"), (2, "LINE_LIST")])
}

#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct LinePrimitive {
    /// [`LINE_STRIP`], [`LINE_LOOP`] or [`LINE_LIST`].
    #[schemars(schema_with = "line_type_schema")]
    pub r#type: u8,
    pub pose: Pose,
    /// Width (m, or pixels when `scale_invariant`).
    pub thickness: f64,
    pub scale_invariant: bool,
    pub points: Vec<Vector3>,
    pub color: Color,
    /// Per-point colours (empty: `color` for all).
    pub colors: Vec<Color>,
    /// Indices into `points` (empty: all points in order).
    pub indices: Vec<u32>,
}

#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct TriangleListPrimitive {
    pub pose: Pose,
    pub points: Vec<Vector3>,
    pub color: Color,
    pub colors: Vec<Color>,
    pub indices: Vec<u32>,
}

#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct TextPrimitive {
    pub pose: Pose,
    pub billboard: bool,
    pub font_size: f64,
    pub scale_invariant: bool,
    pub color: Color,
    pub text: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct ModelPrimitive {
    pub pose: Pose,
    pub scale: Vector3,
    pub color: Color,
    pub override_color: bool,
    pub url: String,
    pub media_type: String,
    #[schemars(extend("contentEncoding" = "base64"))]
    pub data: String,
}

/// One drawn thing of a 3D scene, in frame `frame_id`.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct SceneEntity {
    pub timestamp: Time,
    pub frame_id: String,
    pub id: String,
    /// Zero: until replaced or deleted.
    pub lifetime: Duration,
    /// Follow `frame_id` as it moves (true), or stay where the frame was at `timestamp` (false).
    pub frame_locked: bool,
    pub metadata: Vec<KeyValuePair>,
    pub arrows: Vec<ArrowPrimitive>,
    pub cubes: Vec<CubePrimitive>,
    pub spheres: Vec<SpherePrimitive>,
    pub cylinders: Vec<CylinderPrimitive>,
    pub lines: Vec<LinePrimitive>,
    pub triangles: Vec<TriangleListPrimitive>,
    pub texts: Vec<TextPrimitive>,
    pub models: Vec<ModelPrimitive>,
}

impl SceneEntity {
    /// An entity with no primitives yet, lasting until replaced.
    pub fn new(ns: u64, frame_id: &str, id: &str, frame_locked: bool) -> SceneEntity {
        SceneEntity {
            timestamp: Time::from_ns(ns),
            frame_id: frame_id.to_string(),
            id: id.to_string(),
            lifetime: Duration::default(),
            frame_locked,
            metadata: Vec::new(),
            arrows: Vec::new(),
            cubes: Vec::new(),
            spheres: Vec::new(),
            cylinders: Vec::new(),
            lines: Vec::new(),
            triangles: Vec::new(),
            texts: Vec::new(),
            models: Vec::new(),
        }
    }
}

fn deletion_type_schema(_: &mut SchemaGenerator) -> Schema {
    enum_schema("foxglove.SceneEntityDeletionType", &[(0, "MATCHING_ID"), (1, "ALL")])
}

#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct SceneEntityDeletion {
    pub timestamp: Time,
    /// 0: the entity `id`; 1: all entities of the topic.
    #[schemars(schema_with = "deletion_type_schema")]
    pub r#type: u8,
    pub id: String,
}

/// `foxglove.SceneUpdate`.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct SceneUpdate {
    pub deletions: Vec<SceneEntityDeletion>,
    pub entities: Vec<SceneEntity>,
}

#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct FrameTransform<'a> {
    pub timestamp: Time,
    pub parent_frame_id: &'a str,
    pub child_frame_id: &'a str,
    pub translation: Vector3,
    pub rotation: Quaternion,
}

/// `foxglove.FrameTransforms`.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct FrameTransforms<'a> {
    pub transforms: Vec<FrameTransform<'a>>,
}

/// `foxglove.LogLevel` values.
pub const LOG_INFO: u8 = 2;
pub const LOG_WARNING: u8 = 3;

fn log_level_schema(_: &mut SchemaGenerator) -> Schema {
    enum_schema(
        "foxglove.LogLevel",
        &[(0, "UNKNOWN"), (1, "DEBUG"), (2, "INFO"), (3, "WARNING"), (4, "ERROR"), (5, "FATAL")],
    )
}

/// `foxglove.Log`: one line of the log panel.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Log<'a> {
    pub timestamp: Time,
    #[schemars(schema_with = "log_level_schema")]
    pub level: u8,
    pub message: String,
    /// The side that logged it (`analytic`, `reference`, `engine`).
    pub name: &'a str,
    pub file: &'a str,
    pub line: u32,
}

/// `xcheck.BodyState`: the body's state, energies and gaps at one instant of one side (at the log time).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct BodyState<'a> {
    /// Centre of mass (m).
    pub x: f64,
    pub y: f64,
    /// Rotation angle (rad, counter-clockwise, unwrapped).
    pub angle: f64,
    /// Centre-of-mass velocity (m/s).
    pub vx: f64,
    pub vy: f64,
    /// Angular velocity (rad/s).
    pub omega: f64,
    /// Kinetic, potential (zero at the world origin) and total mechanical energy (J).
    pub kinetic_energy: f64,
    pub potential_energy: f64,
    pub total_energy: f64,
    /// Gap `g_N` of the exact shape to each line, in scene order (m; negative: penetrating).
    pub g_n: &'a [f64],
}

/// `xcheck.Difference`: engine minus reference (the like-for-like analytic run) at one engine sample.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Difference<'a> {
    /// Centre-of-mass distance (m).
    pub position_error: f64,
    pub dx: f64,
    pub dy: f64,
    pub angle: f64,
    pub vx: f64,
    pub vy: f64,
    pub omega: f64,
    pub total_energy: f64,
    /// Gap differences, one per line in scene order.
    pub g_n: &'a [f64],
}

/// `xcheck.Contact`: one obstacle's persistent contact at one instant (the summary's contact samples).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Contact<'a> {
    pub timestamp: Time,
    pub side: &'a str,
    pub obstacle: &'a str,
    pub obstacle_index: u32,
    /// Normal force (N), friction force along the line's direction (N).
    pub normal_force: f64,
    pub tangential_force: f64,
    /// Slip velocity relative to the line (m/s).
    pub slip_velocity: f64,
    /// Cumulative friction work on this obstacle (J).
    pub friction_work: f64,
}

/// `xcheck.Impact`: one impact of one side, with the keys of the summary's impact records.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Impact<'a> {
    pub timestamp: Time,
    pub side: &'a str,
    /// Index in that side's impact list (the summary's order).
    pub index: u32,
    pub t: f64,
    pub obstacle: &'a str,
    pub obstacle_index: u32,
    pub point: [f64; 2],
    pub normal: [f64; 2],
    pub tangent: [f64; 2],
    pub g_na: f64,
    pub g_ha: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lambda_nc: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lambda_hc: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lambda_ne: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lambda_he: Option<f64>,
    pub lambda_n: f64,
    pub lambda_h: f64,
    pub g_ne: f64,
    pub g_he: f64,
    pub delta_energy: f64,
    pub delta_energy_velocities: f64,
    pub regime: &'a str,
    pub warnings: &'a [String],
    #[serde(skip_serializing_if = "Option::is_none")]
    pub feature: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub abc: Option<[f64; 3]>,
    /// Engine only: gap at the start of the impact window (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gap_start: Option<f64>,
    /// Engine only: deepest penetration in the window (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub penetration: Option<f64>,
    /// Engine only: steps in the impact window.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub window_steps: Option<u32>,
    /// Engine only: the window was cut at `max_impact_steps`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub capped: Option<bool>,
}

impl<'a> Impact<'a> {
    pub fn new(ns: u64, side: &'a str, index: usize, r: &'a ImpactRecord) -> Impact<'a> {
        Impact {
            timestamp: Time::from_ns(ns),
            side,
            index: index as u32,
            t: r.t,
            obstacle: &r.obstacle,
            obstacle_index: r.obstacle_index as u32,
            point: r.point,
            normal: r.normal,
            tangent: r.tangent,
            g_na: r.g_na,
            g_ha: r.g_ha,
            lambda_nc: r.lambda_nc,
            lambda_hc: r.lambda_hc,
            lambda_ne: r.lambda_ne,
            lambda_he: r.lambda_he,
            lambda_n: r.lambda_n,
            lambda_h: r.lambda_h,
            g_ne: r.g_ne,
            g_he: r.g_he,
            delta_energy: r.delta_energy,
            delta_energy_velocities: r.delta_energy_velocities,
            regime: &r.regime,
            warnings: &r.warnings,
            feature: r.feature.as_deref(),
            abc: r.abc,
            gap_start: None,
            penetration: None,
            window_steps: None,
            capped: None,
        }
    }
}

/// Schema names, as written in the file and matched by Foxglove's panels.
pub mod names {
    pub const SCENE_UPDATE: &str = "foxglove.SceneUpdate";
    pub const FRAME_TRANSFORMS: &str = "foxglove.FrameTransforms";
    pub const LOG: &str = "foxglove.Log";
    pub const BODY_STATE: &str = "xcheck.BodyState";
    pub const DIFFERENCE: &str = "xcheck.Difference";
    pub const IMPACT: &str = "xcheck.Impact";
    pub const CONTACT: &str = "xcheck.Contact";
}

/// The JSON schema of each schema name, as written into the file (compact JSON). Generated once per process.
pub fn schema_json(name: &str) -> Option<&'static str> {
    static SCHEMAS: std::sync::OnceLock<Vec<(&'static str, String)>> = std::sync::OnceLock::new();
    let all = SCHEMAS.get_or_init(|| ALL.iter().map(|n| (*n, generate_named(n).expect("known schema"))).collect());
    all.iter().find(|(n, _)| *n == name).map(|(_, s)| s.as_str())
}

fn generate_named(name: &str) -> Option<String> {
    let v = match name {
        names::SCENE_UPDATE => generate::<SceneUpdate>(name),
        names::FRAME_TRANSFORMS => generate::<FrameTransforms>(name),
        names::LOG => generate::<Log>(name),
        names::BODY_STATE => generate::<BodyState>(name),
        names::DIFFERENCE => generate::<Difference>(name),
        names::IMPACT => generate::<Impact>(name),
        names::CONTACT => generate::<Contact>(name),
        _ => return None,
    };
    Some(serde_json::to_string(&v).expect("a schema serializes"))
}

/// Every schema name [`schema_json`] knows.
pub const ALL: [&str; 7] = [
    names::SCENE_UPDATE,
    names::FRAME_TRANSFORMS,
    names::LOG,
    names::BODY_STATE,
    names::DIFFERENCE,
    names::IMPACT,
    names::CONTACT,
];

fn generate<T: JsonSchema>(name: &str) -> Value {
    let settings = SchemaSettings::draft07().for_serialize().with(|s| s.inline_subschemas = true);
    let mut v = settings.into_generator().into_root_schema_for::<T>().to_value();
    simplify(&mut v);
    if let Value::Object(m) = &mut v {
        m.insert("title".into(), Value::String(name.to_string()));
    }
    v
}

/// Rewrites a generated schema into the subset Foxglove reads: no `format` annotations, and a nullable
/// `type: [T, "null"]` becomes `type: T` (such fields are left out of a message rather than written as null).
fn simplify(v: &mut Value) {
    match v {
        Value::Object(m) => {
            m.remove("format");
            if let Some(Value::Array(types)) = m.get("type") {
                let non_null: Vec<Value> = types.iter().filter(|t| t.as_str() != Some("null")).cloned().collect();
                if non_null.len() == 1 {
                    m.insert("type".into(), non_null[0].clone());
                }
            }
            for (_, child) in m.iter_mut() {
                simplify(child);
            }
        }
        Value::Array(a) => a.iter_mut().for_each(simplify),
        _ => {}
    }
}

/// An integer enum as Foxglove's own schemas write it: `oneOf` integer constants with titles.
fn enum_schema(title: &str, values: &[(u8, &str)]) -> Schema {
    let alternatives: Vec<Value> =
        values.iter().map(|(v, name)| serde_json::json!({ "title": name, "const": v })).collect();
    json_schema!({ "title": title, "oneOf": alternatives })
}

/// Checks that a schema uses only what Foxglove's JSON-schema reader accepts: an object at the root, and for
/// every field a single `type` among boolean, string, number, integer, object, array (arrays with a single
/// item `type`), or a `oneOf` of numeric constants; no `$ref`. Returns the offending paths.
pub fn foxglove_readable(schema: &Value) -> Vec<String> {
    let mut problems = Vec::new();
    check_object(schema, "", &mut problems);
    problems
}

fn check_object(schema: &Value, path: &str, problems: &mut Vec<String>) {
    if schema.get("type").and_then(Value::as_str) != Some("object") {
        problems.push(format!("{path}: not `type: object`"));
        return;
    }
    let Some(props) = schema.get("properties").and_then(Value::as_object) else {
        problems.push(format!("{path}: object without properties"));
        return;
    };
    for (name, field) in props {
        let p = format!("{path}.{name}");
        if field.get("$ref").is_some() {
            problems.push(format!("{p}: $ref"));
            continue;
        }
        if let Some(alts) = field.get("oneOf").and_then(Value::as_array) {
            if !alts.iter().all(|a| a.get("const").is_some_and(Value::is_number)) {
                problems.push(format!("{p}: oneOf with non-numeric alternatives"));
            }
            continue;
        }
        match field.get("type").and_then(Value::as_str) {
            Some("boolean" | "string" | "number" | "integer") => {}
            Some("object") => check_object(field, &p, problems),
            Some("array") => {
                let items = field.get("items").cloned().unwrap_or(Value::Null);
                match items.get("type").and_then(Value::as_str) {
                    Some("boolean" | "string" | "number" | "integer") => {}
                    Some("object") => check_object(&items, &format!("{p}[]"), problems),
                    other => problems.push(format!("{p}[]: item type {other:?}")),
                }
            }
            _ => problems.push(format!("{p}: type {:?}", field.get("type"))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_schema_is_readable_by_foxglove() {
        for name in ALL {
            let v: Value = serde_json::from_str(schema_json(name).unwrap()).unwrap();
            assert_eq!(v["title"], name);
            let problems = foxglove_readable(&v);
            assert!(problems.is_empty(), "{name}: {problems:?}");
        }
    }

    #[test]
    fn optional_fields_are_not_required() {
        let v: Value = serde_json::from_str(schema_json(names::IMPACT).unwrap()).unwrap();
        let required: Vec<&str> = v["required"].as_array().unwrap().iter().filter_map(Value::as_str).collect();
        assert!(required.contains(&"lambda_n"));
        assert!(!required.contains(&"lambda_nc") && !required.contains(&"gap_start"));
        assert_eq!(v["properties"]["lambda_nc"]["type"], "number");
    }

    #[test]
    fn time_and_rotation() {
        assert_eq!(Time::from_ns(time_ns(1.25)), Time { sec: 1, nsec: 250_000_000 });
        let q = Quaternion::about_z(std::f64::consts::PI);
        assert!(q.z > 0.999_999 && q.w.abs() < 1e-12);
    }
}
