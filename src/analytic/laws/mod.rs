//! Impact maps: from the approach velocities and the effective inverse mass `G` to the impulses of the
//! compression and expansion phases.
//!
//! All maps work in contact coordinates. With `Lambda = (Lambda_N, Lambda_H)` the impulse accumulated since the
//! start of the impact, the contact velocities are, by eq. (17)-(18),
//!
//! ```text
//! g'(Lambda) = g'_A + G Lambda,   G = [[A, B], [B, C]]   (eq. (19))
//! ```
//!
//! Compression ends where `gN' = 0` (eq. (13)); the *law* decides where expansion ends:
//! - [`ImpactLaw::Newton`]: `gN'_E = -e gN'_A` (kinematic, section 3);
//! - [`ImpactLaw::Poisson`]: `Lambda_NE = e Lambda_NC` (kinetic, section 3);
//! - [`ImpactLaw::Stronge`]: the work of the normal impulse in expansion is `e^2` times (minus) its work in
//!   compression (energetic; Stronge 1990, "Rigid body collisions with friction", Proc. R. Soc. A 431).
//!
//! The *friction model* decides how `Lambda_H` grows with `Lambda_N`: not at all ([`FrictionModel::None`]), as
//! the paper's assumed adherence or sliding ([`FrictionModel::Adherence`], [`FrictionModel::Sliding`], sections
//! 4.2.1-4.2.4, see [`assumed`]), or by Coulomb's law applied at every instant of the impact, with stick, slip
//! and slip reversal found on the way ([`FrictionModel::Coulomb`], see [`darboux_keller`]).

pub mod assumed;
pub mod complementarity;
pub mod darboux_keller;

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// The restitution law that ends the expansion phase.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ImpactLaw {
    /// Newton's kinematic law: `gN'_E = -e gN'_A`.
    Newton,
    /// Poisson's kinetic law: `Lambda_NE = e Lambda_NC`.
    Poisson,
    /// Stronge's energetic law: `W_E = -e^2 W_C` for the work of the normal impulse.
    Stronge,
}

impl ImpactLaw {
    pub const ALL: [ImpactLaw; 3] = [ImpactLaw::Newton, ImpactLaw::Poisson, ImpactLaw::Stronge];

    pub fn name(self) -> &'static str {
        match self {
            ImpactLaw::Newton => "newton",
            ImpactLaw::Poisson => "poisson",
            ImpactLaw::Stronge => "stronge",
        }
    }
}

/// How the tangential impulse is decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FrictionModel {
    /// Frictionless: `Lambda_H = 0` (section 4.1).
    None,
    /// The paper's adherence: the contact point stops tangentially at the end of compression and stays stopped
    /// (sections 4.2.1, 4.2.3), whatever impulse that needs.
    Adherence,
    /// The paper's sliding: `Lambda_H = -s mu Lambda_N` with `s` the sign of `gH'_A`, throughout
    /// (sections 4.2.2, 4.2.4), whether or not the slip would stop.
    Sliding,
    /// Coulomb's law at every instant of the impact (Darboux-Keller integration in normal-impulse space).
    Coulomb,
}

impl FrictionModel {
    pub const ALL: [FrictionModel; 4] =
        [FrictionModel::None, FrictionModel::Adherence, FrictionModel::Sliding, FrictionModel::Coulomb];

    pub fn name(self) -> &'static str {
        match self {
            FrictionModel::None => "none",
            FrictionModel::Adherence => "adherence",
            FrictionModel::Sliding => "sliding",
            FrictionModel::Coulomb => "coulomb",
        }
    }
}

/// A complete contact law: restitution law, friction model and their coefficients.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactLaw {
    pub law: ImpactLaw,
    pub friction: FrictionModel,
    /// Coefficient of restitution `e` in `[0, 1]` (its meaning depends on `law`).
    pub restitution: f64,
    /// Coulomb friction coefficient `mu >= 0`.
    pub mu: f64,
}

/// What happened tangentially during an impact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Regime {
    /// No friction.
    Frictionless,
    /// The paper's assumed adherence.
    Adherence,
    /// The paper's assumed sliding.
    Sliding,
    /// Coulomb: slip in one direction throughout.
    Slip,
    /// Coulomb: no tangential velocity throughout (gH'_A = 0 and `|B| <= mu C`).
    Stick,
    /// Coulomb: slip that comes to a stop and sticks.
    SlipStick,
    /// Coulomb: slip that stops and restarts in the opposite direction (`|B| > mu C`).
    SlipReversal,
}

impl Regime {
    pub fn name(self) -> &'static str {
        match self {
            Regime::Frictionless => "frictionless",
            Regime::Adherence => "adherence",
            Regime::Sliding => "sliding",
            Regime::Slip => "slip",
            Regime::Stick => "stick",
            Regime::SlipStick => "slip-stick",
            Regime::SlipReversal => "slip-reversal",
        }
    }
}

/// The result of one impact map.
#[derive(Clone, Debug, PartialEq)]
pub struct ImpactOutcome {
    /// `(Lambda_NC, Lambda_HC)`: impulses of the compression phase.
    pub compression: Vector2<f64>,
    /// `(Lambda_NE, Lambda_HE)`: impulses of the expansion phase.
    pub expansion: Vector2<f64>,
    /// `(gN'_C, gH'_C)` at the end of compression.
    pub velocity_c: Vector2<f64>,
    /// `(gN'_E, gH'_E)` at the end of the impact.
    pub velocity_e: Vector2<f64>,
    pub regime: Regime,
    /// Where the law's assumption is not physical (see [`assumed`]).
    pub warnings: Vec<String>,
}

impl ImpactOutcome {
    /// Total impulse `Lambda_C + Lambda_E`.
    pub fn total(&self) -> Vector2<f64> {
        self.compression + self.expansion
    }

    /// Kinetic energy change from the impulse identity `dT = 1/2 Lambda . (g'_A + g'_E)` (exact for a
    /// constant `G`: `T_E - T_A = 1/2 (g'_E - g'_A)^T G^-1 (g'_E + g'_A)` and `Lambda = G^-1 (g'_E - g'_A)`).
    pub fn delta_energy(&self, approach: &Vector2<f64>) -> f64 {
        0.5 * self.total().dot(&(approach + self.velocity_e))
    }
}

/// Resolves one impact with `G` and approach velocities `approach = (gN'_A, gH'_A)` (`gN'_A < 0`).
pub fn resolve(law: &ContactLaw, g: &Matrix2<f64>, approach: &Vector2<f64>) -> ImpactOutcome {
    let mut out = match law.friction {
        FrictionModel::Coulomb => darboux_keller::resolve(law, g, approach),
        _ => assumed::resolve(law, g, approach),
    };
    let scale = approach.norm_squared() / g.trace();
    if out.delta_energy(approach) > 1e-12 * scale {
        out.warnings.push(format!(
            "energy gained: dT = {:+.6e} J with the {} law and {} friction",
            out.delta_energy(approach),
            law.law.name(),
            law.friction.name()
        ));
    }
    out
}

/// Sign of the approach slip, 0 when there is none (then the assumed-sliding maps act frictionless).
pub(crate) fn slip_sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}
