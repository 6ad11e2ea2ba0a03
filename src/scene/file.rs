//! The scene file format (TOML) as serde types. Unknown fields are rejected everywhere.
//!
//! These types mirror the file; [`super::Scene`] is the validated model the rest of the harness uses.

use crate::model::EngineId;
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

/// Floating-point precision of the engine build used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// `f32`: the `rapier2d` crate.
    F32,
    /// `f64`: the `rapier2d-f64` crate.
    F64,
}

/// Settings of the engine side (rapier2d). Defaults are rapier's own where rapier has one.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EngineFile {
    /// Time step (s); `IntegrationParameters::dt` (rapier's default is 1/60 s; 1 ms here).
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// `IntegrationParameters::num_solver_iterations`: substeps per step (rapier's default is 4; 8 here).
    #[serde(default = "default_iterations")]
    pub solver_iterations: usize,
    /// Points sampled on the parabolic arc, end points included (the polygon is closed by the chord).
    #[serde(default = "default_vertices")]
    pub polygon_vertices: usize,
    /// Which build runs the scene: `rapier2d` (`f32`) or `rapier2d-f64` (`f64`, default).
    #[serde(default = "default_precision")]
    pub precision: Precision,
    /// Full ("bullet") continuous collision detection on the body (`RigidBodyBuilder::ccd_enabled`); fast
    /// bodies are swept against fixed colliders even without it.
    #[serde(default)]
    pub ccd: bool,
    /// `IntegrationParameters::static_contact_softness.natural_frequency` (Hz): stiffness of the soft contact
    /// constraint against a fixed collider (every contact here; contacts with moving lines, which rapier would
    /// give its `contact_softness`, get the same values). rapier's default: 60 Hz.
    #[serde(default = "default_softness_hz")]
    pub static_contact_natural_frequency: f64,
    /// `IntegrationParameters::static_contact_softness.damping_ratio`. rapier's default: 10.
    #[serde(default = "default_damping_ratio")]
    pub static_contact_damping_ratio: f64,
    /// Longest impact window (steps): a run of consecutive steps with contact impulse on one obstacle longer
    /// than this is cut there and reported as persistent contact (see `engine::detect` and `engine::contact`).
    #[serde(default = "default_max_impact_steps")]
    pub max_impact_steps: usize,
    /// A closed contact whose slip speed is below this sticks, in the engine's contact phases (m/s).
    #[serde(default = "default_stick_speed")]
    pub stick_speed: f64,
    /// Settings of the Box2D v3 engine (`[engine.box2d]`); the shared `dt`, `polygon_vertices`,
    /// `max_impact_steps` and `stick_speed` above apply to it too.
    #[serde(default)]
    pub box2d: Box2dFile,
    /// The engines the scene applies to (default: every engine); `--engines` chooses among them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engines: Option<Vec<EngineId>>,
}

impl EngineFile {
    /// Whether the scene is to be run in engine `id`.
    pub fn applies_to(&self, id: EngineId) -> bool {
        self.engines.as_ref().is_none_or(|list| list.contains(&id))
    }
}

/// Settings of the Box2D v3 engine (`[engine.box2d]`). Defaults are Box2D's own (`b2DefaultWorldDef`, the
/// 4 sub-steps its samples use): they are the engine as shipped, and none of them is something the scene asks
/// for differently (the settings the scene does ask for, such as bouncing at any speed, are fixed by the
/// adapter, see `engine::box2d`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Box2dFile {
    /// Sub-steps per step (`b2World_Step`'s `subStepCount`; Box2D recommends 4).
    #[serde(default = "default_substeps")]
    pub substeps: usize,
    /// `b2WorldDef::contactHertz` (Hz): stiffness of the soft contact. Box2D gives contacts with a static body
    /// (every fixed line) twice this, and caps it at a quarter (static) or an eighth of the sub-step rate
    /// (`b2World_Step`, physics_world.c). Box2D's default: 30 Hz.
    #[serde(default = "default_contact_hertz")]
    pub contact_hertz: f64,
    /// `b2WorldDef::contactDampingRatio` (non-dimensional). Box2D's default: 10.
    #[serde(default = "default_box2d_damping_ratio")]
    pub damping_ratio: f64,
    /// `b2WorldDef::contactSpeed` (m/s): the largest speed at which the solver pushes an overlap apart
    /// (`contactPushMaxVelocity` in Box2D 3.0). Box2D's default: 3 m/s.
    #[serde(default = "default_push_out_speed")]
    pub push_out_speed: f64,
}

fn default_substeps() -> usize {
    4
}
fn default_contact_hertz() -> f64 {
    30.0
}
fn default_box2d_damping_ratio() -> f64 {
    10.0
}
fn default_push_out_speed() -> f64 {
    3.0
}

impl Default for Box2dFile {
    fn default() -> Self {
        Box2dFile {
            substeps: default_substeps(),
            contact_hertz: default_contact_hertz(),
            damping_ratio: default_box2d_damping_ratio(),
            push_out_speed: default_push_out_speed(),
        }
    }
}

fn default_dt() -> f64 {
    1.0 / 1000.0
}
fn default_iterations() -> usize {
    8
}
fn default_vertices() -> usize {
    64
}
fn default_precision() -> Precision {
    Precision::F64
}
fn default_softness_hz() -> f64 {
    60.0
}
fn default_damping_ratio() -> f64 {
    10.0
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
            solver_iterations: default_iterations(),
            polygon_vertices: default_vertices(),
            precision: default_precision(),
            ccd: false,
            static_contact_natural_frequency: default_softness_hz(),
            static_contact_damping_ratio: default_damping_ratio(),
            max_impact_steps: default_max_impact_steps(),
            stick_speed: default_stick_speed(),
            box2d: Box2dFile::default(),
            engines: None,
        }
    }
}
