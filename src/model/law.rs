//! Contact laws: the restitution law, the friction model, and what an impact did tangentially.

use serde::{Deserialize, Serialize};

named_enum! {
    /// The restitution law that ends the expansion phase of an impact.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum ImpactLaw {
        /// Newton's kinematic law: `gN'_E = -e gN'_A`.
        Newton = "newton",
        /// Poisson's kinetic law: `Lambda_NE = e Lambda_NC`.
        Poisson = "poisson",
        /// Stronge's energetic law: `W_E = -e^2 W_C` for the work of the normal impulse.
        Stronge = "stronge",
    }
}

named_enum! {
    /// How the tangential impulse is decided.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum FrictionModel {
        /// Frictionless: `Lambda_H = 0` (section 4.1).
        None = "none",
        /// The paper's adherence: the contact point stops tangentially at the end of compression and stays
        /// stopped (sections 4.2.1, 4.2.3), whatever impulse that needs.
        Adherence = "adherence",
        /// The paper's sliding: `Lambda_H = -s mu Lambda_N` with `s` the sign of `gH'_A`, throughout
        /// (sections 4.2.2, 4.2.4), whether or not the slip would stop.
        Sliding = "sliding",
        /// Coulomb's law at every instant of the impact (Darboux-Keller integration in normal-impulse space).
        Coulomb = "coulomb",
    }
}

/// A complete contact law: restitution law, friction model and their coefficients.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactLaw {
    /// The restitution law.
    pub law: ImpactLaw,
    /// The friction model.
    pub friction: FrictionModel,
    /// Coefficient of restitution `e` in `[0, 1]` (its meaning depends on `law`).
    pub restitution: f64,
    /// Coulomb friction coefficient `mu >= 0`.
    pub mu: f64,
}

named_enum! {
    /// What happened tangentially during an impact.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
    pub enum Regime {
        /// No friction.
        Frictionless = "frictionless",
        /// The paper's assumed adherence.
        Adherence = "adherence",
        /// The paper's assumed sliding.
        Sliding = "sliding",
        /// Coulomb: slip in one direction throughout.
        Slip = "slip",
        /// Coulomb: no tangential velocity throughout (`gH'_A = 0` and `|B| <= mu C`).
        Stick = "stick",
        /// Coulomb: slip that comes to a stop and sticks.
        SlipStick = "slip-stick",
        /// Coulomb: slip that stops and restarts in the opposite direction (`|B| > mu C`).
        SlipReversal = "slip-reversal",
    }
}
