//! The reference an engine is compared with: the exact model under the engine's own kind of law.

use crate::analytic::{self, AnalyticRun};
use crate::model::{ContactLaw, FrictionModel, ImpactLaw};
use crate::scene::Scene;

/// The like-for-like law of the engines the harness runs, with the scene's `e` and `mu`: Newton's restitution
/// with Coulomb friction (frictionless when `mu = 0`).
///
/// Every engine here is impulse-based and resolves a contact at velocity level: a restitution bias on the
/// normal relative velocity (`gN'_E = -e gN'_A`, Newton's kinematic law) and a friction impulse clamped to
/// `mu` times the normal one (Coulomb), so they share this one reference. The scene's own law is run as well
/// ([`super::analytic`]); the difference between the two runs is a difference of laws, the difference between
/// the reference and an engine is that engine's solver.
pub fn reference_law(scene: &Scene) -> ContactLaw {
    let mu = scene.contact.mu;
    ContactLaw {
        law: ImpactLaw::Newton,
        friction: if mu > 0.0 { FrictionModel::Coulomb } else { FrictionModel::None },
        restitution: scene.contact.restitution,
        mu,
    }
}

/// The exact run the engines are compared with: the scene under [`reference_law`]. The scene's own run is that
/// run when the laws are the same (the model is deterministic), and is reused when given.
pub fn reference(scene: &Scene, own: Option<&AnalyticRun>) -> AnalyticRun {
    let law = reference_law(scene);
    match own {
        Some(run) if run.law == law => run.clone(),
        _ => analytic::simulate_with(scene, &law),
    }
}
