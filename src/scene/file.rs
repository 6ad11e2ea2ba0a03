//! The scene file format (TOML) as serde types. Unknown fields are rejected everywhere.
//!
//! These types mirror the file; [`super::Scene`] is the validated model the rest of the harness uses.

use crate::engine_settings::{OwnSettings, Value};
use crate::model::{EngineId, Precision};
use serde::{Deserialize, Serialize};
use std::ops::Deref;

use crate::model::{FlightMethod, FrictionModel, ImpactLaw};

/// Two numbers, `[x, y]`. A plain `[f64; 2]` would let a TOML array of three numbers through (the extra
/// one silently dropped), so the length is checked.
#[derive(Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<f64>", into = "Vec<f64>")]
pub struct Pair(pub [f64; 2]);

/// Two numbers.
impl schemars::JsonSchema for Pair {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Pair".into()
    }
    // Each pair in its place: the fields' ranges differ (a position's, a velocity's).
    fn inline_schema() -> bool {
        true
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "type": "array",
            "items": { "type": "number" },
            "minItems": 2,
            "maxItems": 2,
            "description": "Two numbers, [x, y]."
        })
    }
}

/// As written in a file: `[x, y]`.
impl std::fmt::Debug for Pair {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl TryFrom<Vec<f64>> for Pair {
    type Error = String;
    fn try_from(v: Vec<f64>) -> Result<Self, String> {
        match v[..] {
            [x, y] => Ok(Pair([x, y])),
            _ => Err(format!("an array of 2 numbers, found {} numbers", v.len())),
        }
    }
}

impl From<Pair> for Vec<f64> {
    fn from(p: Pair) -> Self {
        p.0.to_vec()
    }
}

impl Deref for Pair {
    type Target = [f64; 2];
    fn deref(&self) -> &[f64; 2] {
        &self.0
    }
}

/// A whole scene file.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Scene name; also the name of its output folder (letters, digits, `-`, `_`, `.`).
    pub name: String,
    /// Free text shown in reports.
    #[serde(default)]
    pub description: String,
    /// The table of the paper (*Simulation of impact between rigid elements*, section 4) this scene is an example
    /// of, e.g. `Table 2`: its gap and energy figures are then captioned as the paper's figure 3. Absent for every
    /// other scene.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paper: Option<String>,
    /// Simulated time (s).
    pub duration: f64,
    /// Gravity vector (m/s^2).
    #[serde(default = "default_gravity")]
    pub gravity: Pair,
    /// The moving body: mass, inertia, initial state, shape.
    pub body: BodyFile,
    /// The obstacles (lines) the body can hit, at least one.
    #[schemars(length(min = 1))]
    pub obstacles: Vec<ObstacleFile>,
    /// The contact law.
    pub contact: ContactFile,
    /// Settings of the analytic side (defaults when absent).
    #[serde(default)]
    pub analytic: AnalyticFile,
    /// Settings of the engine side (defaults when absent).
    #[serde(default)]
    pub engine: EngineFile,
    /// Settings of the MCAP log (defaults when absent).
    #[serde(default)]
    pub log: LogFile,
}

/// Settings of the MCAP log (`run.mcap`).
#[derive(Clone, Debug, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LogFile {
    /// Samples per simulated second; the CLI's `--log-rate` overrides it; default 1000.
    pub rate_hz: Option<f64>,
}

fn default_gravity() -> Pair {
    Pair([0.0, -9.81])
}

fn zero_pair() -> Pair {
    Pair([0.0, 0.0])
}

/// The moving body.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodyFile {
    /// Mass (kg), > 0.
    pub mass: f64,
    /// Moment of inertia about the centre of mass (kg m^2), > 0.
    pub inertia: f64,
    /// Centre of mass, world frame (m).
    pub position: Pair,
    /// Initial angle (rad).
    #[serde(default)]
    pub angle: f64,
    /// Initial centre-of-mass velocity (m/s).
    #[serde(default = "zero_pair")]
    pub velocity: Pair,
    /// Initial angular velocity (rad/s).
    #[serde(default)]
    pub angular_velocity: f64,
    /// Shape in the body frame, origin at the centre of mass.
    pub shape: ShapeFile,
}

/// Shape in the body frame, origin at the centre of mass.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum ShapeFile {
    /// `y_b = p2 - p1 x_b^2`, `|x_b| <= half_width`, closed by its chord; `p1 > 0`.
    Parabola {
        /// Curvature coefficient (1/m), > 0.
        p1: f64,
        /// Height of the apex above the centre of mass (m).
        p2: f64,
        /// Half width of the arc (m).
        half_width: f64,
    },
    /// A disk centred on the centre of mass.
    Circle {
        /// Radius (m), > 0.
        radius: f64,
    },
    /// A box centred on the centre of mass, axis-aligned in the body frame.
    Box {
        /// Half extents `[hx, hy]` (m), > 0.
        half_extents: [f64; 2],
    },
    /// Convex, at least 3 points, either orientation.
    Polygon {
        /// Vertices, body frame (m).
        points: Vec<[f64; 2]>,
    },
}

/// A fixed obstacle.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ObstacleFile {
    /// Obstacle name, unique in the scene (reported in impacts and contacts).
    pub name: String,
    /// What the obstacle is (only `line`).
    pub kind: ObstacleKind,
    /// A point on the line (m).
    pub point: Pair,
    /// Direction of the line; also the positive tangential direction `H`.
    pub direction: Pair,
    /// Prescribed motion; the line is fixed without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionFile>,
}

/// A prescribed translation of a line: `point(t) = point + velocity t + amplitude axis sin(2 pi frequency t + phase)`.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MotionFile {
    /// Constant drift velocity (m/s).
    #[serde(default = "zero_pair")]
    pub velocity: Pair,
    /// Direction of the oscillation (normalised here); required with a non-zero `amplitude`.
    pub axis: Option<Pair>,
    /// Amplitude of the oscillation along `axis` (m).
    #[serde(default)]
    pub amplitude: f64,
    /// Frequency of the oscillation (Hz).
    #[serde(default)]
    pub frequency: f64,
    /// Phase at t = 0 (rad).
    #[serde(default)]
    pub phase: f64,
}

/// Kind of obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum ObstacleKind {
    /// An infinite fixed straight line.
    Line,
}

/// The contact law.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContactFile {
    /// Impact law: `newton`, `poisson` or `stronge`.
    pub law: ImpactLaw,
    /// Friction model: `none`, `adherence`, `sliding` or `coulomb`.
    pub friction: FrictionModel,
    /// Coefficient of restitution in [0, 1].
    pub restitution: f64,
    /// Friction coefficient >= 0; required unless `friction = "none"`.
    pub mu: Option<f64>,
}

/// Settings of the analytic side.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AnalyticFile {
    /// `closed-form` (exact, default) or `rk4` (the paper's method, for comparison).
    #[serde(default = "default_flight")]
    pub flight: FlightMethod,
    /// RK4 step (s); required with `flight = "rk4"`.
    pub rk4_step: Option<f64>,
    /// The run stops after this many impacts.
    #[serde(default = "default_max_impacts")]
    pub max_impacts: usize,
    /// Impacts accumulate when the post-impact normal velocity falls below this (m/s).
    #[serde(default = "default_zeno_speed")]
    pub zeno_speed: f64,
    /// Relative tolerance of the integrator in persistent contact (Dormand-Prince 8(5,3), per step).
    #[serde(default = "default_contact_rtol")]
    pub contact_rtol: f64,
    /// Absolute tolerance of the integrator in persistent contact (m, rad, m/s, rad/s, J); default 1e-12, or
    /// 1e-14 of the body's size (bounding radius) for a body larger than 100 m: a fixed 1e-12 is finer than f64
    /// resolves on the coordinates of a larger body (and refused every body larger than 100 m).
    pub contact_atol: Option<f64>,
    /// After an accumulation of impacts or a touch at zero normal speed, go on in persistent contact (default);
    /// `false` ends the run there with `accumulation`, as a flight-only model.
    #[serde(default = "default_true")]
    pub persistent_contact: bool,
    /// Interval of the contact-force samples in persistent contact (s).
    #[serde(default = "default_sample_interval")]
    pub sample_interval: f64,
}

fn default_flight() -> FlightMethod {
    FlightMethod::ClosedForm
}
fn default_max_impacts() -> usize {
    10_000
}
fn default_zeno_speed() -> f64 {
    1e-6
}
fn default_true() -> bool {
    true
}
fn default_contact_rtol() -> f64 {
    1e-11
}
fn default_sample_interval() -> f64 {
    1e-3
}

impl AnalyticFile {
    /// The integrator's absolute tolerance for a body of size (bounding radius) `reach`: the file's, else the
    /// default (see [`super::limits::CONTACT_ATOL_FIXED_UP_TO`]).
    pub fn contact_atol_for(&self, reach: f64) -> f64 {
        use super::limits::{CONTACT_ATOL_FIXED_UP_TO, CONTACT_RTOL};
        self.contact_atol.unwrap_or(if reach <= CONTACT_ATOL_FIXED_UP_TO { 1e-12 } else { CONTACT_RTOL.0 * reach })
    }
}

impl Default for AnalyticFile {
    fn default() -> Self {
        AnalyticFile {
            flight: default_flight(),
            rk4_step: None,
            max_impacts: default_max_impacts(),
            zeno_speed: default_zeno_speed(),
            contact_rtol: default_contact_rtol(),
            contact_atol: None,
            sample_interval: default_sample_interval(),
            persistent_contact: true,
        }
    }
}

/// Settings every engine shares (`[engine]`), and each engine's own (`[engine.<engine>]`, see
/// [`crate::engine_settings`]).
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EngineFile {
    /// Time step of every engine (s); rapier's `IntegrationParameters::dt` (its default is 1/60 s), Box2D's
    /// `b2World_Step` time step. 1 ms here: a thousandth of the scenes' flights.
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Points sampled on the parabolic arc, end points included (the polygon is closed by the chord).
    #[serde(default = "default_vertices")]
    pub polygon_vertices: usize,
    /// Longest impact window (steps): a run of consecutive steps with contact impulse on one obstacle longer
    /// than this is cut there and reported as persistent contact (see `engine::detect` and `engine::contact`).
    #[serde(default = "default_max_impact_steps")]
    pub max_impact_steps: usize,
    /// A closed contact whose slip speed is below this sticks, in the engine's contact phases (m/s).
    #[serde(default = "default_stick_speed")]
    pub stick_speed: f64,
    /// The engines the scene applies to (default: every engine); `--engines` chooses among them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engines: Option<Vec<EngineId>>,
    /// Each engine's own settings: `[engine.rapier2d]`, `[engine.box2d]`.
    #[serde(flatten)]
    pub own: OwnSettings,
    /// Deprecated: `[engine.rapier2d] solver_iterations` (the layout before per-engine tables).
    #[serde(default, skip_serializing)]
    #[schemars(extend("deprecated" = true))]
    #[serde(rename = "solver_iterations")]
    pub former_solver_iterations: Option<usize>,
    /// Deprecated: `[engine.rapier2d] precision`.
    #[serde(default, skip_serializing)]
    #[schemars(extend("deprecated" = true))]
    #[serde(rename = "precision")]
    pub former_precision: Option<Precision>,
    /// Deprecated: `[engine.rapier2d] ccd` and `[engine.box2d] ccd`.
    #[serde(default, skip_serializing)]
    #[schemars(extend("deprecated" = true))]
    #[serde(rename = "ccd")]
    pub former_ccd: Option<bool>,
    /// Deprecated: `[engine.rapier2d] static_contact_natural_frequency`.
    #[serde(default, skip_serializing)]
    #[schemars(extend("deprecated" = true))]
    #[serde(rename = "static_contact_natural_frequency")]
    pub former_static_contact_natural_frequency: Option<f64>,
    /// Deprecated: `[engine.rapier2d] static_contact_damping_ratio`.
    #[serde(default, skip_serializing)]
    #[schemars(extend("deprecated" = true))]
    #[serde(rename = "static_contact_damping_ratio")]
    pub former_static_contact_damping_ratio: Option<f64>,
}

impl EngineFile {
    /// Whether the scene is to be run in engine `id`.
    pub fn applies_to(&self, id: EngineId) -> bool {
        self.engines.as_ref().is_none_or(|list| list.contains(&id))
    }

    /// The `[engine]` keys of the layout before per-engine tables that the file sets, with their values.
    pub fn former_keys(&self) -> Vec<(&'static str, Value)> {
        let mut v = Vec::new();
        let mut put = |k, x: Option<Value>| v.extend(x.map(|x| (k, x)));
        put("solver_iterations", self.former_solver_iterations.map(Value::Count));
        put("precision", self.former_precision.map(Value::Precision));
        put("ccd", self.former_ccd.map(Value::Flag));
        put("static_contact_natural_frequency", self.former_static_contact_natural_frequency.map(Value::Real));
        put("static_contact_damping_ratio", self.former_static_contact_damping_ratio.map(Value::Real));
        v
    }
}

fn default_dt() -> f64 {
    1.0 / 1000.0
}
fn default_vertices() -> usize {
    64
}
fn default_max_impact_steps() -> usize {
    50
}
fn default_stick_speed() -> f64 {
    1e-3
}

impl Default for EngineFile {
    fn default() -> Self {
        EngineFile {
            dt: default_dt(),
            polygon_vertices: default_vertices(),
            max_impact_steps: default_max_impact_steps(),
            stick_speed: default_stick_speed(),
            engines: None,
            own: OwnSettings::default(),
            former_solver_iterations: None,
            former_precision: None,
            former_ccd: None,
            former_static_contact_natural_frequency: None,
            former_static_contact_damping_ratio: None,
        }
    }
}
