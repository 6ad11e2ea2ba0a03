//! The static ranges engine settings share (the scene's other limits are in `scene::limits`, which re-exports
//! these).

/// Largest solver iterations (or sub-steps) per engine step.
pub const MAX_SOLVER_ITERATIONS: usize = 1000;
/// Damping ratio of an engine's soft contact (rapier's `static_contact_damping_ratio`, Box2D's
/// `damping_ratio`): both engines default to 10; beyond 100 times that, the contact is all damper and no
/// spring.
pub const DAMPING_RATIO: (f64, f64) = (0.0, 1e3);
/// Contact stiffness as a natural frequency (Hz): from a contact softer than any step resolves to one stiffer
/// than 10^5 Hz, beyond the step rate of any scene here.
pub const CONTACT_FREQUENCY: (f64, f64) = (1e-3, 1e5);
/// Largest speed at which a solver may push an overlap apart (m/s): the scene's largest speed.
pub const MAX_PUSH_OUT_SPEED: f64 = 1e5;
