//! Brent's method for the end of a condition: the last time a continuous function is positive, from a bracket
//! where it is positive at one end and not at the other.
//!
//! R. P. Brent, "Algorithms for Minimization without Derivatives" (1973), ch. 4, procedure `zero`: inverse
//! quadratic or secant steps where they fall well inside the bracket, bisection otherwise, so that it converges
//! superlinearly on a smooth function and never slower than bisection on any other. Steps are at least `tol / 2`,
//! so the bracket closes from both sides.

/// The last point where `f > 0` of a bracket `[(a, fa), (b, fb)]` with `fa > 0 >= fb`, within `tol` of the
/// first point where it is not (or of adjacent floats). `f` may be called with any point strictly inside. `a`
/// may lie on either side of `b`.
pub fn last_positive(mut f: impl FnMut(f64) -> f64, (a, fa): (f64, f64), (b, fb): (f64, f64), tol: f64) -> f64 {
    debug_assert!(fa > 0.0 && (fb.is_nan() || fb <= 0.0), "not a bracket: f({a}) = {fa}, f({b}) = {fb}");
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (b, fb);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..400 {
        if (fb > 0.0) == (fc > 0.0) {
            (c, fc) = (a, fa);
            (d, e) = (b - a, b - a);
        }
        if fc.abs() < fb.abs() {
            (a, b, c) = (b, c, b);
            (fa, fb, fc) = (fb, fc, fb);
        }
        let tol1 = (0.5 * tol).max(2.0 * f64::EPSILON * b.abs());
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 {
            break;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * xm * s, 1.0 - s)
            } else {
                let (q, r) = (fa / fc, fb / fc);
                (s * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0)), (q - 1.0) * (r - 1.0) * (s - 1.0))
            };
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                (e, d) = (d, p / q);
            } else {
                (d, e) = (xm, xm);
            }
        } else {
            (d, e) = (xm, xm);
        }
        (a, fa) = (b, fb);
        let next = b + if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        if next == b {
            break;
        }
        b = next;
        fb = f(b);
    }
    // b and c bracket the end: the one where f is positive.
    if fb > 0.0 {
        b
    } else {
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_end_of_a_smooth_condition_takes_a_few_evaluations_and_of_a_jump_no_more_than_bisection() {
        let tol = 1e-13;
        // cos t > 0 ends at pi/2; from a bracket of width 1.
        let mut n = 0;
        let t = last_positive(
            |t| {
                n += 1;
                t.cos()
            },
            (1.0, 1f64.cos()),
            (2.0, 2f64.cos()),
            tol,
        );
        println!("cos: {t:.15} after {n} evaluations (pi/2 = {:.15})", std::f64::consts::FRAC_PI_2);
        assert!(t <= std::f64::consts::FRAC_PI_2 && std::f64::consts::FRAC_PI_2 - t <= tol && n <= 12);
        // A step function: bisection's count, log2(1 / 1e-13) = 43, at most.
        let mut m = 0;
        let jump = 0.3141592653589793;
        let s = last_positive(
            |t| {
                m += 1;
                if t < jump {
                    1.0
                } else {
                    -1.0
                }
            },
            (0.0, 1.0),
            (1.0, -1.0),
            tol,
        );
        println!("step: {s:.15} after {m} evaluations");
        assert!(s < jump && jump - s <= tol && m <= 50);
        // Reversed bracket: positive at the right end.
        let r = last_positive(|t| t - 0.5, (1.0, 0.5), (0.0, -0.5), tol);
        assert!(r >= 0.5 && r - 0.5 <= tol, "{r}");
    }
}
