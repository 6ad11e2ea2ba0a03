//! Coulomb friction decided during the impact: integration in normal-impulse space (Darboux 1880; Keller 1986,
//! "Impact with friction", J. Appl. Mech. 53; Stronge 2000, "Impact Mechanics", ch. 5).
//!
//! With the normal impulse `p` as the independent variable, the contact velocities obey
//! `d g'/dp = G (1, r)^T`, where `r = d Lambda_H / dp` is set by Coulomb's law at each instant:
//!
//! - slip (`gH' != 0`): `r = -mu sign(gH')`;
//! - stick (`gH' = 0` and `|B| <= mu C`): `r = -B / C`, the impulse ratio that keeps `gH' = 0`;
//! - slip reversal (`gH' = 0` and `|B| > mu C`): slip restarts with `sign(gH') = sign(B)`.
//!
//! For a single contact in the plane `G` is constant, so the path is piecewise linear and every segment end
//! (slip stops, compression ends, the law's end of expansion) is found in closed form. Compression always ends:
//! `A - mu s B <= 0` together with accelerating slip would need `AC < B^2`, impossible for positive definite
//! `G`. The paper's "sliding with sticking" of the abstract is the `SlipStick` regime here.

use crate::trace::ImpactNote;
use nalgebra::{Matrix2, Vector2};

use super::{slip_sign, ContactLaw, ImpactLaw, ImpactOutcome, Regime};

/// Phase of the impact.
#[derive(Clone, Copy, PartialEq)]
enum Phase {
    Compression,
    Expansion,
}

/// Smallest `x >= 0` with `u x + k x^2 / 2 = w` (`w >= 0`), if any.
fn work_root(u: f64, k: f64, w: f64) -> Option<f64> {
    if w <= 0.0 {
        return Some(0.0);
    }
    if k == 0.0 {
        return (u > 0.0).then(|| w / u);
    }
    let disc = u * u + 2.0 * k * w;
    if disc < 0.0 {
        return None;
    }
    // Stable form of (-u + sqrt(disc)) / k.
    let x = 2.0 * w / (u + disc.sqrt());
    (x >= 0.0 && x.is_finite()).then_some(x)
}

/// Resolves an impact with Coulomb friction and the restitution law `law.law`.
pub fn resolve(law: &ContactLaw, g: &Matrix2<f64>, approach: &Vector2<f64>) -> ImpactOutcome {
    let (a, b, c) = (g[(0, 0)], g[(0, 1)], g[(1, 1)]);
    let (e, mu) = (law.restitution, law.mu);
    let stick_holds = b.abs() <= mu * c;

    let mut u = *approach; // current (gN', gH')
    let mut lam: Vector2<f64> = Vector2::zeros(); // impulse accumulated so far
    let mut phase = Phase::Compression;
    let mut work_c = 0.0; // work of the normal impulse in compression (<= 0)
    let mut work_e = 0.0;
    let mut compression: Vector2<f64> = Vector2::zeros();
    let mut velocity_c = Vector2::zeros();
    let (mut slipped, mut stuck, mut reversed) = (false, false, false);
    let initial_slip = slip_sign(approach.y);
    let mut unfinished = false;

    // At most: slip, (stop), stick or reversed slip, in each phase.
    for _ in 0..16 {
        // Tangential regime for this segment.
        let (s, r) = if u.y != 0.0 {
            let s = slip_sign(u.y);
            (s, -s * mu)
        } else if mu == 0.0 || stick_holds {
            (0.0, if mu == 0.0 { 0.0 } else { -b / c })
        } else {
            let s = slip_sign(b);
            (s, -s * mu)
        };
        if s != 0.0 && mu > 0.0 {
            slipped = true;
            if initial_slip != 0.0 && s != initial_slip {
                reversed = true;
            }
            if initial_slip == 0.0 && lam.x == 0.0 {
                // Slip that starts from rest at the contact (gH'_A = 0, |B| > mu C) is a reversal of stick.
                reversed = true;
            }
        } else if mu > 0.0 {
            stuck = true;
        }
        let du = Vector2::new(a + b * r, b + c * r);

        // Normal impulse until slip stops (only while slipping and decelerating).
        let to_stop = if s != 0.0 && s * du.y < 0.0 { -u.y / du.y } else { f64::INFINITY };
        // Normal impulse until this phase ends.
        let to_end = match phase {
            Phase::Compression => {
                if du.x > 0.0 {
                    -u.x / du.x
                } else {
                    f64::INFINITY
                }
            }
            Phase::Expansion => match law.law {
                ImpactLaw::Newton => {
                    let target = -e * approach.x;
                    if u.x >= target {
                        0.0
                    } else if du.x > 0.0 {
                        (target - u.x) / du.x
                    } else {
                        f64::INFINITY
                    }
                }
                ImpactLaw::Poisson => (e * compression.x - lam.x + compression.x).max(0.0),
                ImpactLaw::Stronge => work_root(u.x, du.x, -e * e * work_c - work_e).unwrap_or(f64::INFINITY),
            },
        };
        let step = to_stop.min(to_end);
        if !step.is_finite() {
            // Only for a G that is not positive definite in f64 (scales outside scene::limits).
            unfinished = true;
            break;
        }

        work_c += if phase == Phase::Compression { u.x * step + 0.5 * du.x * step * step } else { 0.0 };
        work_e += if phase == Phase::Expansion { u.x * step + 0.5 * du.x * step * step } else { 0.0 };
        lam += Vector2::new(step, r * step);
        u += du * step;
        if to_stop <= to_end {
            u.y = 0.0; // exactly: the slip has stopped
        }
        if to_end <= to_stop {
            match phase {
                Phase::Compression => {
                    u.x = 0.0; // exactly: end of compression, eq. (13)
                    compression = lam;
                    velocity_c = u;
                    phase = Phase::Expansion;
                }
                Phase::Expansion => break,
            }
        }
    }

    let regime = if mu == 0.0 {
        Regime::Frictionless
    } else if reversed {
        Regime::SlipReversal
    } else if slipped && stuck {
        Regime::SlipStick
    } else if stuck {
        Regime::Stick
    } else {
        Regime::Slip
    };
    // An impact whose impulse path does not end (`G` not positive definite in f64): the event loop stops the
    // run as inadmissible rather than continue from it.
    let notes = if unfinished { vec![ImpactNote::PathDoesNotEnd] } else { Vec::new() };
    ImpactOutcome { compression, expansion: lam - compression, velocity_c, velocity_e: u, regime, notes }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::laws::FrictionModel;

    fn law(l: ImpactLaw, e: f64, mu: f64) -> ContactLaw {
        ContactLaw { law: l, friction: FrictionModel::Coulomb, restitution: e, mu }
    }

    #[test]
    fn large_mu_sticks_and_small_mu_slips() {
        // A disk: B = 0, so stick always holds once reached.
        let g = Matrix2::new(1.0, 0.0, 0.0, 3.0);
        let ua = Vector2::new(-1.0, 0.2);
        let stick = resolve(&law(ImpactLaw::Poisson, 0.5, 1.0), &g, &ua);
        println!("stick: {stick:?}");
        assert_eq!(stick.regime, Regime::SlipStick);
        assert!(stick.velocity_e.y.abs() < 1e-15);
        let slip = resolve(&law(ImpactLaw::Poisson, 0.5, 0.01), &g, &ua);
        assert_eq!(slip.regime, Regime::Slip);
        // Slip throughout: Lambda_H = -mu Lambda_N exactly.
        assert!((slip.total().y + 0.01 * slip.total().x).abs() < 1e-15);
    }

    #[test]
    fn work_root_solves_the_quadratic() {
        let x = work_root(1.0, 2.0, 4.0).unwrap();
        assert!((1.0 * x + 0.5 * 2.0 * x * x - 4.0).abs() < 1e-14);
        assert_eq!(work_root(-1.0, 0.0, 1.0), None);
    }

    #[test]
    fn a_g_that_is_not_positive_definite_is_reported_not_a_panic() {
        // det G < 0: along the slip path the normal velocity falls, compression never ends.
        let g = Matrix2::new(1.0, 2.0, 2.0, 1.0);
        for l in [ImpactLaw::Newton, ImpactLaw::Poisson, ImpactLaw::Stronge] {
            let out = resolve(&law(l, 0.5, 0.6), &g, &Vector2::new(-1.0, 1.0));
            println!("{l:?}: {:?}", out.notes);
            assert_eq!(out.notes, vec![ImpactNote::PathDoesNotEnd]);
        }
    }
}
