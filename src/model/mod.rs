//! The vocabulary every stage shares: contact laws, regimes, contact modes, shape features, engines, sides, the
//! body's state and the integrator's settings.
//!
//! This module sits at the bottom of the crate and imports nothing from it: the scene file, both sides and
//! every output speak these words. A named value's name is spelled once, in its declaration
//! (`named_enum!`); files, command line and reports all take it from there.

#[macro_use]
mod named;
mod contact;
mod engine;
pub(crate) mod feature;
mod integration;
mod law;
mod precision;
mod side;
mod state;

pub use contact::{ContactMode, TransitionKind};
pub use engine::EngineId;
pub use feature::Feature;
pub use integration::{FlightMethod, Tolerance};
pub use law::{ContactLaw, FrictionModel, ImpactLaw, Regime};
pub use named::UnknownName;
pub use precision::Precision;
pub use side::Side;
pub use state::BodyState;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_through_serde_and_from_str() {
        for r in Regime::ALL {
            let json = serde_json::to_string(&r).unwrap();
            assert_eq!(json, format!("\"{}\"", r.name()));
            assert_eq!(serde_json::from_str::<Regime>(&json).unwrap(), r);
            assert_eq!(r.name().parse::<Regime>(), Ok(r));
        }
        let e = serde_json::from_str::<ImpactLaw>("\"hooke\"").unwrap_err().to_string();
        println!("{e}");
        assert!(e.contains("unknown variant `hooke`, expected one of `newton`, `poisson`, `stronge`"), "{e}");
        assert_eq!(ContactMode::SlipNegative.to_string(), "slip-negative");
        assert_eq!(
            Side::ALL,
            [Side::Analytic, Side::Reference, Side::Engine(EngineId::Rapier2d), Side::Engine(EngineId::Box2d)]
        );
        for side in Side::ALL {
            assert_eq!(side.name().parse::<Side>(), Ok(side));
            assert_eq!(serde_json::to_string(&side).unwrap(), format!("\"{side}\""));
        }
    }
}
