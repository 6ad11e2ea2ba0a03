//! Scenes: parsing a TOML file, validating it, and the validated model both sides consume.
//!
//! Every error names the file, the field (a dotted path such as `body.shape.p1` or `obstacles[1].direction`)
//! and what was expected.

pub mod file;
pub mod limits;

use std::fmt;
use std::path::{Path, PathBuf};

use nalgebra::{Point2, Vector2};

use crate::body::RigidBody;
use crate::geometry::shape::{is_strictly_convex_ccw, polygon_area};
use crate::geometry::{proximity, Line, LineMotion, ParabolicArc, Shape};
use crate::model::BodyState;
use crate::model::{ContactLaw, FlightMethod, FrictionModel};
pub use file::{EngineFile, Precision, SceneFile};

/// A scene that failed to load.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    /// The scene file (empty for scenes built in code).
    pub file: PathBuf,
    /// Dotted path of the offending field, or `(file)` / `(syntax)`.
    pub field: String,
    /// What was expected there.
    pub expected: String,
    /// What was found (may be empty).
    pub found: String,
    /// Line and column in the file, where known.
    pub location: Option<(usize, usize)>,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((line, col)) = self.location {
            write!(f, ":{line}:{col}")?;
        }
        write!(f, ": field `{}`: expected {}", self.field, self.expected)?;
        if !self.found.is_empty() {
            write!(f, ", found {}", self.found)?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}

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
    /// Settings of the engine side (rapier2d).
    pub engine: EngineFile,
    /// `[log] rate_hz`, if the scene sets it.
    pub log_rate_hz: Option<f64>,
}

impl Scene {
    /// Loads and validates a scene file.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError {
            file: path.to_path_buf(),
            field: "(file)".into(),
            expected: "a readable TOML scene file".into(),
            found: e.to_string(),
            location: None,
        })?;
        Scene::parse(&text, path)
    }

    /// Parses and validates scene text; `path` is used in error messages.
    pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let err = |field: String, expected: String, found: String, span| SceneError {
            file: path.to_path_buf(),
            field,
            expected,
            found,
            location: at(text, span),
        };
        let de = toml::Deserializer::parse(text)
            .map_err(|e| err("(syntax)".into(), "valid TOML".into(), e.message().trim().to_string(), e.span()))?;
        // serde would take a table written as an array (`body = [1.0, ...]`) field by field, position by
        // position, and drop what is left over: every table must be written as a table.
        if let Ok(doc) = text.parse::<toml::Table>() {
            if let Some(field) = positional_table(&doc) {
                return Err(err(
                    field,
                    "a table (`[name]` or `{ key = value, ... }`), with named fields".into(),
                    "an array".into(),
                    None,
                ));
            }
        }
        let raw: SceneFile = serde_path_to_error::deserialize(de).map_err(|e| {
            let path_str = e.path().to_string();
            let inner = e.inner();
            let msg = inner.message().to_string();
            let field = if path_str == "." { String::new() } else { path_str };
            // serde reports a missing field at its parent; name the field itself.
            let required = || ("this required field".to_string(), "nothing".to_string());
            let (field, (expected, found)) = match msg.strip_prefix("missing field `").and_then(|m| m.strip_suffix('`'))
            {
                Some(name) if field.is_empty() => (name.to_string(), required()),
                Some(name) => (format!("{field}.{name}"), required()),
                None => {
                    // serde's messages read "<what was found>, expected <what was expected>".
                    let split = match msg.split_once(", expected ") {
                        Some((found, expected)) => (expected.to_string(), found.to_string()),
                        None => (msg.clone(), String::new()),
                    };
                    (if field.is_empty() { "(top level)".into() } else { field }, split)
                }
            };
            err(field, expected, found, inner.span())
        })?;
        validate(raw, text, path)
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

/// The first field that the scene format defines as a table but the file gives as an array, if any.
fn positional_table(doc: &toml::Table) -> Option<String> {
    let is_array = |v: Option<&toml::Value>| matches!(v, Some(toml::Value::Array(_)));
    for key in ["body", "contact", "analytic", "engine", "log"] {
        if is_array(doc.get(key)) {
            return Some(key.to_string());
        }
    }
    if let Some(body) = doc.get("body").and_then(toml::Value::as_table) {
        if is_array(body.get("shape")) {
            return Some("body.shape".into());
        }
    }
    if let Some(toml::Value::Array(obstacles)) = doc.get("obstacles") {
        for (i, o) in obstacles.iter().enumerate() {
            match o {
                toml::Value::Table(t) if is_array(t.get("motion")) => return Some(format!("obstacles[{i}].motion")),
                toml::Value::Table(_) => {}
                _ => return Some(format!("obstacles[{i}]")),
            }
        }
    }
    None
}

/// Line and column (1-based) of a byte span's start.
fn at(text: &str, span: Option<std::ops::Range<usize>>) -> Option<(usize, usize)> {
    let s = span?;
    let before = &text[..s.start.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    Some((line, col))
}

fn finite_positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

fn validate(raw: SceneFile, text: &str, path: &Path) -> Result<Scene, SceneError> {
    let fail = |field: &str, expected: &str, found: String| {
        Err(SceneError {
            file: path.to_path_buf(),
            field: field.to_string(),
            expected: expected.to_string(),
            found,
            location: None,
        })
    };
    if let Err((field, expected, found)) = limits::check_name(&raw.name) {
        return fail(&field, &expected, found);
    }
    if !finite_positive(raw.duration) {
        return fail("duration", "a positive number of seconds", raw.duration.to_string());
    }
    if !raw.gravity.iter().all(|g| g.is_finite()) {
        return fail("gravity", "two finite numbers", format!("{:?}", raw.gravity));
    }
    let b = &raw.body;
    if !finite_positive(b.mass) {
        return fail("body.mass", "a positive mass in kg", b.mass.to_string());
    }
    if !finite_positive(b.inertia) {
        return fail("body.inertia", "a positive moment of inertia in kg m^2", b.inertia.to_string());
    }
    for (field, v) in [
        ("body.position", b.position.to_vec()),
        ("body.velocity", b.velocity.to_vec()),
        ("body.angle", vec![b.angle]),
        ("body.angular_velocity", vec![b.angular_velocity]),
    ] {
        if !v.iter().all(|x| x.is_finite()) {
            return fail(field, "finite numbers", format!("{v:?}"));
        }
    }
    let shape = match &b.shape {
        file::ShapeFile::Parabola { p1, p2, half_width } => {
            if !finite_positive(*p1) {
                return fail(
                    "body.shape.p1",
                    "p1 > 0 (a dome y = p2 - p1 x^2; the paper's printed p1 = -2 means p1 = 2 here)",
                    p1.to_string(),
                );
            }
            if !p2.is_finite() {
                return fail("body.shape.p2", "a finite number", p2.to_string());
            }
            if !finite_positive(*half_width) {
                return fail("body.shape.half_width", "a positive half width", half_width.to_string());
            }
            Shape::Parabola(ParabolicArc { p1: *p1, p2: *p2, half_width: *half_width })
        }
        file::ShapeFile::Circle { radius } => {
            if !finite_positive(*radius) {
                return fail("body.shape.radius", "a positive radius", radius.to_string());
            }
            Shape::Circle { radius: *radius }
        }
        file::ShapeFile::Box { half_extents } => {
            if !half_extents.iter().all(|h| finite_positive(*h)) {
                return fail("body.shape.half_extents", "two positive half extents", format!("{half_extents:?}"));
            }
            Shape::Box { half_extents: Vector2::new(half_extents[0], half_extents[1]) }
        }
        file::ShapeFile::Polygon { points } => {
            if points.len() > limits::MAX_POLYGON_POINTS {
                return fail(
                    "body.shape.points",
                    &format!("at most {} points", limits::MAX_POLYGON_POINTS),
                    points.len().to_string(),
                );
            }
            if points.len() < 3 || !points.iter().flatten().all(|x| x.is_finite()) {
                return fail("body.shape.points", "at least 3 finite points", format!("{} points", points.len()));
            }
            let mut v: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p[0], p[1])).collect();
            if polygon_area(&v) < 0.0 {
                v.reverse();
            }
            if !is_strictly_convex_ccw(&v) {
                return fail(
                    "body.shape.points",
                    "a strictly convex polygon (no reflex or collinear vertex, no self-intersection)",
                    format!("{points:?}"),
                );
            }
            Shape::Polygon { vertices: v }
        }
    };
    if let Err((field, expected, found)) = limits::check(&raw, shape.bounding_radius()) {
        return fail(&field, &expected, found);
    }
    let body = RigidBody { mass: b.mass, inertia: b.inertia, shape };
    let initial = BodyState {
        position: Point2::new(b.position[0], b.position[1]),
        angle: b.angle,
        velocity: Vector2::new(b.velocity[0], b.velocity[1]),
        omega: b.angular_velocity,
    };

    if raw.obstacles.is_empty() {
        return fail("obstacles", "at least one [[obstacles]] entry", "none".into());
    }
    let mut obstacles = Vec::new();
    for (i, o) in raw.obstacles.iter().enumerate() {
        let field = |f: &str| format!("obstacles[{i}].{f}");
        if o.name.is_empty() || raw.obstacles[..i].iter().any(|p| p.name == o.name) {
            return fail(&field("name"), "a non-empty name, unique among the obstacles", format!("{:?}", o.name));
        }
        if !o.point.iter().all(|x| x.is_finite()) {
            return fail(&field("point"), "two finite numbers", format!("{:?}", o.point));
        }
        let motion = match &o.motion {
            None => LineMotion::default(),
            Some(m) => {
                if !m.velocity.iter().all(|x| x.is_finite()) {
                    return fail(&field("motion.velocity"), "two finite numbers (m/s)", format!("{:?}", m.velocity));
                }
                for (name, v) in [("amplitude", m.amplitude), ("phase", m.phase)] {
                    if !v.is_finite() {
                        return fail(&field(&format!("motion.{name}")), "a finite number", v.to_string());
                    }
                }
                if !(m.frequency.is_finite() && m.frequency >= 0.0) {
                    return fail(&field("motion.frequency"), "a frequency >= 0 in Hz", m.frequency.to_string());
                }
                let amplitude = if m.amplitude == 0.0 {
                    Vector2::zeros()
                } else {
                    let Some(axis) = m.axis.map(|a| Vector2::new(a[0], a[1])).filter(|a| finite_positive(a.norm()))
                    else {
                        return fail(
                            &field("motion.axis"),
                            "a non-zero direction of oscillation (required with a non-zero amplitude)",
                            format!("{:?}", m.axis.map(|a| a.0)),
                        );
                    };
                    axis.normalize() * m.amplitude
                };
                LineMotion {
                    velocity: Vector2::new(m.velocity[0], m.velocity[1]),
                    amplitude,
                    frequency: m.frequency,
                    phase: m.phase,
                }
            }
        };
        let dir = Vector2::new(o.direction[0], o.direction[1]);
        let start = Point2::new(o.point[0], o.point[1]) + motion.displacement(0.0);
        let Some(line) = Line::new(&o.name, start, dir, initial.position) else {
            return fail(
                &field("direction"),
                "a non-zero direction of a line that does not pass through the body's centre of mass",
                format!("{:?}", o.direction),
            );
        };
        // The free side is decided where the line is at t = 0; `point` is the displacement-zero position.
        let line = Line { point: Point2::new(o.point[0], o.point[1]), ..line }.with_motion(motion);
        let g = proximity::gap(&body.shape, &initial, &line.at(0.0));
        if g < -1e-12 {
            return fail(
                "body.position",
                &format!("the body clear of obstacle '{}' (gap >= 0)", o.name),
                format!("a penetration of {:.6} m", -g),
            );
        }
        obstacles.push(line);
    }

    let c = &raw.contact;
    if !(0.0..=1.0).contains(&c.restitution) {
        return fail("contact.restitution", "a coefficient of restitution in [0, 1]", c.restitution.to_string());
    }
    let mu = match (c.friction, c.mu) {
        (FrictionModel::None, m) => m.unwrap_or(0.0),
        (_, None) => return fail("contact.mu", "a friction coefficient (required with friction)", "nothing".into()),
        (_, Some(m)) => m,
    };
    if !(mu.is_finite() && mu >= 0.0) {
        return fail("contact.mu", "a friction coefficient >= 0", mu.to_string());
    }
    let contact = ContactLaw {
        law: c.law,
        friction: c.friction,
        restitution: c.restitution,
        mu: if c.friction == FrictionModel::None { 0.0 } else { mu },
    };

    let a = &raw.analytic;
    let rk4_step = match (a.flight, a.rk4_step) {
        (FlightMethod::Rk4, None) => {
            return fail(
                "analytic.rk4_step",
                "a positive step in seconds (required with flight = \"rk4\")",
                "nothing".into(),
            )
        }
        (_, Some(h)) if !finite_positive(h) => {
            return fail("analytic.rk4_step", "a positive step in seconds", h.to_string())
        }
        (_, h) => h.unwrap_or(0.0),
    };
    if a.max_impacts == 0 {
        return fail("analytic.max_impacts", "at least 1", "0".into());
    }
    if !finite_positive(a.zeno_speed) {
        return fail("analytic.zeno_speed", "a positive speed in m/s", a.zeno_speed.to_string());
    }
    for (field, v) in [
        ("analytic.contact_rtol", a.contact_rtol),
        ("analytic.contact_atol", a.contact_atol),
        ("analytic.sample_interval", a.sample_interval),
    ] {
        if !finite_positive(v) {
            return fail(field, "a positive number", v.to_string());
        }
    }
    if let Some(r) = raw.log.rate_hz {
        if !finite_positive(r) {
            return fail("log.rate_hz", "a positive logging rate in samples per second", r.to_string());
        }
    }
    let e = &raw.engine;
    if !finite_positive(e.dt) {
        return fail("engine.dt", "a positive time step in seconds", e.dt.to_string());
    }
    if e.solver_iterations == 0 {
        return fail("engine.solver_iterations", "at least 1", "0".into());
    }
    if e.polygon_vertices < 3 {
        return fail("engine.polygon_vertices", "at least 3 points on the arc", e.polygon_vertices.to_string());
    }
    if !finite_positive(e.static_contact_natural_frequency) {
        return fail(
            "engine.static_contact_natural_frequency",
            "a positive frequency in Hz",
            e.static_contact_natural_frequency.to_string(),
        );
    }
    if !(e.static_contact_damping_ratio.is_finite() && e.static_contact_damping_ratio >= 0.0) {
        return fail(
            "engine.static_contact_damping_ratio",
            "a finite damping ratio >= 0",
            e.static_contact_damping_ratio.to_string(),
        );
    }
    if !finite_positive(e.stick_speed) {
        return fail("engine.stick_speed", "a positive slip speed in m/s", e.stick_speed.to_string());
    }
    if e.max_impact_steps == 0 {
        return fail("engine.max_impact_steps", "at least 1", "0".into());
    }

    Ok(Scene {
        name: raw.name.clone(),
        description: raw.description.clone(),
        source: path.to_path_buf(),
        source_text: text.to_string(),
        duration: raw.duration,
        gravity: Vector2::new(raw.gravity[0], raw.gravity[1]),
        body,
        initial,
        obstacles,
        contact,
        analytic: AnalyticSettings {
            flight: a.flight,
            rk4_step,
            max_impacts: a.max_impacts,
            zeno_speed: a.zeno_speed,
            contact_tolerance: crate::model::Tolerance { rtol: a.contact_rtol, atol: a.contact_atol },
            sample_interval: a.sample_interval,
            persistent_contact: a.persistent_contact,
        },
        engine: raw.engine.clone(),
        log_rate_hz: raw.log.rate_hz,
    })
}
