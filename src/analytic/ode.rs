//! Dormand-Prince 5(4) with its continuous extension (dense output), for the contact phases.
//!
//! Coefficients and the fourth-order interpolant are those of Hairer, Norsett and Wanner, "Solving Ordinary
//! Differential Equations I" (2nd ed., 1993), section II.5 and II.6 (their code DOPRI5). The method is exact
//! for polynomial solutions of degree <= 5 and the interpolant for degree <= 4, so a contact phase with
//! constant accelerations (a box sliding on a fixed line, a disk slipping) is integrated to round-off.
//!
//! The state is a fixed-size vector (`SVector<f64, N>`): a step allocates nothing.

use nalgebra::SVector;

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// Fifth-order minus embedded fourth-order weights (the local error estimate).
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];
/// Dense-output weights (DOPRI5's `d` coefficients).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

pub use crate::model::Tolerance;

/// One accepted step with its interpolant: `y(t0 + theta h)` for `theta` in `[0, 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct DenseStep<const N: usize> {
    pub t0: f64,
    pub h: f64,
    /// Hairer's `rcont1..rcont5`.
    r: [SVector<f64, N>; 5],
}

impl<const N: usize> DenseStep<N> {
    /// End time of the step.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }

    /// The interpolated solution at `t` (clamped to the step).
    #[inline]
    pub fn at(&self, t: f64) -> SVector<f64, N> {
        let th = ((t - self.t0) / self.h).clamp(0.0, 1.0);
        let th1 = 1.0 - th;
        let [r1, r2, r3, r4, r5] = &self.r;
        r1 + (r2 + (r3 + (r4 + r5 * th1) * th) * th1) * th
    }

    /// The solution at the step's end.
    pub fn end(&self) -> SVector<f64, N> {
        self.r[0] + self.r[1]
    }

    /// The interpolant of the first `M` components (`M <= N`).
    pub fn head<const M: usize>(&self) -> DenseStep<M> {
        DenseStep { t0: self.t0, h: self.h, r: self.r.map(|r| r.fixed_rows::<M>(0).into_owned()) }
    }
}

/// The result of one attempted step.
pub struct Attempt<const N: usize> {
    /// The accepted step, or `None` if the error was too large.
    pub step: Option<DenseStep<N>>,
    /// The fifth-order solution at the step's end, where the seventh stage was evaluated (FSAL).
    pub end: SVector<f64, N>,
    /// Error norm relative to the tolerance (accepted when <= 1).
    pub error: f64,
    /// Suggested next step size.
    pub next_h: f64,
}

/// Tries one step of size `h` from `(t, y)`; `f(t, y)` is the right-hand side and `f0 = f(t, y)` (the caller
/// keeps it: a rejected step is retried from the same point, and an accepted one's end is where the caller
/// evaluates anyway).
pub fn try_step<const N: usize>(
    f: &impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    y: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    h: f64,
    tol: Tolerance,
) -> Attempt<N> {
    let mut k = [SVector::<f64, N>::zeros(); 7];
    k[0] = *f0;
    for s in 1..7 {
        let mut ys = *y;
        for (j, kj) in k.iter().enumerate().take(s) {
            if A[s][j] != 0.0 {
                ys.axpy(h * A[s][j], kj, 1.0);
            }
        }
        k[s] = f(t + C[s] * h, &ys);
    }
    // y1 = y + h sum b_j k_j, with b = A[6] (FSAL: stage 7 is evaluated at y1).
    let mut y1 = *y;
    for (j, kj) in k.iter().enumerate().take(6) {
        y1.axpy(h * A[6][j], kj, 1.0);
    }
    let mut err = 0.0_f64;
    for i in 0..N {
        let e: f64 = (0..7).map(|j| E[j] * k[j][i]).sum::<f64>() * h;
        let scale = tol.atol + tol.rtol * y[i].abs().max(y1[i].abs());
        err = err.max(e.abs() / scale);
    }
    // Standard controller, order 5: factor 0.9 err^(-1/5), limited to [0.2, 5].
    let factor = if err == 0.0 { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) };
    if !(err <= 1.0) {
        return Attempt { step: None, end: y1, error: err, next_h: h * factor.min(1.0) };
    }
    let r1 = *y;
    let r2 = y1 - y;
    let r3 = k[0] * h - r2;
    let r4 = r2 - k[6] * h - r3;
    let mut r5 = SVector::<f64, N>::zeros();
    for (j, kj) in k.iter().enumerate() {
        if D[j] != 0.0 {
            r5.axpy(h * D[j], kj, 1.0);
        }
    }
    Attempt { step: Some(DenseStep { t0: t, h, r: [r1, r2, r3, r4, r5] }), end: y1, error: err, next_h: h * factor }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_oscillator_and_its_interpolant() {
        // y'' = -y, y(0) = 1, y'(0) = 0: y = cos t.
        let f = |_t: f64, y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -y[0]);
        let tol = Tolerance { rtol: 1e-12, atol: 1e-12 };
        let (mut t, mut y, mut h): (f64, _, f64) = (0.0, SVector::<f64, 2>::new(1.0, 0.0), 1e-3);
        let mut worst_dense: f64 = 0.0;
        while t < 10.0 {
            let a = try_step(&f, t, &y, &f(t, &y), h.min(10.0 - t), tol);
            h = a.next_h;
            let Some(s) = a.step else { continue };
            for th in [0.25, 0.5, 0.75] {
                let tm = s.t0 + th * s.h;
                worst_dense = worst_dense.max((s.at(tm)[0] - tm.cos()).abs());
            }
            t = s.t1();
            y = s.end();
        }
        println!("y(10) error {:.3e}, worst dense error {worst_dense:.3e}", (y[0] - 10f64.cos()).abs());
        assert!((y[0] - 10f64.cos()).abs() < 1e-10);
        assert!(worst_dense < 1e-9);
    }

    #[test]
    fn constant_acceleration_is_exact() {
        // x'' = -3: x = 1 + 2 t - 1.5 t^2, one big step and its interpolant are exact.
        let f = |_t: f64, y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -3.0);
        let y0 = SVector::<f64, 2>::new(1.0, 2.0);
        let a = try_step(&f, 0.0, &y0, &f(0.0, &y0), 0.7, Tolerance { rtol: 1e-14, atol: 1e-14 });
        let s = a.step.expect("exact step is accepted");
        for t in [0.1, 0.35, 0.7] {
            let exact = 1.0 + 2.0 * t - 1.5 * t * t;
            println!("t = {t}: {:.17} vs {exact:.17}", s.at(t)[0]);
            assert!((s.at(t)[0] - exact).abs() < 1e-14);
        }
    }
}
