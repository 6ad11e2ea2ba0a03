//! Several contacts closing at the same instant (a box landing flat): the frictionless impact as a linear
//! complementarity problem over the closed contacts (Pfeiffer and Glocker 1996, "Multibody Dynamics with
//! Unilateral Contacts", ch. 7; the paper's section 3 writes the single-contact case).
//!
//! With `G_N = W_N^T M^-1 W_N` over the closed contacts and `u` their approach velocities:
//!
//! - Newton: `u_E = u + G_N Lambda`, `Lambda >= 0`, `u_E + e u >= 0`, `Lambda . (u_E + e u) = 0`;
//! - Poisson: compression `Lambda_C >= 0`, `u_C = u + G_N Lambda_C >= 0`, complementary; expansion
//!   `Lambda_E = e Lambda_C`.
//!
//! The problems are small (two to four contacts), so every active set is tried: exact, and for positive
//! definite `G_N` the solution is unique. A positive semi-definite `G_N` (more contacts than degrees of
//! freedom) can give several; the first found is used and the ambiguity reported.

use nalgebra::{DMatrix, DVector};

use super::ImpactLaw;

/// Impulses of a simultaneous frictionless impact.
#[derive(Clone, Debug, PartialEq)]
pub struct SimultaneousOutcome {
    pub compression: DVector<f64>,
    pub expansion: DVector<f64>,
    pub warnings: Vec<String>,
}

/// Solves `Lambda >= 0`, `w = u + G Lambda + b >= 0`, `Lambda . w = 0` by enumeration of active sets.
/// Returns all solutions found (normally one).
fn lcp(g: &DMatrix<f64>, u: &DVector<f64>, b: &DVector<f64>) -> Vec<DVector<f64>> {
    let n = u.len();
    let tol = 1e-12 * (1.0 + u.amax());
    let mut found: Vec<DVector<f64>> = Vec::new();
    for mask in 0u32..(1 << n) {
        let active: Vec<usize> = (0..n).filter(|i| mask & (1 << i) != 0).collect();
        let mut lam = DVector::zeros(n);
        if !active.is_empty() {
            let gs = DMatrix::from_fn(active.len(), active.len(), |i, j| g[(active[i], active[j])]);
            let rhs = DVector::from_fn(active.len(), |i, _| -(u[active[i]] + b[active[i]]));
            let Some(x) = gs.clone().lu().solve(&rhs) else { continue };
            if (&gs * &x - &rhs).amax() > tol {
                continue; // singular and inconsistent
            }
            for (k, &i) in active.iter().enumerate() {
                lam[i] = x[k];
            }
        }
        let w = u + g * &lam + b;
        if lam.iter().all(|&l| l >= -tol) && w.iter().all(|&x| x >= -tol) {
            if !found.iter().any(|f| (f - &lam).amax() <= tol) {
                found.push(lam.map(|l| l.max(0.0)));
            }
        }
    }
    found
}

/// Resolves a frictionless simultaneous impact with restitution `e` (Stronge is treated as Poisson here: for
/// frictionless contacts with a linear compression path the two coincide per contact only when decoupled).
pub fn resolve_frictionless(law: ImpactLaw, e: f64, g: &DMatrix<f64>, u: &DVector<f64>) -> SimultaneousOutcome {
    let n = u.len();
    let mut warnings = Vec::new();
    let zero = DVector::zeros(n);
    let compression_sets = lcp(g, u, &zero);
    let Some(compression) = compression_sets.first().cloned() else {
        return SimultaneousOutcome {
            compression: zero.clone(),
            expansion: zero,
            warnings: vec!["simultaneous impact: no solution of the complementarity problem".into()],
        };
    };
    if compression_sets.len() > 1 {
        warnings.push(format!("simultaneous impact: {} solutions of the compression problem", compression_sets.len()));
    }
    let expansion = match law {
        ImpactLaw::Newton => {
            let total_sets = lcp(g, u, &(u * e));
            if total_sets.len() > 1 {
                warnings.push(format!("simultaneous impact: {} solutions of Newton's problem", total_sets.len()));
            }
            match total_sets.first() {
                Some(total) => total - &compression,
                None => {
                    warnings.push("simultaneous impact: Newton's problem has no solution".into());
                    &compression * e
                }
            }
        }
        ImpactLaw::Poisson | ImpactLaw::Stronge => {
            if law == ImpactLaw::Stronge {
                warnings.push("Stronge's law with simultaneous contacts is applied as Poisson's".into());
            }
            &compression * e
        }
    };
    SimultaneousOutcome { compression, expansion, warnings }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symmetric_contacts_share_the_impulse() {
        // Two symmetric corners of a box: G = [[a, c], [c, a]], both approaching at -1.
        let g = DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 2.0]);
        let u = DVector::from_vec(vec![-1.0, -1.0]);
        let out = resolve_frictionless(ImpactLaw::Newton, 0.5, &g, &u);
        let total = &out.compression + &out.expansion;
        println!("{out:?}");
        assert!((total[0] - total[1]).abs() < 1e-15);
        let after = &u + &g * &total;
        assert!((after[0] - 0.5).abs() < 1e-12 && (after[1] - 0.5).abs() < 1e-12);
    }
}
