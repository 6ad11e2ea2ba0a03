//! The paper's impact maps with an *assumed* tangential regime (sections 4.1 and 4.2.1-4.2.4), plus Stronge's
//! law under the same assumptions.
//!
//! Each phase is a straight line in impulse space, `Lambda_H = r Lambda_N`, so every map is closed form:
//!
//! | friction  | compression `Lambda_C`                                       | expansion ratio `r_E` |
//! |-----------|--------------------------------------------------------------|-----------------------|
//! | none      | `Lambda_NC = -gN'_A / A` (4.1)                                | 0                     |
//! | adherence | `G Lambda_C = -g'_A`, i.e. `gN'_C = gH'_C = 0` (4.2.1, 4.2.3) | `-B/C` (eq. (20))     |
//! | sliding   | `Lambda_NC = -gN'_A/(A - s mu B)`, `Lambda_HC = -s mu Lambda_NC` (4.2.2, eq. (21)) | `-s mu` |
//!
//! and the expansion's normal impulse follows from the law, with `k = A + B r_E` the rate of `gN'` along the
//! expansion path: Newton `Lambda_NE = -e gN'_A / k` (4.2.1, and 4.2.2 with the printed typo fixed),
//! Poisson `Lambda_NE = e Lambda_NC` (4.2.3, 4.2.4), Stronge `Lambda_NE = e sqrt(2 |W_C| / k)` with
//! `W_C = gN'_A Lambda_NC / 2` the (negative) work of the normal impulse in compression.
//!
//! The assumptions are checked, not enforced: notes report adherence that needs more than `mu Lambda_N`,
//! sliding whose slip would change sign, and negative normal impulses.

use crate::trace::{ImpactNote, ImpactPhase};
use nalgebra::{Matrix2, Vector2};

use super::{slip_sign, ContactLaw, FrictionModel, ImpactLaw, ImpactOutcome, Regime};

/// Resolves an impact with the friction model `law.friction` (`None`, `Adherence` or `Sliding`).
pub fn resolve(law: &ContactLaw, g: &Matrix2<f64>, approach: &Vector2<f64>) -> ImpactOutcome {
    let (a, b, c) = (g[(0, 0)], g[(0, 1)], g[(1, 1)]);
    let (e, mu) = (law.restitution, law.mu);
    let s = slip_sign(approach.y);
    let mut notes = Vec::new();

    // Compression: the impulse that brings gN' to zero along the assumed path.
    let (compression, r_e, regime) = match law.friction {
        FrictionModel::Adherence => {
            // 4.2.1 / 4.2.3: G Lambda_C = -g'_A. The paper prints Lambda_HC = -(A Lambda_NC + gN'_C)/B; the
            // second row of eq. (17) with gH'_C = 0 gives the symmetric form used here (no division by B).
            let det = a * c - b * b;
            let ln = (b * approach.y - c * approach.x) / det;
            let lh = (b * approach.x - a * approach.y) / det;
            (Vector2::new(ln, lh), -b / c, Regime::Adherence)
        }
        FrictionModel::Sliding => {
            let k = a - s * mu * b;
            let ln = if k != 0.0 { -approach.x / k } else { 0.0 };
            if k <= 0.0 {
                notes.push(ImpactNote::SlidingMapDegenerate { k });
            }
            let regime = if s == 0.0 { Regime::Frictionless } else { Regime::Sliding };
            (Vector2::new(ln, -s * mu * ln), -s * mu, regime)
        }
        FrictionModel::None | FrictionModel::Coulomb => (Vector2::new(-approach.x / a, 0.0), 0.0, Regime::Frictionless),
    };
    let velocity_c = approach + g * compression;

    // Expansion along Lambda_H = r_E Lambda_N, ended by the law.
    let k = a + b * r_e;
    let ln_e = match law.law {
        ImpactLaw::Newton => -e * approach.x / k,
        ImpactLaw::Poisson => e * compression.x,
        ImpactLaw::Stronge => {
            let work_c = 0.5 * approach.x * compression.x;
            if k > 0.0 {
                e * (2.0 * work_c.abs() / k).sqrt()
            } else {
                notes.push(ImpactNote::StrongeExpansionUndefined { k });
                0.0
            }
        }
    };
    let expansion = Vector2::new(ln_e, r_e * ln_e);
    let velocity_e = velocity_c + g * expansion;

    for (phase, lam) in [(ImpactPhase::Compression, compression), (ImpactPhase::Expansion, expansion)] {
        if lam.x < 0.0 {
            notes.push(ImpactNote::NegativeNormalImpulse { phase, lambda_n: lam.x });
        }
        if law.friction == FrictionModel::Adherence && lam.y.abs() > mu * lam.x.max(0.0) * (1.0 + 1e-12) {
            notes.push(ImpactNote::AdherenceExceedsFriction { phase, lambda_h: lam.y.abs(), limit: mu * lam.x });
        }
    }
    if law.friction == FrictionModel::Sliding && s != 0.0 {
        for (phase, v) in [(ImpactPhase::Compression, velocity_c.y), (ImpactPhase::Expansion, velocity_e.y)] {
            if s * v < 0.0 {
                notes.push(ImpactNote::SlidingReverses { phase, from: approach.y, to: v });
                break;
            }
        }
    }

    ImpactOutcome { compression, expansion, velocity_c, velocity_e, regime, notes }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `G` of a disk of radius 0.5 m, mass 1 kg, `I = m R^2 / 2` hit at its bottom: `A = 1/m`, `B = 0`,
    /// `C = 1/m + R^2/I = 3`.
    fn disk() -> Matrix2<f64> {
        Matrix2::new(1.0, 0.0, 0.0, 3.0)
    }

    fn law(law: ImpactLaw, friction: FrictionModel, e: f64, mu: f64) -> ContactLaw {
        ContactLaw { law, friction, restitution: e, mu }
    }

    fn run(l: ContactLaw, g: &Matrix2<f64>, approach: Vector2<f64>) -> ImpactOutcome {
        let o = resolve(&l, g, &approach);
        println!(
            "{} / {}: Lambda_C {:?}, Lambda_E {:?}, g'_E {:?}, regime {}, notes {:?}",
            l.law, l.friction, o.compression, o.expansion, o.velocity_e, o.regime, o.notes
        );
        o
    }

    #[test]
    fn frictionless_newton_poisson_and_stronge_agree_on_a_constant_g() {
        // Section 4.1: with no friction the three laws coincide, gN'_E = -e gN'_A.
        let approach = Vector2::new(-2.0, 0.7);
        for l in ImpactLaw::ALL {
            let o = run(law(l, FrictionModel::None, 0.6, 0.3), &disk(), approach);
            assert!((o.compression.x - 2.0).abs() < 1e-15 && o.compression.y == 0.0);
            assert!((o.velocity_e.x - 1.2).abs() < 1e-14, "gN'_E = -e gN'_A");
            assert_eq!((o.velocity_e.y, o.regime), (0.7, Regime::Frictionless));
            assert!(o.notes.is_empty());
        }
    }

    #[test]
    fn adherence_stops_the_contact_point_and_flags_an_impulse_beyond_mu() {
        // 4.2.1: gN'_C = gH'_C = 0 after compression, and the expansion keeps gH' = 0 (r_E = -B/C).
        let g = Matrix2::new(1.5, 0.4, 0.4, 2.0);
        let o = run(law(ImpactLaw::Newton, FrictionModel::Adherence, 0.5, 1.0), &g, Vector2::new(-1.0, 0.3));
        assert!(o.velocity_c.norm() < 1e-15, "the contact point stops: {:?}", o.velocity_c);
        assert!((o.velocity_e.x - 0.5).abs() < 1e-15 && o.velocity_e.y.abs() < 1e-15);
        assert_eq!(o.regime, Regime::Adherence);
        assert!(o.notes.is_empty(), "|Lambda_H| <= mu Lambda_N at mu = 1");
        // The same impact at mu = 0.05 needs more friction than Coulomb allows: reported, not enforced.
        let o = run(law(ImpactLaw::Newton, FrictionModel::Adherence, 0.5, 0.05), &g, Vector2::new(-1.0, 0.3));
        assert!(o.notes.iter().any(|n| matches!(n, ImpactNote::AdherenceExceedsFriction { .. })), "{:?}", o.notes);
    }

    #[test]
    fn sliding_follows_minus_mu_and_flags_a_reversal() {
        // 4.2.2 / eq. (21): Lambda_H = -s mu Lambda_N in both phases, Lambda_NC = -gN'_A / (A - s mu B).
        let (mu, approach) = (0.2, Vector2::new(-1.0, 2.0));
        let o = run(law(ImpactLaw::Poisson, FrictionModel::Sliding, 0.5, mu), &disk(), approach);
        assert!((o.compression.x - 1.0).abs() < 1e-15 && (o.compression.y + mu).abs() < 1e-15);
        assert!((o.expansion.x - 0.5).abs() < 1e-15, "Poisson: Lambda_NE = e Lambda_NC");
        assert!((o.expansion.y + mu * 0.5).abs() < 1e-15);
        assert_eq!(o.regime, Regime::Sliding);
        assert!(o.notes.is_empty(), "the slip stays positive: 2 - 3 * 0.3 > 0");
        // A slow slip would stop and reverse under the assumed sliding: flagged.
        let o = run(law(ImpactLaw::Poisson, FrictionModel::Sliding, 0.5, mu), &disk(), Vector2::new(-1.0, 0.1));
        assert!(o.notes.iter().any(|n| matches!(n, ImpactNote::SlidingReverses { .. })), "{:?}", o.notes);
        // No slip at all: the sliding map has no direction and acts frictionless.
        let o = run(law(ImpactLaw::Poisson, FrictionModel::Sliding, 0.5, mu), &disk(), Vector2::new(-1.0, 0.0));
        assert_eq!((o.regime, o.compression.y), (Regime::Frictionless, 0.0));
    }

    #[test]
    fn stronge_restores_e_squared_of_the_compression_work() {
        // Along a straight path the normal impulse's expansion work is e^2 times minus its compression work.
        let g = Matrix2::new(1.5, 0.4, 0.4, 2.0);
        let (e, approach) = (0.7, Vector2::new(-1.0, 0.3));
        let o = run(law(ImpactLaw::Stronge, FrictionModel::Adherence, e, 1.0), &g, approach);
        // gN' is linear in Lambda_N on each phase, so the work is the mean velocity times the impulse.
        let w_c = 0.5 * (approach.x + o.velocity_c.x) * o.compression.x;
        let w_e = 0.5 * (o.velocity_c.x + o.velocity_e.x) * o.expansion.x;
        println!("W_C = {w_c:.15}, W_E = {w_e:.15}");
        assert!((w_e + e * e * w_c).abs() < 1e-14);
    }
}
