//! The rapier world built from a [`Scene`], written once and instantiated for both precisions:
//! [`rapier_f32`] over the crate `rapier2d` and [`rapier_f64`] over `rapier2d-f64`.
//!
//! This is the only place that touches rapier's (glam) types; everything leaving it is nalgebra `f64`.
//!
//! What the world is given:
//!
//! - the body: a dynamic rigid body at the scene's initial pose and velocity, no damping, never sleeping,
//!   CCD as `engine.rapier2d.ccd`, and rapier's two speed clamps lifted (`normalized_max_linear_velocity` 400 m/s and
//!   the 45-degrees-per-step angular clamp, lifted with `allow_fast_rotation`): they are game-tuning limits,
//!   not physics, and would silently bend fast scenes. Its collider is the [`CollisionShape`] of the scene
//!   shape, with the scene's mass and inertia set explicitly, centre of mass at the body origin;
//! - each fixed obstacle: a parentless (fixed) `halfspace` collider at `line.point` whose outward normal is
//!   `line.normal`, so the solid side is the one the body does not start on. Chosen over a long segment
//!   (measured): the half-space's contact normal is exactly the line's, while against a segment the manifold
//!   may take a polygon edge's normal (in `f32` the paper scene then gets tangential impulses of up to 1 % of
//!   the normal one without friction), and a half-space has no ends and no back side to pass through. Its
//!   cost: rapier's CCD does not sweep half-spaces, so a body moving about its own size per step (10 m per
//!   step measured) enters it deeply before the contact acts; the run reports that penetration;
//! - each moving obstacle ([`Line::is_moving`]): the same collider on a position-based kinematic body (never
//!   sleeping, no mass) at `line.at(0)`. Before each step from `t` to `t + dt` its next kinematic translation
//!   is set to the line's position at `t + dt`, so rapier gives it the chord velocity `(d(t + dt) - d(t)) / dt`
//!   over the step, and the contact constraints and friction act on the velocity relative to it;
//! - restitution and friction: the scene's values (or the test overrides) on both colliders, with
//!   `CoefficientCombineRule::Max`, so the combined coefficient is exactly that value;
//! - `IntegrationParameters`: `dt`, `num_solver_iterations`, and `static_contact_softness` from `[engine.rapier2d]`;
//!   everything else rapier's defaults, except with a moving line: rapier 0.36 applies
//!   `static_contact_softness` only where one side is world-attached (solver-body id `u32::MAX`: a fixed or
//!   sleeping body), and a kinematic body holds a solver slot, so its contacts get `contact_softness`
//!   (30 Hz / damping 10 by default, half the static stiffness: `ContactWithCoulombFrictionBuilder::update`).
//!   The world has one dynamic body and no joints, so `contact_softness` is only ever used by moving-line
//!   contacts; it is set to the static values there, and moving and fixed lines are equally stiff
//!   (`tests/it/engine_contact.rs` measures the same landing on both).

use crate::engine::detect::StepContact;
use crate::engine::run::Backend;
use crate::engine::shape::CollisionShape;
use crate::engine::EngineOptions;
use crate::geometry::Line;
use crate::model::BodyState;
use crate::scene::Scene;
use crate::trace::{EngineNote, EngineStop};

macro_rules! rapier_adapter {
    ($krate:ident) => {
        use nalgebra::{Point2, Vector2};

        use $krate::dynamics::{
            CoefficientCombineRule, MassProperties, RigidBodyBuilder, RigidBodyHandle, SpringCoefficients,
        };
        use $krate::geometry::{ColliderBuilder, ColliderHandle, SharedShape};
        use $krate::math::{Real, Vector};
        use $krate::parry::shape::ConvexPolygon;
        use $krate::pipeline::PhysicsWorld;

        use super::*;

        /// The scene's rapier world, with the handles the harness reads.
        pub struct EngineWorld {
            /// The rapier world: bodies, colliders and the pipeline that steps them.
            pub physics: PhysicsWorld,
            /// The moving body.
            pub body: RigidBodyHandle,
            /// The moving body's collider.
            pub body_collider: ColliderHandle,
            /// One collider per obstacle, in scene order.
            pub obstacles: Vec<ColliderHandle>,
            /// The kinematic body carrying each moving obstacle's collider (`None` for a fixed line).
            pub kinematic: Vec<Option<RigidBodyHandle>>,
            /// `(obstacle index, kinematic body)` of the moving lines only: the per-step pose update.
            moving: Vec<(usize, RigidBodyHandle)>,
            /// Each line's velocity over the previous step (the exact `d'(0)` before the first), paired with
            /// the body's state at the start of the current step (zero for a fixed line).
            previous_velocity: Vec<Vector2<f64>>,
            /// Steps taken (the time at the start of the next step is `steps * dt`).
            steps: usize,
            dt: f64,
            /// The collision shape as the engine holds it, read back in `f64`.
            pub shape: CollisionShape,
            /// Problems met while building (a degenerate polygon, a mass that underflows the precision).
            pub notes: Vec<EngineNote>,
            lines: Vec<Line>,
            /// Body angle, unwrapped (rapier keeps a unit complex number).
            angle: f64,
            rotation: (f64, f64),
        }

        fn vector(x: f64, y: f64) -> Vector {
            Vector::new(x as Real, y as Real)
        }

        fn to_f64(v: Vector) -> Vector2<f64> {
            Vector2::new(v.x as f64, v.y as f64)
        }

        /// The rapier shape for `shape`, and that shape read back in `f64`.
        fn collider_shape(shape: &CollisionShape, notes: &mut Vec<EngineNote>) -> (SharedShape, CollisionShape) {
            match shape {
                CollisionShape::Ball { radius } => {
                    let r = *radius as Real;
                    (SharedShape::ball(r), CollisionShape::Ball { radius: r as f64 })
                }
                CollisionShape::Cuboid { half_extents: h } => {
                    let (hx, hy) = (h[0] as Real, h[1] as Real);
                    (SharedShape::cuboid(hx, hy), CollisionShape::Cuboid { half_extents: [hx as f64, hy as f64] })
                }
                // `for_shape` makes none (only Box2D splits polygons): rapier takes the pieces' outline whole.
                CollisionShape::Compound { pieces } => {
                    let vertices = crate::geometry::convex_hull(pieces.iter().flatten().copied());
                    collider_shape(&CollisionShape::Polygon { vertices }, notes)
                }
                CollisionShape::Polygon { vertices } => {
                    let points: Vec<Vector> = vertices.iter().map(|p| vector(p.x, p.y)).collect();
                    // Not `convex_hull`: it merges nearly collinear edges of a finely sampled arc.
                    let polygon = ConvexPolygon::from_convex_polyline_unmodified(points.clone()).or_else(|| {
                        notes.push(EngineNote::DegeneratePolygon { vertices: points.len() });
                        ConvexPolygon::from_convex_hull(&points)
                    });
                    match polygon {
                        Some(p) => {
                            let back = p.points().iter().map(|v| Point2::new(v.x as f64, v.y as f64)).collect();
                            (SharedShape::new(p), CollisionShape::Polygon { vertices: back })
                        }
                        None => {
                            // Collapsed to a segment or a point: keep the area with a ball.
                            let area = crate::geometry::shape::polygon_area(vertices).abs();
                            let r = (area / std::f64::consts::PI).sqrt().max(1e-9) as Real;
                            notes.push(EngineNote::PolygonCollapsed { radius: r as f64 });
                            (SharedShape::ball(r), CollisionShape::Ball { radius: r as f64 })
                        }
                    }
                }
            }
        }

        /// Builds the scene's world (see the module documentation for what it is given).
        pub fn build(scene: &Scene, options: &EngineOptions) -> EngineWorld {
            let (e, r) = (&scene.engine, &scene.engine.own.rapier2d);
            let mut notes = Vec::new();
            let mut physics = PhysicsWorld::new();
            physics.gravity = vector(scene.gravity.x, scene.gravity.y);
            let p = &mut physics.integration_parameters;
            p.dt = e.dt as Real;
            p.num_solver_iterations = r.solver_iterations;
            p.static_contact_softness = SpringCoefficients::new(
                r.static_contact_natural_frequency as Real,
                r.static_contact_damping_ratio as Real,
            );
            p.normalized_max_linear_velocity = Real::MAX;
            if scene.obstacles.iter().any(Line::is_moving) {
                // Kinematic contacts use `contact_softness` (see the module documentation).
                p.contact_softness = p.static_contact_softness;
            }

            let restitution = options.override_restitution.unwrap_or(scene.contact.restitution) as Real;
            let mu = options.override_mu.unwrap_or(scene.contact.mu) as Real;

            let s = &scene.initial;
            let rb = RigidBodyBuilder::dynamic()
                .translation(vector(s.position.x, s.position.y))
                .rotation(s.angle as Real)
                .linvel(vector(s.velocity.x, s.velocity.y))
                .angvel(s.omega as Real)
                .linear_damping(0.0)
                .angular_damping(0.0)
                .can_sleep(false)
                .ccd_enabled(r.ccd)
                .allow_fast_rotation(true);
            let body = physics.bodies.insert(rb);

            let (mass, inertia) = (scene.body.mass as Real, scene.body.inertia as Real);
            if !(mass.is_normal() && inertia.is_normal() && mass.is_finite() && inertia.is_finite()) {
                notes.push(EngineNote::MassNotNormal { mass: scene.body.mass, inertia: scene.body.inertia });
            }
            let wanted = CollisionShape::for_shape(&scene.body.shape, e.polygon_vertices);
            let (shared, shape) = collider_shape(&wanted, &mut notes);
            let collider = ColliderBuilder::new(shared)
                .mass_properties(MassProperties::new(Vector::ZERO, mass, inertia))
                .restitution(restitution)
                .restitution_combine_rule(CoefficientCombineRule::Max)
                .friction(mu)
                .friction_combine_rule(CoefficientCombineRule::Max);
            let body_collider = physics.colliders.insert_with_parent(collider, body, &mut physics.bodies);

            let mut kinematic = Vec::with_capacity(scene.obstacles.len());
            let mut obstacles = Vec::with_capacity(scene.obstacles.len());
            for line in &scene.obstacles {
                let start = line.at(0.0).point;
                let c = ColliderBuilder::new(SharedShape::halfspace(vector(line.normal.x, line.normal.y)))
                    .restitution(restitution)
                    .restitution_combine_rule(CoefficientCombineRule::Max)
                    .friction(mu)
                    .friction_combine_rule(CoefficientCombineRule::Max);
                if line.is_moving() {
                    let rb = RigidBodyBuilder::kinematic_position_based()
                        .translation(vector(start.x, start.y))
                        .can_sleep(false);
                    let h = physics.bodies.insert(rb);
                    // No mass: a kinematic body's motion is prescribed anyway.
                    let c = c.density(0.0);
                    obstacles.push(physics.colliders.insert_with_parent(c, h, &mut physics.bodies));
                    kinematic.push(Some(h));
                } else {
                    obstacles.push(physics.colliders.insert(c.translation(vector(start.x, start.y))));
                    kinematic.push(None);
                }
            }
            let moving = kinematic.iter().enumerate().filter_map(|(i, h)| h.map(|h| (i, h))).collect();

            let rot = physics.bodies[body].rotation();
            let rotation = (rot.cos() as f64, rot.sin() as f64);
            EngineWorld {
                physics,
                body,
                body_collider,
                obstacles,
                kinematic,
                moving,
                previous_velocity: scene.obstacles.iter().map(|l| l.velocity_at(0.0)).collect(),
                steps: 0,
                dt: e.dt,
                shape,
                notes,
                lines: scene.obstacles.clone(),
                angle: s.angle,
                rotation,
            }
        }

        impl Backend for EngineWorld {
            fn step(&mut self) {
                if !self.moving.is_empty() {
                    // The pose at the end of this step; rapier derives the step's velocity from it.
                    let t1 = (self.steps + 1) as f64 * self.dt;
                    for &(i, h) in &self.moving {
                        let line = &self.lines[i];
                        let p = line.point + line.motion.displacement(t1);
                        let rb = &mut self.physics.bodies[h];
                        if self.steps > 0 {
                            self.previous_velocity[i] = to_f64(rb.linvel());
                        }
                        rb.set_next_kinematic_translation(vector(p.x, p.y));
                    }
                }
                self.physics.step();
                self.steps += 1;
                let rot = self.physics.bodies[self.body].rotation();
                let (c1, s1) = (rot.cos() as f64, rot.sin() as f64);
                let (c0, s0) = self.rotation;
                self.angle += (s1 * c0 - c1 * s0).atan2(c1 * c0 + s1 * s0);
                self.rotation = (c1, s1);
            }

            fn state(&self) -> BodyState {
                let rb = &self.physics.bodies[self.body];
                BodyState {
                    position: Point2::from(to_f64(rb.translation())),
                    angle: self.angle,
                    velocity: to_f64(rb.linvel()),
                    omega: rb.angvel() as f64,
                }
            }

            fn contact(&self, i: usize, pre: &BodyState, post: &BodyState) -> StepContact {
                let mut out = StepContact::default();
                let Some(pair) = self.physics.narrow_phase.contact_pair(self.body_collider, self.obstacles[i]) else {
                    return out;
                };
                let line = &self.lines[i];
                // The velocity rapier gave the line over this step, and over the previous one (see
                // `engine::contact`); zero for a fixed line.
                let u = self.kinematic[i].map_or(Vector2::zeros(), |h| to_f64(self.physics.bodies[h].linvel()));
                let u0 = self.previous_velocity[i];
                out.line_velocity = u;
                out.line_velocity_pre = u0;
                // The solver pushes collider1 along -normal with `tangent = (n_y, -n_x)` times the tangent
                // impulse, and collider2 the opposite way.
                let body_first = pair.collider1 == self.body_collider;
                let sign = if body_first { -1.0 } else { 1.0 };
                // Rotations of the start and end poses, computed at the first solver contact only (the pair of
                // a half-space always exists, mostly without contacts).
                let mut rotations = None;
                for m in pair.solver_manifolds() {
                    let n = to_f64(m.data.normal);
                    let t = Vector2::new(n.y, -n.x);
                    for sc in &m.data.solver_contacts {
                        let Some(pt) = m.points.get(sc.contact_indices()[0] as usize) else {
                            continue;
                        };
                        let (r0, r1) = *rotations.get_or_insert_with(|| (pre.rotation(), post.rotation()));
                        let lambda = pt.data.impulse as f64;
                        let tau = pt.data.tangent_impulse.x as f64;
                        let impulse = (n * lambda - t * tau) * sign;
                        let lambda_h = impulse.dot(&line.tangent);
                        out.impulse += lambda;
                        out.lambda_n += impulse.dot(&line.normal);
                        out.lambda_h += lambda_h;
                        // The body's anchor is in its centre-of-mass frame; the material point is followed from
                        // the step's start pose to its end pose.
                        let a = if body_first { sc.anchor1 } else { sc.anchor2 };
                        let a = Vector2::new(a.x as f64, a.y as f64);
                        let (lever0, lever1) = (r0 * a, r1 * a);
                        out.weighted_point += (pre.position.coords + lever0) * lambda;
                        let slip0 = line.tangent.dot(&(pre.point_velocity(&lever0) - u0));
                        let slip1 = line.tangent.dot(&(post.point_velocity(&lever1) - u));
                        out.weighted_slip += slip1 * lambda;
                        // Trapezoid over the step (see `engine::contact`).
                        out.friction_work += lambda_h * 0.5 * (slip0 + slip1);
                    }
                }
                out
            }

            fn collision_shape(&self) -> &CollisionShape {
                &self.shape
            }

            fn take_notes(&mut self) -> Vec<EngineNote> {
                std::mem::take(&mut self.notes)
            }

            fn failure(&self) -> Option<EngineStop> {
                let q = self.physics.quarantine();
                (!q.is_empty())
                    .then(|| EngineStop::Quarantined { bodies: q.bodies().len(), colliders: q.colliders().len() })
            }
        }
    };
}

/// The adapter over `rapier2d` (`f32`).
#[allow(clippy::unnecessary_cast)]
pub mod rapier_f32 {
    rapier_adapter!(rapier2d);
}

/// The adapter over `rapier2d-f64` (`f64`).
#[allow(clippy::unnecessary_cast)]
pub mod rapier_f64 {
    rapier_adapter!(rapier2d_f64);
}
