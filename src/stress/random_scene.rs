//! Random scenes: every shape, masses and inertia ratios over six decades, speeds, line angles, restitution,
//! friction, every law and friction model, and the engine's settings. Each scene is written as TOML and parsed
//! back, so it is a valid scene file (see [`super::scene_text`]).

use std::f64::consts::{PI, TAU};

use nalgebra::{Point2, Vector2};

use super::rng::Rng;
use super::scene_text;
use crate::engine_settings::{Role, Value};
use crate::geometry::{ParabolicArc, Shape};
use crate::model::{EngineId, FrictionModel, ImpactLaw, Precision};
use crate::scene::file::ShapeFile;
use crate::scene::{Scene, SceneError, SceneFile};

/// The shape kinds of the scene format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeKind {
    /// A disk.
    Circle,
    /// An axis-aligned box.
    Box,
    /// A convex polygon.
    Polygon,
    /// The paper's parabolic dome.
    Parabola,
}

impl ShapeKind {
    /// Every kind, in the order drawn from.
    pub const ALL: [ShapeKind; 4] = [ShapeKind::Circle, ShapeKind::Box, ShapeKind::Polygon, ShapeKind::Parabola];
}

/// What a random scene must be; `None` fields are drawn at random.
#[derive(Clone, Copy, Debug, Default)]
pub struct Choice {
    /// The body's shape kind.
    pub shape: Option<ShapeKind>,
    /// The impact law.
    pub law: Option<ImpactLaw>,
    /// The friction model.
    pub friction: Option<FrictionModel>,
}

/// A generated scene: its file text (which reproduces it) and the parsed scene.
#[derive(Clone, Debug)]
pub struct RandomScene {
    /// The scene's name (`stress-s<seed>-c<index>`).
    pub name: String,
    /// The scene file text, which reproduces the scene.
    pub text: String,
    /// The parsed, validated scene.
    pub scene: Scene,
}

/// A scene that did not validate (a generator bug, reported with its text).
#[derive(Clone, Debug)]
pub struct Rejected {
    /// The scene's name (`stress-s<seed>-c<index>`).
    pub name: String,
    /// The scene file text that did not validate.
    pub text: String,
    /// Why it did not validate.
    pub error: SceneError,
}

/// Case `index` of a run seeded with `seed`.
pub fn random_scene(seed: u64, index: u64, choice: Choice) -> Result<RandomScene, Box<Rejected>> {
    let name = format!("stress-s{seed}-c{index}");
    let mut rng = Rng::for_case(seed, index);
    let file = generate(&mut rng, &name, choice);
    let header = format!(
        "xcheck stress: seed {seed}, case {index}; a random scene (rerun: xcheck run {name}.toml)\n{}",
        file.description
    );
    match scene_text::build(&file, &header) {
        Ok((text, scene)) => Ok(RandomScene { name, text, scene }),
        Err(error) => Err(Box::new(Rejected { text: scene_text::to_toml(&file, &header), name, error })),
    }
}

/// The shape and its geometry-side twin (for the bounding radius).
fn random_shape(rng: &mut Rng, kind: ShapeKind) -> (ShapeFile, Shape) {
    match kind {
        ShapeKind::Circle => {
            let radius = rng.log_uniform(0.05, 2.0);
            (ShapeFile::Circle { radius }, Shape::Circle { radius })
        }
        ShapeKind::Box => {
            let h = [rng.log_uniform(0.05, 2.0), rng.log_uniform(0.05, 2.0)];
            (ShapeFile::Box { half_extents: h }, Shape::Box { half_extents: Vector2::new(h[0], h[1]) })
        }
        ShapeKind::Polygon => loop {
            // Points on an ellipse at jittered, increasing angles: strictly convex. The centre is offset from the
            // centre of mass (the body-frame origin), which must stay inside.
            let n = 3 + rng.below(6);
            let (a, b) = (rng.log_uniform(0.05, 2.0), rng.log_uniform(0.05, 2.0));
            let (ox, oy) = (rng.uniform(-0.3, 0.3) * a, rng.uniform(-0.3, 0.3) * b);
            let theta0 = rng.uniform(0.0, TAU);
            let pts: Vec<[f64; 2]> = (0..n)
                .map(|k| {
                    let th = theta0 + TAU * (k as f64 + 0.7 * rng.unit()) / n as f64;
                    [a * th.cos() + ox, b * th.sin() + oy]
                })
                .collect();
            let inside = (0..n).all(|i| {
                let (p, q) = (pts[i], pts[(i + 1) % n]);
                p[0] * q[1] - p[1] * q[0] > 1e-3 * a * b
            });
            if inside {
                let v = pts.iter().map(|p| Point2::new(p[0], p[1])).collect();
                break (ShapeFile::Polygon { points: pts }, Shape::Polygon { vertices: v });
            }
        },
        ShapeKind::Parabola => {
            // Height H of the dome above its chord and half width w; the centre of mass between chord and apex.
            let (height, w) = (rng.log_uniform(0.05, 2.0), rng.log_uniform(0.1, 2.0));
            let arc = ParabolicArc { p1: height / (w * w), p2: height * rng.uniform(0.2, 0.8), half_width: w };
            (ShapeFile::Parabola { p1: arc.p1, p2: arc.p2, half_width: w }, Shape::Parabola(arc))
        }
    }
}

fn unit_at(angle: f64) -> Vector2<f64> {
    Vector2::new(angle.cos(), angle.sin())
}

/// Draws a whole scene file.
pub fn generate(rng: &mut Rng, name: &str, choice: Choice) -> SceneFile {
    let kind = choice.shape.unwrap_or_else(|| rng.pick(&ShapeKind::ALL));
    let (shape_file, shape) = random_shape(rng, kind);
    let reach = shape.bounding_radius();
    let mass = rng.log_uniform(1e-3, 1e3);
    // Inertia ratio I / (m R^2) over six decades: from a near point mass to a flywheel.
    let inertia = mass * reach * reach * rng.log_uniform(1e-3, 1e3);
    let position = [rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0)];
    let speed = rng.log_uniform(1e-3, 30.0);
    let velocity = unit_at(rng.uniform(0.0, TAU)) * speed;
    let omega = if rng.chance(0.25) { 0.0 } else { rng.log_uniform(1e-3, 30.0) * rng.pick(&[-1.0, 1.0]) };
    let gravity = match rng.below(10) {
        0 | 1 => unit_at(rng.uniform(0.0, TAU)) * rng.uniform(1.0, 20.0),
        2 => Vector2::zeros(),
        _ => Vector2::new(0.0, -9.81),
    };
    let duration = rng.uniform(0.2, 2.0);
    let body =
        scene_text::body(mass, inertia, position, rng.uniform(-PI, PI), [velocity.x, velocity.y], omega, shape_file);

    let law = choice.law.unwrap_or_else(|| rng.pick(&ImpactLaw::ALL));
    let friction = choice.friction.unwrap_or_else(|| rng.pick(&FrictionModel::ALL));
    let description = format!(
        // A generated scene's description: the number as the scene file has it (`{:e}`, Rust's shortest round-trip).
        "{kind:?}, {} / {}, m = {mass:.3e} kg, I/(m R^2) = {:.3e}, speed {speed:.3e} m/s, omega {omega:.3e} rad/s",
        law.name(),
        friction.name(),
        inertia / (mass * reach * reach)
    );
    let mut file = scene_text::scene_file(name, &description, duration, [gravity.x, gravity.y], body);

    // The first line faces the body against gravity (within 60 degrees) so that most scenes have impacts;
    // the others anywhere. Each at the body's bounding radius plus a clearance from its centre of mass, so the
    // body starts clear; sometimes with no clearance at all (a disk then starts touching).
    let com = Vector2::new(position[0], position[1]);
    let up = if gravity.norm() > 0.0 { (-gravity).y.atan2((-gravity).x) } else { rng.uniform(0.0, TAU) };
    let lines = 1 + rng.below(3);
    for i in 0..lines {
        let normal_angle = if i == 0 { up + rng.uniform(-PI / 3.0, PI / 3.0) } else { rng.uniform(0.0, TAU) };
        let n = unit_at(normal_angle);
        let clearance = match rng.below(20) {
            0 => 0.0,
            _ if i == 0 => rng.log_uniform(1e-6, 3.0),
            _ => rng.log_uniform(1e-3, 5.0),
        };
        let p = com - n * (reach + clearance);
        let d = Vector2::new(-n.y, n.x) * rng.pick(&[-1.0, 1.0]);
        file.obstacles.push(scene_text::line(&format!("line{i}"), [p.x, p.y], [d.x, d.y]));
    }

    let restitution = match rng.below(20) {
        0..=2 => 0.0,
        3..=5 => 1.0,
        _ => rng.unit(),
    };
    let mu = match friction {
        FrictionModel::None => None,
        _ if rng.chance(0.1) => Some(0.0),
        _ => Some(rng.log_uniform(0.01, 2.0)),
    };
    file.contact = scene_text::contact(law, friction, restitution, mu);

    let e = &mut file.engine;
    e.dt = rng.pick(&[1e-3, 1e-3, 5e-4, 2e-3, 1.0 / 60.0]);
    // Every engine's solver passes, precision (where it has builds) and continuous collision, by role.
    let substeps = rng.pick(&[4, 8]);
    e.polygon_vertices = rng.pick(&[16, 64]);
    let precision = if rng.chance(0.2) { Precision::F32 } else { Precision::F64 };
    let ccd = rng.chance(0.25);
    for id in EngineId::ALL {
        for (role, value) in [
            (Role::Substeps, Value::Count(substeps)),
            (Role::Precision, Value::Precision(precision)),
            (Role::Ccd, Value::Flag(ccd)),
        ] {
            e.own.set_role(id, role, value);
        }
    }
    file
}
