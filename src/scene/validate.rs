//! Scene validation: from the file's serde types to the model both sides consume, one section at a time. Each
//! check names the field (a dotted path), what was expected and what was found.
//!
//! Each field's own range (finite, positive, within its limits) is checked once, first, by
//! [`limits::check_fields`] (the ranges of `limits::FIELD_RANGES`, which the schema also shows); the checks here
//! are those no single field's range holds: shapes, lines, what one field requires of another.

use nalgebra::{Point2, Vector2};

use super::errors::{bounded, kind, Place};
use super::file::{self, SceneFile};
use super::former;
use super::limits::{self, Violation};
use super::structure::FieldSpans;
use super::{AnalyticSettings, Scene, SceneError, SceneErrors};
use crate::body::RigidBody;
use crate::geometry::shape::{is_strictly_convex_ccw, polygon_area};
use crate::geometry::{proximity, Line, LineMotion, ParabolicArc, Shape};
use crate::model::{BodyState, ContactLaw, FlightMethod, FrictionModel};

/// The failed check: field, what was expected, what was found.
fn invalid<T>(field: &str, expected: &str, found: String) -> Result<T, Violation> {
    Err((field.to_string(), expected.to_string(), found))
}

fn finite_positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

/// Validates a parsed scene file (`text` and the file of `place` are kept in the scene and name it in errors): every field
/// outside its static range, or else the first error of each section's checks that depend on other fields.
pub(super) fn validate(raw: SceneFile, text: &str, place: &Place<'_>) -> Result<Scene, SceneErrors> {
    // At the field's place in the file where it is written (a default is written nowhere).
    let spans = FieldSpans::new(text);
    let error = |v: Violation| {
        let span = spans.span(&v.0);
        place.error(v, span)
    };
    let out_of_range = limits::check_fields(&raw);
    if !out_of_range.is_empty() {
        let (kept, omitted) = bounded(out_of_range, |v| kind(&v.0, false));
        return Err(SceneErrors { errors: kept.into_iter().map(error).collect(), omitted });
    }
    let mut raw = raw;
    // Whether the file itself writes a field (a span would name the nearest table of one it does not).
    let table: Option<toml::Table> = text.parse().ok();
    let written = |field: &str| {
        let mut at = table.as_ref().map(|t| t as &toml::Table);
        let mut parts = field.split('.').peekable();
        while let (Some(t), Some(part)) = (at, parts.next()) {
            match (t.get(part), parts.peek()) {
                (Some(_), None) => return true,
                (Some(v), Some(_)) => at = v.as_table(),
                (None, _) => return false,
            }
        }
        false
    };
    let notes =
        former::migrate(&mut raw, written).map_err(|v| SceneErrors { errors: vec![error(v)], omitted: Vec::new() })?;
    // Each section on its own, so that a file with errors in several gets them all (the first of each; the
    // obstacles need a valid body, whose check also holds the work limits).
    let general = name_and_description(&raw);
    let body = body(&raw);
    let obstacles = body.as_ref().ok().map(|(b, s)| obstacles(&raw, b, s));
    let reach = body.as_ref().ok().map(|(b, _)| b.shape.bounding_radius());
    let (contact, analytic) = (contact_law(&raw), analytic_settings(&raw, reach));
    let mut errors: Vec<SceneError> =
        [general.err(), body.as_ref().err().cloned(), obstacles.as_ref().and_then(|o| o.as_ref().err().cloned())]
            .into_iter()
            .chain([contact.as_ref().err().cloned(), analytic.as_ref().err().cloned()])
            .flatten()
            .map(error)
            .collect();
    // In the order of the file.
    errors.sort_by_key(|e| e.location.unwrap_or((usize::MAX, 0)));
    let (Ok((body, initial)), Some(Ok(obstacles)), Ok(contact), Ok(analytic), true) =
        (body, obstacles, contact, analytic, errors.is_empty())
    else {
        return Err(SceneErrors { errors, omitted: Vec::new() });
    };
    Ok(Scene {
        name: raw.name.clone(),
        description: description(&raw),
        paper: raw.paper.clone(),
        source: place.path().to_path_buf(),
        source_text: text.to_string(),
        duration: raw.duration,
        gravity: Vector2::new(raw.gravity[0], raw.gravity[1]),
        body,
        initial,
        obstacles,
        contact,
        analytic,
        engine: raw.engine.clone(),
        log_rate_hz: raw.log.rate_hz,
        notes,
    })
}

/// The description, its line breaks as `\n`: TOML keeps a multi-line string's CRLF line ends (a file saved on
/// Windows) in the string, and a CRLF line break is a line break, not a carriage return to refuse.
fn description(raw: &SceneFile) -> String {
    raw.description.replace("\r\n", "\n")
}

/// The scene's name and description.
fn name_and_description(raw: &SceneFile) -> Result<(), Violation> {
    limits::check_name(&raw.name)?;
    // Shown on the page and in the log: line breaks and tabs are text, other control characters are not.
    if let Some(c) = description(raw).chars().find(|&c| c.is_control() && c != '\n' && c != '\t') {
        return invalid("description", "text without control characters (other than line breaks and tabs)", {
            c.escape_unicode().to_string()
        });
    }
    Ok(())
}

/// The body: mass properties, initial state, shape; then the work limits that depend on its size.
fn body(raw: &SceneFile) -> Result<(RigidBody, BodyState), Violation> {
    let b = &raw.body;
    let shape = match &b.shape {
        file::ShapeFile::Parabola { p1, p2, half_width } => {
            let height = p1 * half_width * half_width;
            // NaN is not thick enough either.
            let thick_enough = height >= limits::MIN_THICKNESS * half_width;
            if !thick_enough {
                return invalid(
                    "body.shape.p1",
                    // `{:e}`: the limits are powers of ten (1e-6), the found values any size (scene errors, below `present`).
                    &format!(
                        "a dome at least {:e} of its half width high (p1 half_width >= {:e})",
                        limits::MIN_THICKNESS,
                        limits::MIN_THICKNESS
                    ),
                    format!("{p1} (a dome {height:e} m high over {half_width} m)"),
                );
            }
            // The body frame's origin is the centre of mass: below the apex (height p2), and not absurdly far
            // from the dome (the paper's fitted reading puts it 0.09 m below the chord: a damper's body extends
            // below its contact profile).
            let (height, chord) = (p1 * half_width * half_width, p2 - p1 * half_width * half_width);
            if chord.abs() > 10.0 * height.max(*half_width) {
                return invalid(
                    "body.shape.p2",
                    "0 < p2 (the apex above the centre of mass, the body frame's origin) and the chord within 10 \
                     dome sizes of it (|p2 - p1 half_width^2| <= 10 max(p1 half_width^2, half_width))",
                    format!("{p2} (chord at {chord})"),
                );
            }
            Shape::Parabola(ParabolicArc { p1: *p1, p2: *p2, half_width: *half_width })
        }
        file::ShapeFile::Circle { radius } => Shape::Circle { radius: *radius },
        file::ShapeFile::Box { half_extents } => {
            Shape::Box { half_extents: Vector2::new(half_extents[0], half_extents[1]) }
        }
        file::ShapeFile::Polygon { points } => {
            if points.len() > limits::MAX_POLYGON_POINTS {
                return invalid(
                    "body.shape.points",
                    &format!("at most {} points", limits::MAX_POLYGON_POINTS),
                    points.len().to_string(),
                );
            }
            if points.len() < 3 {
                return invalid("body.shape.points", "at least 3 finite points", format!("{} points", points.len()));
            }
            let mut v: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p[0], p[1])).collect();
            if polygon_area(&v) < 0.0 {
                v.reverse();
            }
            if !is_strictly_convex_ccw(&v) {
                return invalid(
                    "body.shape.points",
                    "a strictly convex polygon (no reflex or collinear vertex, no self-intersection)",
                    format!("{points:?}"),
                );
            }
            // Thick enough to be a body: the narrowest width against the largest extent.
            let width = (0..v.len())
                .map(|i| {
                    let (a, b) = (v[i], v[(i + 1) % v.len()]);
                    let along = (b - a).normalize();
                    v.iter().map(|p| along.perp(&(p - a)).abs()).fold(0.0, f64::max)
                })
                .fold(f64::INFINITY, f64::min);
            let extent = v.iter().flat_map(|p| v.iter().map(move |q| (p - q).norm())).fold(0.0, f64::max);
            let thick_enough = width >= limits::MIN_THICKNESS * extent;
            if !thick_enough {
                return invalid(
                    "body.shape.points",
                    // `{:e}`: the limit is a power of ten (1e-6), the found values any size (scene errors, below `present`).
                    &format!("a polygon at least {:e} of its extent thick", limits::MIN_THICKNESS),
                    format!("{width:e} m thick across {extent:e} m"),
                );
            }
            // The body frame's origin is the centre of mass: inside the polygon (or on its boundary).
            let outside = (0..v.len()).any(|i| {
                let (a, b) = (v[i], v[(i + 1) % v.len()]);
                (b - a).perp(&(Point2::origin() - a)) < 0.0
            });
            if outside {
                return invalid(
                    "body.shape.points",
                    "a polygon around the centre of mass (the body frame's origin, (0, 0))",
                    format!("{points:?}"),
                );
            }
            Shape::Polygon { vertices: v }
        }
    };
    limits::check(raw, shape.bounding_radius())?;
    let body = RigidBody { mass: b.mass, inertia: b.inertia, shape };
    let initial = BodyState {
        position: Point2::new(b.position[0], b.position[1]),
        angle: b.angle,
        velocity: Vector2::new(b.velocity[0], b.velocity[1]),
        omega: b.angular_velocity,
    };
    Ok((body, initial))
}

/// The obstacles: named lines (moving or not) with the body starting clear of each.
fn obstacles(raw: &SceneFile, body: &RigidBody, initial: &BodyState) -> Result<Vec<Line>, Violation> {
    if raw.obstacles.is_empty() {
        return invalid("obstacles", "at least one [[obstacles]] entry", "none".into());
    }
    let mut obstacles = Vec::new();
    for (i, o) in raw.obstacles.iter().enumerate() {
        let field = |f: &str| format!("obstacles[{i}].{f}");
        // The name labels figures, tables, logs and terminal lines: plain text of a label's length.
        if o.name.is_empty()
            || raw.obstacles[..i].iter().any(|p| p.name == o.name)
            || o.name.chars().any(char::is_control)
            || o.name.len() > limits::MAX_NAME_LEN
        {
            return invalid(
                &field("name"),
                &format!(
                    "a non-empty name, unique among the obstacles, without control characters, at most {} bytes",
                    limits::MAX_NAME_LEN
                ),
                format!("{:?}", o.name.chars().take(40).collect::<String>()),
            );
        }
        let motion = match &o.motion {
            None => LineMotion::default(),
            Some(m) => {
                let amplitude = if m.amplitude == 0.0 {
                    Vector2::zeros()
                } else {
                    let Some(axis) = m.axis.map(|a| Vector2::new(a[0], a[1])).filter(|a| finite_positive(a.norm()))
                    else {
                        return invalid(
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
        if dir.amax() == 0.0 {
            return invalid(&field("direction"), "two finite numbers, not both zero", format!("{:?}", o.direction));
        }
        let start = Point2::new(o.point[0], o.point[1]) + motion.displacement(0.0);
        let Some(line) = Line::new(&o.name, start, dir, initial.position) else {
            return invalid(
                &field("direction"),
                "a line that does not pass through the body's centre of mass at t = 0",
                format!("{:?} through {:?}", o.direction, o.point),
            );
        };
        // The free side is decided where the line is at t = 0; `point` is the displacement-zero position.
        let line = Line { point: Point2::new(o.point[0], o.point[1]), ..line }.with_motion(motion);
        let g = proximity::gap(&body.shape, initial, &line.at(0.0));
        if g < -1e-12 {
            return invalid(
                "body.position",
                &format!("the body clear of obstacle '{}' (gap >= 0)", o.name),
                // To the micrometre, below `present`: a penetration found at t = 0 is a position to correct by that much.
                format!("a penetration of {:.6} m", -g),
            );
        }
        if let Some(other) = obstacles.iter().find(|l: &&Line| coincident(l, &line, body.shape.bounding_radius())) {
            return invalid(
                &field("point"),
                &format!(
                    "a line apart from obstacle '{}' (the two coincide and move alike: one platform is one line)",
                    other.name
                ),
                format!("{:?} along {:?}", o.point, o.direction),
            );
        }
        obstacles.push(line);
    }
    Ok(obstacles)
}

/// Whether lines `a` and `b` are the same line at every time: parallel, at the same place at `t = 0` (within
/// 1e-9 of the body's size `reach`), and moving alike across themselves (along itself a line stays itself). A
/// contact on both at once is one contact counted twice, a degenerate problem the exact side would spend its
/// whole budget on.
fn coincident(a: &Line, b: &Line, reach: f64) -> bool {
    let n = a.normal;
    let tol = 1e-9 * reach;
    let (ma, mb) = (&a.motion, &b.motion);
    let across = |v: Vector2<f64>| v.dot(&n);
    let oscillates = |m: &LineMotion| across(m.amplitude).abs() > 0.0 && m.frequency > 0.0;
    let same_oscillation = match (oscillates(ma), oscillates(mb)) {
        (false, false) => true,
        (true, true) => {
            // Phases a whole turn apart are one phase (both lie within a turn either way of zero).
            let turns = (ma.phase - mb.phase).rem_euclid(std::f64::consts::TAU);
            (across(ma.amplitude) - across(mb.amplitude)).abs() <= tol
                && ma.frequency == mb.frequency
                && turns.min(std::f64::consts::TAU - turns) <= 1e-12
        }
        _ => false,
    };
    n.perp(&b.normal).abs() <= 1e-12
        && across(b.at(0.0).point - a.at(0.0).point).abs() <= tol
        && (across(ma.velocity) - across(mb.velocity)).abs() <= tol
        && same_oscillation
}

/// The contact law: restitution in [0, 1], a friction coefficient where friction is asked for.
fn contact_law(raw: &SceneFile) -> Result<ContactLaw, Violation> {
    let c = &raw.contact;
    let mu = match (c.friction, c.mu) {
        (FrictionModel::None, m) => m.unwrap_or(0.0),
        (_, None) => return invalid("contact.mu", "a friction coefficient (required with friction)", "nothing".into()),
        (_, Some(m)) => m,
    };
    Ok(ContactLaw {
        law: c.law,
        friction: c.friction,
        restitution: c.restitution,
        mu: if c.friction == FrictionModel::None { 0.0 } else { mu },
    })
}

/// The exact side's settings; `reach`, the body's size, sets the default `contact_atol` (without a valid body
/// the scene is refused whatever it is).
fn analytic_settings(raw: &SceneFile, reach: Option<f64>) -> Result<AnalyticSettings, Violation> {
    let a = &raw.analytic;
    let rk4_step = match (a.flight, a.rk4_step) {
        (FlightMethod::Rk4, None) => {
            return invalid(
                "analytic.rk4_step",
                "a positive step in seconds (required with flight = \"rk4\")",
                "nothing".into(),
            )
        }
        (_, h) => h.unwrap_or(0.0),
    };
    let atol = a.contact_atol_for(reach.unwrap_or(1.0));
    Ok(AnalyticSettings {
        flight: a.flight,
        rk4_step,
        max_impacts: a.max_impacts,
        zeno_speed: a.zeno_speed,
        contact_tolerance: crate::model::Tolerance { rtol: a.contact_rtol, atol },
        sample_interval: a.sample_interval,
        persistent_contact: a.persistent_contact,
    })
}
