//! Dormand-Prince 8(5,3) (Hairer's DOP853) with its seventh-order continuous extension, for the contact phases.
//!
//! Coefficients: Hairer, Norsett and Wanner, "Solving Ordinary Differential Equations I" (2nd ed., 1993),
//! section II.10 and their code DOP853 (as tabulated, to 30 digits, in SciPy's `dop853_coefficients.py`;
//! each row of `A` sums to its `C`, checked by a test). Order 8 with an error estimate that blends the
//! embedded fifth- and third-order differences (`err5^2 / sqrt(err5^2 + 0.01 err3^2)`, DOP853's estimator);
//! the interpolant costs three more evaluations per accepted step and is of order 7, so a contact phase with
//! constant accelerations (a box sliding on a fixed line, a disk slipping) is integrated to round-off.
//!
//! Why order 8 and not 5: at the phases' tolerance (1e-11 relative) an eighth-order step is several times
//! longer than a fifth-order one, which pays for its 15 evaluations against Dormand-Prince 5(4)'s 6 (the
//! wedged damper: 2,077 steps and 15.0 k right-hand sides with 5(4); see `benches/analytic.rs`).
//!
//! The state is a fixed-size vector (`SVector<f64, N>`): a step allocates nothing.

use nalgebra::SVector;

// The tables as Hairer prints them, one stage a row (rustfmt would put one number a line).
#[rustfmt::skip]
const C: [f64; 16] = [0.0, 0.05260015195876773, 0.0789002279381516, 0.1183503419072274, 0.2816496580927726, 0.3333333333333333, 0.25, 0.3076923076923077, 0.6512820512820513, 0.6, 0.8571428571428571, 1.0, 1.0, 0.1, 0.2, 0.7777777777777778];
#[rustfmt::skip]
const A: [[f64; 15]; 16] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.05260015195876773, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.0197250569845379, 0.0591751709536137, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.02958758547680685, 0.0, 0.08876275643042054, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.2413651341592667, 0.0, -0.8845494793282861, 0.924834003261792, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.037037037037037035, 0.0, 0.0, 0.17082860872947386, 0.12546768756682242, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.037109375, 0.0, 0.0, 0.17025221101954405, 0.06021653898045596, -0.017578125, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.03709200011850479, 0.0, 0.0, 0.17038392571223998, 0.10726203044637328, -0.015319437748624402, 0.008273789163814023, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.6241109587160757, 0.0, 0.0, -3.3608926294469414, -0.868219346841726, 27.59209969944671, 20.154067550477894, -43.48988418106996, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.47766253643826434, 0.0, 0.0, -2.4881146199716677, -0.590290826836843, 21.230051448181193, 15.279233632882423, -33.28821096898486, -0.020331201708508627, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [-0.9371424300859873, 0.0, 0.0, 5.186372428844064, 1.0914373489967295, -8.149787010746927, -18.52006565999696, 22.739487099350505, 2.4936055526796523, -3.0467644718982196, 0.0, 0.0, 0.0, 0.0, 0.0],
    [2.273310147516538, 0.0, 0.0, -10.53449546673725, -2.0008720582248625, -17.9589318631188, 27.94888452941996, -2.8589982771350235, -8.87285693353063, 12.360567175794303, 0.6433927460157636, 0.0, 0.0, 0.0, 0.0],
    [0.054293734116568765, 0.0, 0.0, 0.0, 0.0, 4.450312892752409, 1.8915178993145003, -5.801203960010585, 0.3111643669578199, -0.1521609496625161, 0.20136540080403034, 0.04471061572777259, 0.0, 0.0, 0.0],
    [0.056167502283047954, 0.0, 0.0, 0.0, 0.0, 0.0, 0.25350021021662483, -0.2462390374708025, -0.12419142326381637, 0.15329179827876568, 0.00820105229563469, 0.007567897660545699, -0.008298, 0.0, 0.0],
    [0.03183464816350214, 0.0, 0.0, 0.0, 0.0, 0.028300909672366776, 0.053541988307438566, -0.05492374857139099, 0.0, 0.0, -0.00010834732869724932, 0.0003825710908356584, -0.00034046500868740456, 0.1413124436746325, 0.0],
    [-0.42889630158379194, 0.0, 0.0, 0.0, 0.0, -4.697621415361164, 7.683421196062599, 4.06898981839711, 0.3567271874552811, 0.0, 0.0, 0.0, -0.0013990241651590145, 2.9475147891527724, -9.15095847217987],
];
#[rustfmt::skip]
const E3: [f64; 13] = [-0.18980075407240762, 0.0, 0.0, 0.0, 0.0, 4.450312892752409, 1.8915178993145003, -5.801203960010585, -0.4226823213237919, -0.1521609496625161, 0.20136540080403034, 0.02265179219836082, 0.0];
#[rustfmt::skip]
const E5: [f64; 13] = [0.01312004499419488, 0.0, 0.0, 0.0, 0.0, -1.2251564463762044, -0.4957589496572502, 1.6643771824549864, -0.35032884874997366, 0.3341791187130175, 0.08192320648511571, -0.022355307863886294, 0.0];
#[rustfmt::skip]
const D: [[f64; 16]; 4] = [
    [-8.428938276109013, 0.0, 0.0, 0.0, 0.0, 0.5667149535193777, -3.0689499459498917, 2.38466765651207, 2.117034582445028, -0.871391583777973, 2.2404374302607883, 0.6315787787694688, -0.08899033645133331, 18.148505520854727, -9.194632392478356, -4.436036387594894],
    [10.427508642579134, 0.0, 0.0, 0.0, 0.0, 242.28349177525817, 165.20045171727028, -374.5467547226902, -22.113666853125306, 7.733432668472264, -30.674084731089398, -9.332130526430229, 15.697238121770845, -31.139403219565178, -9.35292435884448, 35.81684148639408],
    [19.985053242002433, 0.0, 0.0, 0.0, 0.0, -387.0373087493518, -189.17813819516758, 527.8081592054236, -11.57390253995963, 6.8812326946963, -1.0006050966910838, 0.7777137798053443, -2.778205752353508, -60.19669523126412, 84.32040550667716, 11.99229113618279],
    [-25.69393346270375, 0.0, 0.0, 0.0, 0.0, -154.18974869023643, -231.5293791760455, 357.6391179106141, 93.40532418362432, -37.45832313645163, 104.0996495089623, 29.8402934266605, -43.53345659001114, 96.32455395918828, -39.17726167561544, -149.72683625798564],
];

/// Weights of the eighth-order solution: the thirteenth stage is evaluated there (FSAL).
const B: [f64; 12] = {
    let mut b = [0.0; 12];
    let mut j = 0;
    while j < 12 {
        b[j] = A[12][j];
        j += 1;
    }
    b
};

/// Stages of a step: twelve, the thirteenth at the new point (the next step's first), three for the interpolant.
pub(crate) const STAGES: usize = 16;

pub use crate::model::Tolerance;

/// Error tolerances per component: a step is accepted when `|err_i| <= atol_i + rtol |y_i|` for every `i`
/// (max norm), so that components in different units (metres, radians, joules) each get their own absolute floor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances<const N: usize> {
    /// Relative tolerance, all components.
    pub rtol: f64,
    /// Absolute tolerance of each component, in its unit.
    pub atol: SVector<f64, N>,
}

impl<const N: usize> From<Tolerance> for Tolerances<N> {
    /// The same absolute tolerance for every component.
    fn from(t: Tolerance) -> Self {
        Tolerances { rtol: t.rtol, atol: SVector::repeat(t.atol) }
    }
}

/// One accepted step with its interpolant: `y(t0 + theta h)` for `theta` in `[0, 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct DenseStep<const N: usize> {
    pub t0: f64,
    pub h: f64,
    y0: SVector<f64, N>,
    /// The interpolant's coefficients `F_0..F_6`: `y = y0 + th (F0 + (1-th) (F1 + th (F2 + (1-th) (F3 + ...))))`.
    f: [SVector<f64, N>; 7],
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
        let [f0, f1, f2, f3, f4, f5, f6] = &self.f;
        let inner = f4 + (f5 + f6 * th) * th1;
        self.y0 + (f0 + (f1 + (f2 + (f3 + inner * th) * th1) * th) * th1) * th
    }

    /// The solution at the step's end.
    pub fn end(&self) -> SVector<f64, N> {
        self.y0 + self.f[0]
    }

    /// The interpolant of the first `M` components (`M <= N`).
    pub fn head<const M: usize>(&self) -> DenseStep<M> {
        DenseStep {
            t0: self.t0,
            h: self.h,
            y0: self.y0.fixed_rows::<M>(0).into_owned(),
            f: self.f.map(|r| r.fixed_rows::<M>(0).into_owned()),
        }
    }
}

/// The result of one attempted step.
pub struct Attempt<const N: usize> {
    /// The accepted step, or `None` if the error was too large.
    pub step: Option<DenseStep<N>>,
    /// The eighth-order solution at the step's end (where the thirteenth stage was evaluated, if accepted).
    pub end: SVector<f64, N>,
    /// Error norm relative to the tolerance (accepted when <= 1).
    pub error: f64,
    /// Suggested next step size.
    pub next_h: f64,
}

/// `y + h sum_j a_j k_j` over the first `s` stages.
#[inline(always)]
fn stage_point<const N: usize>(
    y: &SVector<f64, N>,
    k: &[SVector<f64, N>; STAGES],
    a: &[f64],
    h: f64,
) -> SVector<f64, N> {
    let mut ys = *y;
    for (aj, kj) in a.iter().zip(k) {
        if *aj != 0.0 {
            ys.axpy(h * aj, kj, 1.0);
        }
    }
    ys
}

/// Tries one step of size `h` from `(t, y)`; `f(t, y)` is the right-hand side and `f0 = f(t, y)` (the caller
/// keeps it: a rejected step is retried from the same point). An accepted step evaluates, in this order, its
/// end (`t + h`, at `Attempt::end`) and then the interpolant's three stages (inside the step).
pub fn try_step<const N: usize>(
    f: &impl Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    y: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    h: f64,
    tol: &Tolerances<N>,
) -> Attempt<N> {
    let mut k = [SVector::<f64, N>::zeros(); STAGES];
    k[0] = *f0;
    for s in 1..12 {
        let ys = stage_point(y, &k, &A[s][..s], h);
        k[s] = f(t + C[s] * h, &ys);
    }
    let y1 = stage_point(y, &k, &B, h);
    // DOP853's estimator on the max norm: h |e5|^2 / sqrt(|e5|^2 + 0.01 |e3|^2), e_i scaled by the tolerance.
    let (mut e5, mut e3) = (0.0_f64, 0.0_f64);
    for i in 0..N {
        let scale = tol.atol[i] + tol.rtol * y[i].abs().max(y1[i].abs());
        let (mut d5, mut d3) = (0.0, 0.0);
        for j in 0..12 {
            d5 += E5[j] * k[j][i];
            d3 += E3[j] * k[j][i];
        }
        e5 = e5.max((d5 / scale).abs());
        e3 = e3.max((d3 / scale).abs());
    }
    let denominator = (e5 * e5 + 0.01 * e3 * e3).sqrt();
    let err = if denominator > 0.0 { h.abs() * e5 * e5 / denominator } else { 0.0 };
    // Standard controller, order 8 (DOP853's): factor 0.9 err^(-1/8), limited to [1/3, 6].
    let factor = if err == 0.0 { 6.0 } else { (0.9 * err.powf(-0.125)).clamp(1.0 / 3.0, 6.0) };
    // A NaN error is not accepted either.
    let accepted = err <= 1.0;
    if !accepted {
        return Attempt { step: None, end: y1, error: err, next_h: h * factor.min(1.0) };
    }
    k[12] = f(t + h, &y1);
    for s in 13..STAGES {
        let ys = stage_point(y, &k, &A[s][..s], h);
        k[s] = f(t + C[s] * h, &ys);
    }
    let dy = y1 - y;
    let mut coefficients = [dy, k[0] * h - dy, dy * 2.0 - (k[0] + k[12]) * h, dy, dy, dy, dy];
    for (c, d) in coefficients[3..].iter_mut().zip(&D) {
        *c = stage_point(&SVector::zeros(), &k, d, h);
    }
    Attempt { step: Some(DenseStep { t0: t, h, y0: *y, f: coefficients }), end: y1, error: err, next_h: h * factor }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_row_of_a_sums_to_its_node() {
        for (s, row) in A.iter().enumerate() {
            let sum: f64 = row.iter().sum();
            let node = if s == 12 { 1.0 } else { C[s] };
            assert!((sum - node).abs() < 1e-14, "row {s}: {sum} vs {node}");
        }
        assert!((E3.iter().sum::<f64>()).abs() < 1e-14 && (E5.iter().sum::<f64>()).abs() < 1e-14);
    }

    #[test]
    fn harmonic_oscillator_and_its_interpolant() {
        // y'' = -y, y(0) = 1, y'(0) = 0: y = cos t.
        let f = |_t: f64, y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -y[0]);
        let tol = Tolerance { rtol: 1e-12, atol: 1e-12 };
        let (mut t, mut y, mut h): (f64, _, f64) = (0.0, SVector::<f64, 2>::new(1.0, 0.0), 1e-3);
        let (mut worst_dense, mut steps): (f64, usize) = (0.0, 0);
        while t < 10.0 {
            let a = try_step(&f, t, &y, &f(t, &y), h.min(10.0 - t), &tol.into());
            h = a.next_h;
            let Some(s) = a.step else { continue };
            steps += 1;
            for th in [0.25, 0.5, 0.75] {
                let tm = s.t0 + th * s.h;
                worst_dense = worst_dense.max((s.at(tm)[0] - tm.cos()).abs());
            }
            // The interpolant's end is the step's end up to the round-off of `y0 + (y1 - y0)`.
            assert!((s.end() - a.end).amax() <= 4.0 * f64::EPSILON * a.end.amax());
            t = s.t1();
            y = s.end();
        }
        println!("{steps} steps; y(10) error {:.3e}, worst dense error {worst_dense:.3e}", (y[0] - 10f64.cos()).abs());
        assert!((y[0] - 10f64.cos()).abs() < 1e-10);
        assert!(worst_dense < 1e-10);
    }

    #[test]
    fn the_step_is_of_order_eight_and_the_interpolant_of_order_seven() {
        // y'' = -y over [0, 1] in fixed steps (a tolerance that accepts every one): halving h divides the global
        // error by about 2^8 and the interpolant's local error (mid-step, first step) by about 2^8 too.
        let f = |_t: f64, y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -y[0]);
        let loose = Tolerance { rtol: 1.0, atol: 1.0 };
        let run = |n: usize| {
            let h = 1.0 / n as f64;
            let (mut y, mut mid) = (SVector::<f64, 2>::new(1.0, 0.0), 0.0);
            for i in 0..n {
                let t = i as f64 * h;
                let s = try_step(&f, t, &y, &f(t, &y), h, &loose.into()).step.expect("accepted");
                if i == 0 {
                    mid = (s.at(0.5 * h)[0] - (0.5 * h).cos()).abs();
                }
                y = s.end();
            }
            ((y[0] - 1f64.cos()).abs(), mid)
        };
        let ((e1, m1), (e2, m2)) = (run(2), run(4));
        println!(
            "global error {e1:.3e} -> {e2:.3e} (x{:.0}), interpolant {m1:.3e} -> {m2:.3e} (x{:.0})",
            e1 / e2,
            m1 / m2
        );
        assert!((150.0..450.0).contains(&(e1 / e2)), "global order: ratio {}", e1 / e2);
        assert!((150.0..450.0).contains(&(m1 / m2)), "dense order: ratio {}", m1 / m2);
    }

    #[test]
    fn constant_acceleration_is_exact() {
        // x'' = -3: x = 1 + 2 t - 1.5 t^2, one big step and its interpolant are exact.
        let f = |_t: f64, y: &SVector<f64, 2>| SVector::<f64, 2>::new(y[1], -3.0);
        let y0 = SVector::<f64, 2>::new(1.0, 2.0);
        let a = try_step(&f, 0.0, &y0, &f(0.0, &y0), 0.7, &Tolerance { rtol: 1e-14, atol: 1e-14 }.into());
        let s = a.step.expect("exact step is accepted");
        for t in [0.1, 0.35, 0.7] {
            let exact = 1.0 + 2.0 * t - 1.5 * t * t;
            println!("t = {t}: {:.17} vs {exact:.17}", s.at(t)[0]);
            assert!((s.at(t)[0] - exact).abs() < 1e-14);
        }
    }

    #[test]
    fn each_component_is_held_to_its_own_absolute_tolerance() {
        // A slow oscillator (components 0, 1: 1 rad/s, amplitude 1) beside a fast one (2, 3: 20 rad/s, amplitude
        // 5e-5, so that its absolute floor is what binds): with a loose floor on the fast pair the steps are the
        // slow pair's; with a tight one they are the fast pair's, whatever the slow pair's floor.
        let f = |_t: f64, y: &SVector<f64, 4>| SVector::<f64, 4>::new(y[1], -y[0], y[3], -400.0 * y[2]);
        let steps = |atol: [f64; 4]| {
            let tol = Tolerances { rtol: 1e-10, atol: SVector::<f64, 4>::from(atol) };
            let (mut t, mut y, mut h, mut n): (f64, _, f64, usize) =
                (0.0, SVector::<f64, 4>::new(1.0, 0.0, 0.0, 1e-3), 1e-3, 0);
            while t < 2.0 {
                let a = try_step(&f, t, &y, &f(t, &y), h.min(2.0 - t), &tol);
                h = a.next_h;
                let Some(s) = a.step else { continue };
                (t, y, n) = (s.t1(), s.end(), n + 1);
            }
            n
        };
        let (all_tight, fast_loose, slow_loose) =
            (steps([1e-12; 4]), steps([1e-12, 1e-12, 1.0, 1.0]), steps([1.0, 1.0, 1e-12, 1e-12]));
        println!(
            "all floors 1e-12: {all_tight} steps; fast pair's floor 1: {fast_loose}; slow pair's floor 1: {slow_loose}"
        );
        assert!(fast_loose < all_tight / 4, "the fast pair's loose floor must free the steps");
        assert!(slow_loose == all_tight, "the fast pair sets the steps when its floor is tight");
    }
}
