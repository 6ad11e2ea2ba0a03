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
//! 4.2.1-4.2.4, see `assumed`), or by Coulomb's law applied at every instant of the impact, with stick, slip
//! and slip reversal found on the way ([`FrictionModel::Coulomb`], see `darboux_keller`).

pub(crate) mod assumed;
pub(crate) mod complementarity;
pub(crate) mod darboux_keller;

use crate::trace::ImpactNote;
use nalgebra::{Matrix2, Vector2};

use crate::model::{ContactLaw, FrictionModel, ImpactLaw, Regime};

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
    /// What the impact did tangentially.
    pub regime: Regime,
    /// Where the law's assumption is not physical (see `assumed`).
    pub notes: Vec<ImpactNote>,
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
        out.notes.push(ImpactNote::EnergyGained {
            delta: out.delta_energy(approach),
            law: law.law,
            friction: law.friction,
            simultaneous: false,
        });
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
