//! The Box2D world built from a [`Scene`], and the `Backend` the step loop drives.
//!
//! This is the only place (with `shape` and `contact` beside it) that touches Box2D's types; everything
//! leaving it is nalgebra `f64`. Box2D's solver is `f32` in every build (the crate's `double-precision`
//! feature widens absolute positions only), so values are rounded to `f32` once on the way in and read back
//! exactly.
//!
//! What the world is given, and why (C sources: boxdd-sys 0.6's vendored Box2D 3.2, commit 56edae79):
//!
//! - `b2WorldDef` (from `b2DefaultWorldDef`, types.c): gravity the scene's; `restitutionThreshold` 0, because
//!   Box2D skips restitution for a point whose approach speed is below it (1 m/s by default: a slower impact
//!   would not bounce at all; `b2ApplyRestitutionTask`, contact_solver.c) and the scene's law applies at every
//!   speed; `contactHertz`, `contactDampingRatio` and `contactSpeed` (the push-out speed) from
//!   `[engine.box2d]` (`b2World_Step` builds the soft constraints from them: `b2MakeSoft(min(hertz,
//!   0.125 substep rate))` for contacts with a moving body and twice that hertz for contacts with a static body,
//!   physics_world.c; `b2SolveContactsTask` caps the push-out velocity at `contactSpeed`);
//!   `maximumLinearSpeed` lifted from 400 m/s to [`MAX_LINEAR_SPEED`] (`b2IntegratePositionsTask`, solver.c,
//!   clamps the speed silently: a game limit, not physics); sleeping off (a body at rest would freeze);
//!   `enableContactSoftening` off (it softens dynamic-versus-dynamic contacts by mass ratio; none here);
//!   continuous collision on (Box2D's default: a body moving more than half its smallest extent in a step is
//!   swept against static bodies and put back at the time of impact, `b2FinalizeBodiesTask` and
//!   `b2SolveContinuous`, solver.c), but for a fan of pieces without `engine.box2d.ccd`: a fan of a fine arc is made
//!   of slivers 3 cm wide (`super::shape`), whose extent (`b2ComputeShapeExtent`, shape.c: the least distance
//!   from a piece's centroid to its edges, about 1 cm) flags the body as fast from 5 m/s on, where the one
//!   polygon it stands for would not be; it is then swept every step and moved back at near contacts (the
//!   paper scene's trajectory changes, and the step costs 1.5 times as much);
//!   one worker (results are then independent of the machine);
//! - contact recycling off (`b2World_SetContactRecycleDistance(0)` and the body's `enableContactRecycling`):
//!   otherwise a contact whose shapes moved less than 5 cm keeps last step's manifold (anchors and normal) and
//!   only updates its separation (`b2CollideTask`, physics_world.c), and the harness compares the contact the
//!   geometry of each step gives;
//! - the body: a dynamic body at the scene's initial pose and velocity, damping 0, never sleeping,
//!   `allowFastRotation` (else `b2IntegratePositionsTask` clamps the rotation to 45 degrees per step),
//!   `isBullet` with `engine.box2d.ccd` or a moving line (bullets are also swept against kinematic bodies). Its
//!   shapes are the [`CollisionShape`] of the scene shape (`super::shape`: one circle or polygon, or a fan of
//!   pieces), and then its mass data is set to the scene's mass and inertia with the centre at the body origin
//!   (`b2Body_SetMassData`, body.c). The order matters: creating a shape recomputes the mass from the shapes'
//!   densities (`b2CreateShape` calls `b2UpdateBodyMassData`, shape.c), and that also computes the body's
//!   extents that continuous collision uses, which `b2Body_SetMassData` keeps;
//! - restitution and friction: the scene's values (or the test overrides) on every shape. Box2D mixes them as
//!   `sqrtf(mu_a mu_b)` and `max(e_a, e_b)` (`b2DefaultFrictionCallback`, `b2DefaultRestitutionCallback`,
//!   physics_world.c), which give back exactly the value both sides hold (`sqrtf(fl(mu * mu)) == mu` for every
//!   normal `f32`, checked exhaustively over `[1e-19, 10]`), so no mixing callback is installed;
//! - each obstacle: Box2D has no half-space, so a line is a two-sided `b2Segment` on its own body, centred on the
//!   line's point nearest to the body's start, its half-length sized to where the body can get over the run
//!   (`super::limits`: a polygon's collision with a segment is computed relative to the segment's first vertex,
//!   `b2CollidePolygons` in manifold.c, so its round-off grows with the segment's length; a scene whose body
//!   can get beyond what `f32` resolves is refused). A body that reaches a segment's end stops the run
//!   (`Backend::failure`).
//!   Against a long segment the separating axis is always the segment's own normal but for polygon edges within
//!   about `1e-6` rad of parallel to it (the far end points make any other axis lose), so the contact normal is
//!   the line's, as with rapier's half-space;
//! - a fixed line: a static body. A moving line ([`Line::is_moving`]): a kinematic body whose velocity is set
//!   before each step from `t` to `t + dt` to the chord `(d(t + dt) - d(t)) / dt` of its prescribed motion, as
//!   for rapier. Its origin is at the displacement `d(t)` alone, the segment at its offset in the body frame:
//!   the position Box2D integrates in `f32` then stays small and its round-off negligible (the segment's own
//!   rounding is fixed). Box2D gives contacts with a kinematic body the soft constraint of `contactHertz`,
//!   and contacts with a static body twice it (`b2PrepareContactsTask`): so that moving and fixed lines are
//!   equally stiff, a scene with a moving line puts **every** line on a kinematic body (fixed ones at rest) and
//!   asks Box2D for twice `contact_hertz`. The two caps differ (an eighth of the sub-step rate against a quarter
//!   for static contacts): a warning says so where it bites.

use boxdd::{
    shapes, BodyId, BodyType, Foundation, Position, ShapeDef, ShapeId, SurfaceMaterial, Vec2, WorkerCount, World,
};
use nalgebra::{Point2, Vector2};

use super::contact::Readout;
use super::error::{at, Box2dError, BuildStep};
use super::hooks;
use super::limits::{check, Segment};
use super::shape::{pieces, Piece};
use crate::engine::detect::StepContact;
use crate::engine::run::Backend;
use crate::engine::screen;
use crate::engine::shape::CollisionShape;
use crate::engine::EngineOptions;
use crate::geometry::Line;
use crate::model::BodyState;
use crate::scene::Scene;
use crate::trace::{EngineNote, EngineStop};

/// Distance (m) beyond which the body has no contact point with a line in a step: twice Box2D's speculative
/// distance (`B2_SPECULATIVE_DISTANCE`, 4 linear slops: 2 cm), for the `f32` rounding of poses and shapes.
pub const CONTACT_MARGIN: f64 = 2.0 * 4.0 * super::limits::LINEAR_SLOP;

/// `b2WorldDef::maximumLinearSpeed` (m/s): far above any scene's speed (`scene::limits::MAX_SPEED` is 1e5),
/// with a square that is still finite in `f32` (Box2D compares squared speeds).
pub const MAX_LINEAR_SPEED: f32 = 1e9;

/// One obstacle as Box2D holds it.
struct Obstacle {
    /// The segment shape.
    shape: ShapeId,
    /// The kinematic body of a line of a scene with moving lines (`None`: a static body).
    kinematic: Option<BodyId>,
    /// The segment's centre at `t = 0` (its body's origin) and its half-length.
    origin: Point2<f64>,
    half_length: f64,
}

/// The scene's Box2D world, with the ids the harness reads.
pub struct Box2dWorld {
    /// The Box2D world: bodies, shapes, contacts.
    pub world: World,
    /// The moving body.
    pub body: BodyId,
    /// Its shapes (one, or the pieces of a fan).
    body_shapes: Vec<ShapeId>,
    obstacles: Vec<Obstacle>,
    /// The obstacles' segment shapes, in scene order (what the read-out matches contacts against).
    obstacle_shapes: Vec<ShapeId>,
    lines: Vec<Line>,
    /// The step (s) and sub-steps, as Box2D is given them.
    pub dt: f32,
    /// `b2World_Step`'s `subStepCount`.
    pub substeps: i32,
    dt64: f64,
    steps: usize,
    /// The body's state after the last step (before the first: as Box2D holds the initial state).
    state: BodyState,
    /// Body angle, unwrapped, and the rotation it came from.
    rotation: (f64, f64),
    /// Each line's velocity over the last step and over the one before (zero for a fixed line).
    line_velocity: Vec<Vector2<f64>>,
    line_velocity_pre: Vec<Vector2<f64>>,
    readout: Readout,
    /// The exact shape and its bounding radius (the screen of [`Box2dWorld::near`]).
    exact: crate::geometry::Shape,
    reach: f64,
    /// Contacts are read only in steps that start near a line, and no state in free flight far from every line
    /// (both off in a test that proves they change nothing).
    screen_contacts: bool,
    /// Steps were taken unread since the state was last read: `state` is older than the world.
    stale: bool,
    failure: Option<EngineStop>,
    shape: CollisionShape,
    notes: Vec<EngineNote>,
}

fn vec2(v: Vector2<f64>) -> Vec2 {
    Vec2::new(v.x as f32, v.y as f32)
}

fn position(p: Point2<f64>) -> Position {
    Position::new(p.x as f32, p.y as f32)
}

fn to_f64(v: Vec2) -> Vector2<f64> {
    Vector2::new(v.x as f64, v.y as f64)
}

/// Builds the scene's Box2D world (see the module documentation for what it is given), or says why not: a scene
/// beyond Box2D's limits (`super::limits`) is refused before anything is built.
pub fn build(scene: &Scene, options: &EngineOptions) -> Result<Box2dWorld, EngineStop> {
    let segments = check(scene)?;
    hooks::install();
    hooks::reset();
    let world = build_with(scene, options, segments)?;
    // An assertion (or a failing warning) while building (a shape, a body) that Box2D went on from.
    hooks::take_stop().map_or(Ok(world), Err)
}

/// Builds the world with the given segments, unchecked: the world, the moving body, the obstacles, and the body's
/// state as Box2D holds it.
fn build_with(scene: &Scene, options: &EngineOptions, segments: Vec<Segment>) -> Result<Box2dWorld, Box2dError> {
    let e = &scene.engine;
    let mut notes = Vec::new();
    let foundation = Foundation::initialize_default().map_err(at(BuildStep::Foundation))?;
    let moving = scene.obstacles.iter().any(Line::is_moving);
    let wanted = CollisionShape::for_shape(&scene.body.shape, e.polygon_vertices);
    let (geometry, shape) = pieces(&wanted, &mut notes);
    // A fan's slivers make the body "fast" (see the module documentation).
    let continuous = e.own.box2d.ccd || !matches!(shape, CollisionShape::Compound { .. });
    let mut world = create_world(foundation, scene, moving, continuous, &mut notes)?;
    let material = surface(scene, options)?;
    let made = Made { foundation, scene, moving, material };
    let (body, body_shapes) = made.body(&mut world, &geometry, &mut notes)?;
    let obstacles = made.obstacles(&mut world, segments)?;

    let (dt, substeps) = (e.dt as f32, e.own.box2d.substeps as i32);
    let s = &scene.initial;
    let line_velocity: Vec<Vector2<f64>> = scene.obstacles.iter().map(|l| l.velocity_at(0.0)).collect();
    let mut w = Box2dWorld {
        world,
        body,
        body_shapes,
        obstacle_shapes: obstacles.iter().map(|o| o.shape).collect(),
        obstacles,
        lines: scene.obstacles.clone(),
        dt,
        substeps,
        dt64: e.dt,
        steps: 0,
        state: *s,
        rotation: (1.0, 0.0),
        line_velocity_pre: line_velocity.clone(),
        line_velocity,
        readout: Readout::new(scene, options, dt, substeps),
        exact: scene.body.shape.clone(),
        reach: scene.body.shape.bounding_radius(),
        screen_contacts: true,
        stale: false,
        failure: None,
        shape,
        notes,
    };
    // Pre-step state as Box2D holds it (rounded to f32), so that velocity changes are Box2D's own.
    let (state, rotation) = w.read_state(s.angle).map_err(at(BuildStep::InitialState))?;
    w.state = state;
    w.rotation = rotation;
    Ok(w)
}

/// The `b2WorldDef` and the world made from it (the module documentation says why each setting); a note where
/// Box2D caps the contact stiffness asked.
fn create_world(
    foundation: &'static Foundation,
    scene: &Scene,
    moving: bool,
    continuous: bool,
    notes: &mut Vec<EngineNote>,
) -> Result<World, Box2dError> {
    let (e, b) = (&scene.engine, &scene.engine.own.box2d);
    let substeps = b.substeps as i32;
    let dt = e.dt as f32;
    // Box2D's cap, for the softness actually used (`b2World_Step`).
    let cap = 0.125 * substeps as f64 / dt as f64;
    let hertz = if moving { 2.0 * b.contact_hertz } else { b.contact_hertz };
    if hertz > cap {
        notes.push(EngineNote::ContactSoftnessCapped { asked: hertz, cap });
    }
    let def = foundation
        .world_builder()
        .gravity(vec2(scene.gravity))
        .restitution_threshold(0.0)
        .contact_hertz(hertz as f32)
        .contact_damping_ratio(b.damping_ratio as f32)
        .contact_speed(b.push_out_speed as f32)
        .maximum_linear_speed(MAX_LINEAR_SPEED)
        .enable_sleep(false)
        .enable_continuous(continuous)
        .enable_contact_softening(false)
        .worker_count(WorkerCount::default())
        .build()
        .map_err(at(BuildStep::WorldDefinition))?;
    let mut world = foundation.create_world(def).map_err(at(BuildStep::CreateWorld))?;
    world.set_contact_recycle_distance(0.0).map_err(at(BuildStep::ContactRecycling))?;
    Ok(world)
}

/// The surface material of every shape: the scene's restitution and friction (or the test overrides).
fn surface(scene: &Scene, options: &EngineOptions) -> Result<SurfaceMaterial, Box2dError> {
    let restitution = options.override_restitution.unwrap_or(scene.contact.restitution) as f32;
    let mu = options.override_mu.unwrap_or(scene.contact.mu) as f32;
    SurfaceMaterial::new()
        .with_friction(mu)
        .and_then(|m| m.with_restitution(restitution))
        .map_err(at(BuildStep::SurfaceMaterial))
}

/// What the bodies of a world are made with.
struct Made<'a> {
    foundation: &'static Foundation,
    scene: &'a Scene,
    /// Whether a line moves (every line is then on a kinematic body, and the body is a bullet).
    moving: bool,
    material: SurfaceMaterial,
}

impl Made<'_> {
    /// The moving body at the scene's initial state, its shapes, then its mass data (in that order: creating a
    /// shape recomputes the mass); a note where the mass or inertia is not a normal `f32`.
    fn body(
        &self,
        world: &mut World,
        geometry: &[Piece],
        notes: &mut Vec<EngineNote>,
    ) -> Result<(BodyId, Vec<ShapeId>), Box2dError> {
        let scene = self.scene;
        // No events: the read-out asks the body for its contacts. Density 1 gives Box2D the extents; the mass
        // data is set afterwards.
        let shape_def = ShapeDef::builder()
            .material(self.material)
            .density(1.0)
            .enable_contact_events(false)
            .enable_hit_events(false)
            .build()
            .map_err(at(BuildStep::ShapeDefinition))?;
        let s = &scene.initial;
        let body_def = self
            .foundation
            .body_builder()
            .body_type(BodyType::Dynamic)
            .position(position(s.position))
            .angle(s.angle as f32)
            .linear_velocity(vec2(s.velocity))
            .angular_velocity(s.omega as f32)
            .linear_damping(0.0)
            .angular_damping(0.0)
            .gravity_scale(1.0)
            .enable_sleep(false)
            .bullet(scene.engine.own.box2d.ccd || self.moving)
            .allow_fast_rotation(true)
            .enable_contact_recycling(false)
            .build()
            .map_err(at(BuildStep::BodyDefinition))?;
        let body = world.create_body(body_def).map_err(at(BuildStep::CreateBody))?;
        let mut body_shapes = Vec::with_capacity(geometry.len());
        let mut handle = world.body(body).map_err(at(BuildStep::Body))?;
        for g in geometry {
            let id = match g {
                Piece::Circle(c) => handle.create_circle(&shape_def, c),
                Piece::Polygon(p) => handle.create_polygon(&shape_def, p),
            }
            .map_err(at(BuildStep::CreateBodyShape))?;
            body_shapes.push(id);
        }
        let (mass, inertia) = (scene.body.mass as f32, scene.body.inertia as f32);
        if !(mass.is_normal() && inertia.is_normal()) {
            notes.push(EngineNote::MassNotNormal { mass: scene.body.mass, inertia: scene.body.inertia });
        }
        let data = boxdd::MassData::new(mass, Vec2::new(0.0, 0.0), inertia).map_err(at(BuildStep::MassData))?;
        handle.set_mass_data(data).map_err(at(BuildStep::SetMassData))?;
        Ok((body, body_shapes))
    }

    /// Each line as a segment on its own body: static, or kinematic at the line's displacement with the segment
    /// at its offset when a line moves (see the module documentation).
    fn obstacles(&self, world: &mut World, segments: Vec<Segment>) -> Result<Vec<Obstacle>, Box2dError> {
        let line_def = ShapeDef::builder()
            .material(self.material)
            .density(0.0)
            .enable_contact_events(false)
            .enable_hit_events(false)
            .build()
            .map_err(at(BuildStep::LineShapeDefinition))?;
        let moving = self.moving;
        let mut obstacles = Vec::with_capacity(self.scene.obstacles.len());
        for (line, segment) in self.scene.obstacles.iter().zip(segments) {
            let (origin, half_length) = (segment.centre, segment.half_length);
            let (body_at, centre) = if moving {
                (Point2::from(line.motion.displacement(0.0)), origin.coords)
            } else {
                (origin, Vector2::zeros())
            };
            let def = self
                .foundation
                .body_builder()
                .body_type(if moving { BodyType::Kinematic } else { BodyType::Static })
                .position(position(body_at))
                .enable_sleep(false)
                .build()
                .map_err(at(BuildStep::LineBodyDefinition))?;
            let id = world.create_body(def).map_err(at(BuildStep::CreateLineBody))?;
            let a = line.tangent * half_length;
            let segment = shapes::segment(vec2(centre - a), vec2(centre + a)).map_err(at(BuildStep::LineSegment))?;
            let shape = world
                .body(id)
                .and_then(|mut h| h.create_segment(&line_def, &segment))
                .map_err(at(BuildStep::CreateLineSegment))?;
            obstacles.push(Obstacle { shape, kinematic: moving.then_some(id), origin, half_length });
        }
        Ok(obstacles)
    }
}

/// The state of the body `h` (three reads: its transform and velocities), its angle unwrapped from `angle`, the
/// previous angle, whose rotation was `(cos, sin)` (the initial `angle` as it is on the `first` read).
fn state_of(
    h: &boxdd::Body<'_>,
    angle: f64,
    first: bool,
    (c0, s0): (f64, f64),
) -> boxdd::Result<(BodyState, (f64, f64))> {
    let x = h.transform()?;
    let (p, q) = (x.position(), x.rotation());
    let v = h.linear_velocity()?;
    let w = h.angular_velocity()?;
    let (c1, s1) = (q.cosine() as f64, q.sine() as f64);
    let angle = if first { angle } else { angle + (s1 * c0 - c1 * s0).atan2(c1 * c0 + s1 * s0) };
    let state =
        BodyState { position: Point2::new(p.x as f64, p.y as f64), angle, velocity: to_f64(v), omega: w as f64 };
    Ok((state, (c1, s1)))
}

impl Box2dWorld {
    /// The body's state from Box2D, its angle unwrapped from `angle` (the previous angle).
    fn read_state(&mut self, angle: f64) -> boxdd::Result<(BodyState, (f64, f64))> {
        let (first, rotation) = (self.steps == 0, self.rotation);
        state_of(&self.world.body(self.body)?, angle, first, rotation)
    }

    /// Sets each moving line's velocity for the step from `t0` to `t1`: the chord of its motion.
    fn drive_lines(&mut self, t0: f64, t1: f64) -> boxdd::Result<()> {
        for (i, o) in self.obstacles.iter().enumerate() {
            let line = &self.lines[i];
            let Some(id) = o.kinematic.filter(|_| line.is_moving()) else { continue };
            let u = (line.motion.displacement(t1) - line.motion.displacement(t0)) / self.dt64;
            let mut h = self.world.body(id)?;
            h.set_linear_velocity(vec2(u))?;
            // The velocity as Box2D holds it: what the contact acts against.
            self.line_velocity_pre[i] = self.line_velocity[i];
            self.line_velocity[i] = to_f64(h.linear_velocity()?);
        }
        Ok(())
    }

    /// One native step: `b2World_Step(dt, substeps)`, nothing read.
    pub fn step_native(&mut self) -> boxdd::Result<()> {
        self.world.step(self.dt, self.substeps).map(drop)
    }

    /// Drives the lines and steps Box2D; `false` when the step's assertion stopped the run.
    fn advance(&mut self) -> boxdd::Result<bool> {
        let (t0, t1) = (self.steps as f64 * self.dt64, (self.steps + 1) as f64 * self.dt64);
        self.drive_lines(t0, t1)?;
        {
            let done = self.world.step(self.dt, self.substeps)?;
            if let Some(e) = done.post_step_error() {
                return Err(e);
            }
        }
        self.steps += 1;
        if let Some(stop) = hooks::take_stop() {
            self.failure = Some(stop);
            return Ok(false);
        }
        Ok(true)
    }

    /// Reads the state after steps taken unread, so that `state` is where the world is.
    fn catch_up(&mut self) -> boxdd::Result<()> {
        if self.stale {
            (self.state, self.rotation) = self.read_state(self.state.angle)?;
            self.stale = false;
        }
        Ok(())
    }

    fn try_step(&mut self) -> boxdd::Result<()> {
        self.catch_up()?;
        let (t0, t1) = (self.steps as f64 * self.dt64, (self.steps + 1) as f64 * self.dt64);
        let pre = self.state;
        let touching = !self.screen_contacts || self.near(&pre, t0);
        if !self.advance()? {
            return Ok(());
        }
        // One handle for the state and the contacts.
        let rotation = self.rotation;
        let h = self.world.body(self.body)?;
        let (post, rotation) = state_of(&h, pre.angle, false, rotation)?;
        let contacts = if touching { Some(h.contact_data()?) } else { None };
        self.state = post;
        self.rotation = rotation;
        match contacts {
            Some(c) => self.readout.update(&c, &self.body_shapes, &self.obstacle_shapes, &pre, &post),
            None => self.readout.clear(),
        }
        self.check_ends(t1);
        Ok(())
    }

    /// Whether the body may touch a line in the step that starts at `t0` in state `pre`: Box2D computes a step's
    /// contact points at its start (`b2Collide`, physics_world.c) and keeps only those closer than
    /// `B2_SPECULATIVE_DISTANCE` (4 linear slops, 2 cm), and its collision shape is the exact one or inside it,
    /// so a body whose exact shape is farther than [`CONTACT_MARGIN`] from every line gets no impulse in that
    /// step, and its contacts are not read.
    fn near(&self, pre: &BodyState, t0: f64) -> bool {
        self.lines.iter().any(|line| {
            let at = line.snapshot(t0);
            !screen::clear_by(&self.exact, self.reach, pre, &at, CONTACT_MARGIN)
        })
    }

    /// Fails the run when the body reaches the end of a line's segment (see `super::limits`).
    fn check_ends(&mut self, t: f64) {
        let c = self.state.position;
        for (o, line) in self.obstacles.iter().zip(&self.lines) {
            let centre = o.origin + line.motion.displacement(t);
            let along = line.tangent.dot(&(c - centre)).abs();
            let across = line.normal.dot(&(c - centre)).abs();
            if along > o.half_length - self.reach && across < 2.0 * self.reach {
                self.failure = Some(EngineStop::LeftSegment { line: line.name.clone(), length: 2.0 * o.half_length });
            }
        }
    }
}

impl Backend for Box2dWorld {
    fn step(&mut self) {
        if self.failure.is_some() {
            return;
        }
        if let Err(e) = self.try_step() {
            self.failure = Some(Box2dError::Run(e).into());
        }
    }

    fn step_unread(&mut self) {
        if self.failure.is_some() {
            return;
        }
        self.readout.clear();
        self.stale = true;
        if let Err(e) = self.advance() {
            self.failure = Some(Box2dError::Run(e).into());
        }
    }

    fn read_back(&mut self) {
        if self.failure.is_some() {
            return;
        }
        if let Err(e) = self.catch_up() {
            self.failure = Some(Box2dError::Run(e).into());
        }
    }

    fn unread_margin(&self) -> Option<f64> {
        self.screen_contacts.then_some(CONTACT_MARGIN)
    }

    fn state(&self) -> BodyState {
        self.state
    }

    fn contact(&self, i: usize, pre: &BodyState, post: &BodyState) -> StepContact {
        let line = &self.lines[i];
        let (u, u0) = if line.is_moving() {
            (self.line_velocity[i], self.line_velocity_pre[i])
        } else {
            (Vector2::zeros(), Vector2::zeros())
        };
        self.readout.contact(i, line, pre, post, u, u0)
    }

    fn failure(&self) -> Option<EngineStop> {
        self.failure.clone()
    }

    fn collision_shape(&self) -> &CollisionShape {
        &self.shape
    }

    fn take_notes(&mut self) -> Vec<EngineNote> {
        let (logged, others) = hooks::take_messages();
        let mut notes = std::mem::take(&mut self.notes);
        notes.extend(logged.into_iter().map(|(message, count)| EngineNote::EngineLog { message, count }));
        if others > 0 {
            notes.push(EngineNote::EngineLogOthers { count: others });
        }
        notes
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::FinalState;

    fn reference(name: &str) -> Scene {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("reference/scenes/{name}.toml"));
        Scene::load(&path).expect("reference scene")
    }

    /// The scene's mass and inertia, centre at the body origin, as Box2D holds them after the shapes.
    #[test]
    fn mass_data_is_the_scenes() {
        let sc = reference("paper-newton-frictionless");
        let mut w = build(&sc, &EngineOptions::default()).unwrap();
        let body = w.body;
        let h = w.world.body(body).unwrap();
        let (m, i, c) = (h.mass().unwrap(), h.rotational_inertia().unwrap(), h.local_center_of_mass().unwrap());
        println!(
            "Box2D mass {m} kg, inertia {i} kg m^2, centre ({}, {}); scene {} / {}",
            c.x, c.y, sc.body.mass, sc.body.inertia
        );
        assert_eq!((m, i, c.x, c.y), (sc.body.mass as f32, sc.body.inertia as f32, 0.0, 0.0));
    }

    /// Why the threshold is overridden: with Box2D's default (1 m/s) a disk hitting the floor at 0.4 m/s does
    /// not bounce at all (`b2ApplyRestitutionTask` skips the point); with 0 it leaves at `e` times 0.4 m/s.
    #[test]
    fn the_default_restitution_threshold_would_not_bounce_a_slow_impact() {
        let sc = crate::scene::testing::disk_on_floor(0.1, 2.0, 0.25, 0.50815, 0.5);
        let mut top = Vec::new();
        for threshold in [0.0, 1.0] {
            let mut w = build(&sc, &EngineOptions::default()).unwrap();
            w.world.set_restitution_threshold(threshold).unwrap();
            let mut fastest_up: f64 = 0.0;
            for _ in 0..100 {
                w.step();
                fastest_up = fastest_up.max(w.state().velocity.y);
            }
            println!("threshold {threshold} m/s: fastest upward speed after the impact {fastest_up:.5} m/s");
            top.push(fastest_up);
        }
        assert!((top[0] - 0.5 * 0.4).abs() < 0.01);
        assert!(top[1] < 1e-3);
    }

    /// The safety net: incline-slide for 50 s given the 49 km segment it had before segments were sized to the
    /// body's reach (`super::limits` refuses it now) fails Box2D's assertion of a non-zero distance in
    /// `b2CollidePolygons` (manifold.c: it ended the process with SIGILL). The hook lets Box2D go on, and the run
    /// stops at the end of that step with the assertion as its reason; the process, and a later world on the
    /// same thread, go on.
    #[test]
    fn an_assertion_stops_its_run_not_the_process() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/scenes/incline-slide.toml");
        let text = std::fs::read_to_string(&path).unwrap().replace("duration = 1.0", "duration = 50.0");
        let sc = Scene::parse(&text, &path).unwrap();
        assert!(matches!(check(&sc), Err(EngineStop::Refused { .. })));
        let line = &sc.obstacles[0];
        let centre = line.point + line.tangent * line.tangent.dot(&(sc.initial.position - line.point));
        let old = vec![Segment { centre, half_length: 49_051.0 }];
        hooks::install();
        hooks::reset();
        let world = build_with(&sc, &EngineOptions::default(), old).unwrap();
        let run = crate::engine::run::run(world, &sc, &EngineOptions::default());
        let stop = run.notes.iter().find_map(|n| match n {
            EngineNote::Stopped { steps, why } => Some((*steps, why.clone())),
            _ => None,
        });
        println!("{stop:?} after {} of {} steps", run.steps, (sc.duration / sc.engine.dt).round());
        let Some((steps, EngineStop::Assertion { condition, file, .. })) = stop else { panic!("{:?}", run.notes) };
        assert!(condition.contains("distanceSquared") && file == "manifold.c", "{condition} {file}");
        assert!(steps > 0 && steps < 50_000);
        // The next run on this thread starts clean and completes.
        let fine = super::super::simulate(&reference("incline-slide"), &EngineOptions::default());
        println!("incline-slide afterwards: {} steps, notes {:?}", fine.steps, fine.notes);
        assert_eq!(fine.steps, 1000);
        assert!(fine.notes.iter().all(|n| !matches!(n, EngineNote::Stopped { .. })));
    }

    /// Reading contacts only in steps that start near a line, and the state only where the body may come near
    /// one, changes nothing: every impact, contact phase and final state is the same as with both read after
    /// every step (a disk bouncing to rest, the fanned dome, the vibrating platform, a disk hitting the floor at
    /// 100 m/s, a spinning box sliding), but for the round-off of the final angle, unwrapped over fewer reads;
    /// with samples (every state read) the samples are the same too.
    #[test]
    fn contacts_read_near_lines_only_change_nothing() {
        let fast = "name = \"fast\"\nduration = 0.5\n[body]\nmass = 1.0\ninertia = 0.125\nposition = [0.0, 20.0]\n\
                    velocity = [3.0, -100.0]\nshape = { kind = \"circle\", radius = 0.5 }\n[[obstacles]]\n\
                    name = \"floor\"\nkind = \"line\"\npoint = [0.0, 0.0]\ndirection = [1.0, 0.0]\n[contact]\n\
                    law = \"newton\"\nfriction = \"coulomb\"\nrestitution = 0.5\nmu = 0.3\n";
        let mut scenes: Vec<Scene> =
            ["bouncing-disk", "paper-newton-sliding", "damper-wedge-vibrating", "disk-spin-to-roll"]
                .into_iter()
                .map(reference)
                .collect();
        scenes.push(Scene::parse(fast, std::path::Path::new("fast.toml")).unwrap());
        for record_samples in [false, true] {
            let options = EngineOptions { record_samples, ..EngineOptions::default() };
            for sc in &scenes {
                let screened = crate::engine::run::run(build(sc, &options).unwrap(), sc, &options);
                let mut w = build(sc, &options).unwrap();
                w.screen_contacts = false;
                let every = crate::engine::run::run(w, sc, &options);
                println!(
                    "{} (samples {record_samples}): {} impacts, {} contact phases, final {:?}",
                    sc.name,
                    every.impacts.len(),
                    every.contact.phases.len(),
                    every.final_state.position
                );
                assert_eq!(screened.impacts, every.impacts, "{}", sc.name);
                assert_eq!(screened.impact_details, every.impact_details, "{}", sc.name);
                assert_eq!(screened.contact, every.contact, "{}", sc.name);
                // The unwrapped angle sums the turns between reads: fewer reads, another round-off.
                let (a, b) = (&screened.final_state, &every.final_state);
                assert!((a.angle - b.angle).abs() <= 1e-12 * b.angle.abs().max(1.0), "{}: {a:?} {b:?}", sc.name);
                assert_eq!(FinalState { angle: b.angle, ..a.clone() }, *b, "{}", sc.name);
                assert_eq!(screened.max_penetration, every.max_penetration, "{}", sc.name);
                assert_eq!((screened.steps, &screened.notes), (every.steps, &every.notes), "{}", sc.name);
                assert_eq!(screened.samples, every.samples, "{}", sc.name);
            }
        }
    }

    /// A moving line's kinematic body ends every step where the prescribed motion puts it, with the chord
    /// velocity over the step.
    #[test]
    fn moving_lines_follow_their_prescribed_motion() {
        let sc = reference("damper-wedge-vibrating");
        let mut w = build(&sc, &EngineOptions::default()).unwrap();
        let (mut worst_x, mut worst_u): (f64, f64) = (0.0, 0.0);
        for k in 1..=500 {
            w.step();
            assert!(w.failure().is_none());
            let t = k as f64 * sc.engine.dt;
            for (i, line) in sc.obstacles.iter().enumerate() {
                let Some(id) = w.obstacles[i].kinematic.filter(|_| line.is_moving()) else { continue };
                let p = w.world.body(id).unwrap().position().unwrap();
                let d = line.motion.displacement(t);
                worst_x = worst_x.max((p.x as f64 - d.x).hypot(p.y as f64 - d.y));
                let chord = (d - line.motion.displacement(t - sc.engine.dt)) / sc.engine.dt;
                worst_u = worst_u.max((w.line_velocity[i] - chord).norm());
            }
        }
        println!("worst position error {worst_x:.3e} m, worst velocity error {worst_u:.3e} m/s over 500 steps");
        assert!(worst_x < 1e-7 && worst_u < 1e-6);
    }
}
