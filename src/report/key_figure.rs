//! The figure a scene page opens on: the one that shows the metric that decided the scene's verdict
//! ([`crate::gate::verdict::largest`]: of the worst verdicts the most important metric, or, when all agree, the
//! metric closest to its bound).

use crate::gate::{Metric, Verdict};
use crate::model::EngineId;

use super::figure::Figure;

/// The figures that show `metric` of `engine`, best first (names as `report::figures` and `report::contact`
/// give them); none for a metric no figure shows (an engine that did not run).
pub fn showing(metric: Metric, engine: EngineId) -> Vec<String> {
    let own = |stem: &str| format!("{stem}-{engine}");
    match metric {
        Metric::LambdaNRel => vec!["impulse_normal".into(), "contact-impacts".into()],
        Metric::LambdaHRel => vec!["impulse_tangential".into()],
        Metric::GNe | Metric::GHe | Metric::DeltaEnergy | Metric::ImpactTime => {
            vec![own("impact_errors"), "impulse_normal".into()]
        }
        Metric::MissingImpacts | Metric::ExtraImpacts => vec!["contact-impacts".into(), "gap".into()],
        Metric::PositionMax | Metric::AngleMax => vec![own("errors")],
        Metric::EnergyDrift => vec!["energy".into(), own("errors")],
        Metric::MaxPenetration => vec!["gap".into()],
        Metric::StickingTime
        | Metric::SlidingTime
        | Metric::TransitionTime
        | Metric::MissingTransitions
        | Metric::ExtraTransitions => vec!["contact-slip".into(), "contact-friction-force".into()],
        Metric::ContactTime => vec!["contact-normal-force".into(), "gap".into()],
        Metric::FrictionWork => vec!["contact-friction-work".into()],
        Metric::NormalForceRel => vec!["contact-normal-force".into()],
        Metric::CycleWorkRel => vec!["contact-cycle-work".into(), "contact-friction-work".into()],
        Metric::EngineRun | Metric::NotCompared => Vec::new(),
    }
}

/// The deciding verdict and the figure of `figures` that shows its metric, if the scene was judged and a figure
/// shows it.
pub fn key_figure<'a>(figures: &'a [Figure], verdicts: &'a [Verdict]) -> Option<(&'a Verdict, &'a Figure)> {
    let deciding = crate::gate::verdict::largest(verdicts)?;
    let figure = showing(deciding.metric, deciding.engine)
        .into_iter()
        .find_map(|name| figures.iter().find(|f| f.name == name))?;
    Some((deciding, figure))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_metric_but_the_run_itself_has_a_figure() {
        for m in Metric::ALL {
            let names = showing(m, EngineId::Box2d);
            println!("{m}: {names:?}");
            assert_eq!(names.is_empty(), matches!(m, Metric::EngineRun | Metric::NotCompared), "{m}");
        }
        assert_eq!(showing(Metric::PositionMax, EngineId::Rapier2d), ["errors-rapier2d"]);
    }
}
