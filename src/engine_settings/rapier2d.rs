//! rapier2d's own settings (`[engine.rapier2d]`): the fields of `IntegrationParameters` and the body that the
//! scene may set. Defaults are rapier's own where the harness has no reason to differ; each says why.

use super::field::{Brief, Field, Role, Value};
use super::limits::{CONTACT_FREQUENCY, DAMPING_RATIO, MAX_SOLVER_ITERATIONS};
use crate::model::Precision;

engine_settings! {
    /// rapier2d's own settings (`[engine.rapier2d]`); the shared `[engine]` settings apply to it too.
    pub struct Rapier2dSettings for "rapier2d" {
        /// Which build runs the scene: the crate `rapier2d` (`f32`) or `rapier2d-f64` (`f64`).
        precision: Precision = Precision::F64,
            Field::new("", "f64 keeps the engine's rounding far below the deviations the harness measures; f32 is \
                the build games ship, swept beside it")
                .role(Role::Precision)
                .brief(Brief::Lead)
                .was("precision")
                .sweep(&[Value::Precision(Precision::F32), Value::Precision(Precision::F64)]);
        /// `IntegrationParameters::num_solver_iterations`: solver iterations (substeps) per step.
        solver_iterations: usize = 8,
            Field::new("iterations", "rapier's default is 4; 8 resolves the paper's grazing impacts of a 1 ms step \
                without changing an impact's time")
                .range(1.0, MAX_SOLVER_ITERATIONS as f64)
                .role(Role::Substeps)
                .brief(Brief::Before("iterations"))
                .was("solver_iterations")
                .sweep(&[Value::Count(1), Value::Count(2), Value::Count(4), Value::Count(8)]);
        /// Full ("bullet") continuous collision detection on the body (`RigidBodyBuilder::ccd_enabled`); fast
        /// bodies are swept against fixed colliders even without it.
        ccd: bool = false,
            Field::new("", "rapier's default: the scenes' bodies move far less than their size per step")
                .role(Role::Ccd)
                .brief(Brief::WhenOn("ccd"))
                .was("ccd")
                .sweep(&[Value::Flag(false)]);
        /// `IntegrationParameters::static_contact_softness.natural_frequency` (Hz): stiffness of the soft
        /// contact constraint against a fixed collider (every contact here; contacts with moving lines, which
        /// rapier would give its `contact_softness`, get the same values).
        static_contact_natural_frequency: f64 = 60.0,
            Field::new("Hz", "rapier's default")
                .range(CONTACT_FREQUENCY.0, CONTACT_FREQUENCY.1)
                .role(Role::ContactStiffness)
                .brief(Brief::After("contacts"))
                .was("static_contact_natural_frequency");
        /// `IntegrationParameters::static_contact_softness.damping_ratio` (non-dimensional).
        static_contact_damping_ratio: f64 = 10.0,
            Field::new("", "rapier's default")
                .range(DAMPING_RATIO.0, DAMPING_RATIO.1)
                .was("static_contact_damping_ratio");
    }
}
