//! The scene under every law and friction model: the summary's `laws` table, the impulse figures, the
//! observations.

use rayon::prelude::*;

use crate::analytic::{self, AnalyticRun};
use crate::model::{ContactLaw, FrictionModel, ImpactLaw};
use crate::scene::Scene;

/// The scene under every law and friction model, in parallel. A variant equal to a run already made is that run
/// (the model is deterministic), and so is a variant under which a run is the same
/// ([`AnalyticRun::same_under`]: no impact, same persistent friction).
pub fn every_law(scene: &Scene, analytic: &AnalyticRun, reference: &AnalyticRun) -> Vec<AnalyticRun> {
    let variants: Vec<ContactLaw> = ImpactLaw::ALL
        .iter()
        .flat_map(|&law| FrictionModel::ALL.iter().map(move |&friction| ContactLaw { law, friction, ..scene.contact }))
        .collect();
    let mu = scene.contact.mu;
    // Without impacts, the frictionless variants share one run, which neither made run may be.
    let frictionless = ContactLaw { friction: FrictionModel::None, ..scene.contact };
    let base = (analytic.impacts.is_empty()
        && !analytic.same_under(&frictionless, mu)
        && !reference.same_under(&frictionless, mu))
    .then(|| analytic::simulate_with(scene, &frictionless));
    let made: Vec<&AnalyticRun> = [analytic, reference].into_iter().chain(base.as_ref()).collect();
    variants
        .par_iter()
        .map(|law| match made.iter().find(|r| r.law == *law) {
            Some(run) => (*run).clone(),
            None => match made.iter().find(|r| r.same_under(law, mu)) {
                Some(run) => AnalyticRun { law: *law, ..(*run).clone() },
                None => analytic::simulate_with(scene, law),
            },
        })
        .collect()
}
