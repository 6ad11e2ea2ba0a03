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
//! The assumptions are checked, not enforced: warnings report adherence that needs more than `mu Lambda_N`,
//! sliding whose slip would change sign, and negative normal impulses.

use nalgebra::{Matrix2, Vector2};

use super::{slip_sign, ContactLaw, FrictionModel, ImpactLaw, ImpactOutcome, Regime};

/// Resolves an impact with the friction model `law.friction` (`None`, `Adherence` or `Sliding`).
pub fn resolve(law: &ContactLaw, g: &Matrix2<f64>, approach: &Vector2<f64>) -> ImpactOutcome {
    let (a, b, c) = (g[(0, 0)], g[(0, 1)], g[(1, 1)]);
    let (e, mu) = (law.restitution, law.mu);
    let s = slip_sign(approach.y);
    let mut warnings = Vec::new();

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
                warnings.push(format!(
                    "sliding map degenerate: A - s mu B = {k:.6e} <= 0, gN' cannot reach 0 along the assumed slip"
                ));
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
                warnings.push(format!("Stronge expansion undefined: gN' does not grow along the path (k = {k:.6e})"));
                0.0
            }
        }
    };
    let expansion = Vector2::new(ln_e, r_e * ln_e);
    let velocity_e = velocity_c + g * expansion;

    for (phase, lam) in [("compression", compression), ("expansion", expansion)] {
        if lam.x < 0.0 {
            warnings.push(format!("Lambda_N < 0 in {phase}: Lambda_N = {:.6e} (the contact would pull)", lam.x));
        }
        if law.friction == FrictionModel::Adherence && lam.y.abs() > mu * lam.x.max(0.0) * (1.0 + 1e-12) {
            warnings.push(format!(
                "adherence needs |Lambda_H| = {:.6e} > mu Lambda_N = {:.6e} in {phase}",
                lam.y.abs(),
                mu * lam.x
            ));
        }
    }
    if law.friction == FrictionModel::Sliding && s != 0.0 {
        for (phase, v) in [("compression", velocity_c.y), ("expansion", velocity_e.y)] {
            if s * v < 0.0 {
                warnings
                    .push(format!("sliding would reverse in {phase}: gH' goes from {:+.6e} to {:+.6e}", approach.y, v));
                break;
            }
        }
    }

    ImpactOutcome { compression, expansion, velocity_c, velocity_e, regime, warnings }
}
