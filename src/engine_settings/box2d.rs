//! Box2D v3's own settings (`[engine.box2d]`). Defaults are Box2D's own (`b2DefaultWorldDef`, the 4 sub-steps
//! its samples use): they are the engine as shipped, and none of them is something the scene asks for
//! differently (what the scene does ask for, such as bouncing at any speed, the adapter fixes, see
//! `engine::box2d`).

use super::field::{Brief, Field, Role, Value};
use super::limits::{CONTACT_FREQUENCY, DAMPING_RATIO, MAX_PUSH_OUT_SPEED, MAX_SOLVER_ITERATIONS};

engine_settings! {
    /// Box2D v3's own settings (`[engine.box2d]`); the shared `[engine]` settings apply to it too.
    pub struct Box2dSettings for "box2d" {
        /// Sub-steps per step (`b2World_Step`'s `subStepCount`).
        substeps: usize = 4,
            Field::new("sub-steps", "Box2D recommends 4 and its samples use 4")
                .range(1.0, MAX_SOLVER_ITERATIONS as f64)
                .role(Role::Substeps)
                .brief(Brief::Before("substeps"))
                .sweep(&[Value::Count(1), Value::Count(2), Value::Count(4), Value::Count(8)]);
        /// `b2WorldDef::contactHertz` (Hz): stiffness of the soft contact. Box2D gives contacts with a static
        /// body (every fixed line) twice this, and caps it at a quarter (static) or an eighth of the sub-step
        /// rate (`b2World_Step`, physics_world.c).
        contact_hertz: f64 = 30.0,
            Field::new("Hz", "Box2D's default (b2DefaultWorldDef)")
                .range(CONTACT_FREQUENCY.0, CONTACT_FREQUENCY.1)
                .role(Role::ContactStiffness)
                .brief(Brief::After("contacts"))
                .sweep(&[Value::Real(30.0), Value::Real(60.0)]);
        /// `b2WorldDef::contactDampingRatio` (non-dimensional).
        damping_ratio: f64 = 10.0,
            Field::new("", "Box2D's default (b2DefaultWorldDef)")
                .range(DAMPING_RATIO.0, DAMPING_RATIO.1)
                .brief(Brief::After("damping"));
        /// `b2WorldDef::contactSpeed` (m/s): the largest speed at which the solver pushes an overlap apart
        /// (`contactPushMaxVelocity` in Box2D 3.0).
        push_out_speed: f64 = 3.0,
            Field::new("m/s", "Box2D's default (b2DefaultWorldDef)")
                .range(0.0, MAX_PUSH_OUT_SPEED)
                .brief(Brief::After("push-out"));
        /// The body is a bullet (`b2BodyDef::isBullet`): continuous collision against every body, not only
        /// static ones.
        ccd: bool = false,
            Field::new("", "Box2D's default: the scenes' bodies move far less than their size per step")
                .role(Role::Ccd)
                .brief(Brief::WhenOn("bullet"))
                .was("ccd");
    }
}
