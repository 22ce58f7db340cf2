//! Sampled-data loops at a communication step h: a continuous plant driven
//! through a zero-order hold and sampled at the steps, and a discrete
//! controller whose output reaches the plant one step later (it reads its
//! input at the start of step k and holds its output over step k+1).
//!
//! * [`SampledPlant`]: the exact ZOH discretisation of a rational `Tf`
//!   (via [`crate::analysis::step::StateSpace::discretize_zoh`]) and its
//!   value G(z) = c (zI - A_d)^-1 b_d + d anywhere in the z-plane, evaluated
//!   with z - 1 formed accurately so that it stays exact near z = 1 (low
//!   frequencies at small h). [`SampledPlant::with_delayed_feedback`]
//!   adds a second output fed back into the input one step late, as a load
//!   motion compensation computed by the controller from a sampled velocity.
//! * [`DelayedLoop`]: L(z) = C(z) z^-1 G(z); margins on the unit circle
//!   z = e^{j w h}, 0 < w < pi/h (with [`crate::analysis::freq::margins`]),
//!   the closed-loop poles, and the sampled reference-step response with a
//!   proven horizon: with simple closed-loop poles lambda_i the error is
//!   y_k - y_inf = -sum_i rho_i lambda_i^k / (lambda_i - 1),
//!   rho_i = Res S = 1 / L'(lambda_i), so once
//!   sum_i |rho_i / (lambda_i - 1)| |lambda_i|^k <= band it stays in the
//!   band; the settling time is the last sample outside it before then.

use crate::analysis::freq::{self, Margins};
use crate::analysis::step::{self, Response, StateSpace};
use crate::analysis::tf::{Tf, TfError};
use nalgebra::{Complex, DMatrix, DVector, Schur};

type C64 = Complex<f64>;

/// Sample instants probed (exactly, without simulating) before a step
/// response that must beat a given settling time is simulated.
const PROBES: usize = 256;

/// Largest state dimension solved on the stack.
const MAX_N: usize = 12;

/// With R = (z_m1 I - M)^-1 for a real n x n matrix `m` (row major):
/// (c R b, -c R^2 b), the value and the z-derivative of c (zI - A)^-1 b when
/// M = A - (z - z_m1) I. Gaussian elimination with partial pivoting; the
/// derivative (a second solve) only `with_derivative`, else zero.
fn resolvent(m: &[f64], b: &[f64], c: &[f64], zm1: C64, with_derivative: bool) -> (C64, C64) {
    let n = b.len();
    assert!(n <= MAX_N, "state dimension {n} > {MAX_N}");
    let zero = C64::new(0.0, 0.0);
    let mut a = [[zero; MAX_N]; MAX_N];
    let mut rhs = [zero; MAX_N];
    for i in 0..n {
        for j in 0..n {
            a[i][j] = C64::new(-m[i * n + j], 0.0);
        }
        a[i][i] += zm1;
        rhs[i] = C64::new(b[i], 0.0);
    }
    // LU with row swaps applied to the permutation `perm`.
    let mut perm: [usize; MAX_N] = std::array::from_fn(|i| i);
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&p, &q| a[p][col].norm_sqr().total_cmp(&a[q][col].norm_sqr()))
            .unwrap();
        a.swap(col, piv);
        perm.swap(col, piv);
        let d = a[col][col];
        for row in col + 1..n {
            let f = a[row][col] / d;
            a[row][col] = f;
            if f != zero {
                let pivot = a[col];
                for (x, p) in a[row][col + 1..n].iter_mut().zip(&pivot[col + 1..n]) {
                    *x -= f * p;
                }
            }
        }
    }
    let solve = |v: &[C64; MAX_N]| -> [C64; MAX_N] {
        let mut x = [zero; MAX_N];
        for i in 0..n {
            let mut s = v[perm[i]];
            for k in 0..i {
                s -= a[i][k] * x[k];
            }
            x[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for k in i + 1..n {
                s -= a[i][k] * x[k];
            }
            x[i] = s / a[i][i];
        }
        x
    };
    let x = solve(&rhs);
    let dot = |v: &[C64; MAX_N]| (0..n).map(|i| v[i] * c[i]).sum::<C64>();
    let derivative = if with_derivative {
        -dot(&solve(&x))
    } else {
        zero
    };
    (dot(&x), derivative)
}

fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    let (r, c) = m.shape();
    (0..r)
        .flat_map(|i| (0..c).map(move |j| (i, j)))
        .map(|(i, j)| m[(i, j)])
        .collect()
}

/// z = e^{j w h} and z - 1 = 2j sin(w h / 2) e^{j w h / 2}, both accurate.
pub fn unit_circle(w: f64, h: f64) -> (C64, C64) {
    let half = 0.5 * w * h;
    let z = C64::from_polar(1.0, w * h);
    let zm1 = C64::new(0.0, 2.0 * half.sin()) * C64::from_polar(1.0, half);
    (z, zm1)
}

/// Discrete single-input single-output model x+ = A x + b u, y = c.x + d u.
#[derive(Clone, Debug, PartialEq)]
pub struct DiscreteSs {
    pub a: DMatrix<f64>,
    pub b: DVector<f64>,
    pub c: DVector<f64>,
    pub d: f64,
}

impl DiscreteSs {
    /// Transfer function c (zI - A)^-1 b + d at `z`.
    pub fn eval_z(&self, z: C64) -> C64 {
        let m: Vec<f64> = row_major(&self.a);
        resolvent(&m, self.b.as_slice(), self.c.as_slice(), z, false).0 + self.d
    }
}

/// A continuous plant behind a zero-order hold, sampled every `h`.
#[derive(Clone, Debug, PartialEq)]
pub struct SampledPlant {
    /// Sampling (communication) step [s].
    pub h: f64,
    /// The continuous model it came from.
    pub continuous: Tf,
    /// x_{k+1} = A_d x_k + b_d u_k, y_k = c x_k + d u_k.
    pub model: DiscreteSs,
    /// A_d - I, row major, for the accurate resolvent near z = 1.
    ad_minus_i: Vec<f64>,
}

impl SampledPlant {
    /// Exact ZOH discretisation of a proper, delay-free `g`.
    pub fn new(g: &Tf, h: f64) -> Result<Self, TfError> {
        let ss = StateSpace::from_tf(g)?;
        let (ad, bd) = ss.discretize_zoh(h);
        let n = ad.nrows();
        let ad_minus_i = row_major(&(&ad - DMatrix::<f64>::identity(n, n)));
        Ok(SampledPlant {
            h,
            continuous: g.clone(),
            model: DiscreteSs {
                a: ad,
                b: bd,
                c: ss.c,
                d: ss.d,
            },
            ad_minus_i,
        })
    }

    /// A plant whose input also receives a sampled feedback of a second
    /// output one step late, as a load motion compensation computed by the
    /// controller does: u_k = w_k + k_fb z_{k-1}, with y = `g_out` u and
    /// z = `g_fb` u. Both must share one denominator (one state); the
    /// input of the result is w, the controller's own command.
    pub fn with_delayed_feedback(
        g_out: &Tf,
        g_fb: &Tf,
        k_fb: f64,
        h: f64,
    ) -> Result<Self, TfError> {
        if g_out.den != g_fb.den {
            return Err(TfError::DelayMismatch);
        }
        let out = StateSpace::from_tf(g_out)?;
        let fb = StateSpace::from_tf(g_fb)?;
        let (ad, bd) = out.discretize_zoh(h);
        let n = ad.nrows();
        // States (x, q), q_{k+1} = z_k: u = w + k q.
        let mut a = DMatrix::zeros(n + 1, n + 1);
        a.view_mut((0, 0), (n, n)).copy_from(&ad);
        for i in 0..n {
            a[(i, n)] = k_fb * bd[i];
            a[(n, i)] = fb.c[i];
        }
        a[(n, n)] = k_fb * fb.d;
        let mut b = DVector::zeros(n + 1);
        b.rows_mut(0, n).copy_from(&bd);
        b[n] = fb.d;
        let mut c = DVector::zeros(n + 1);
        c.rows_mut(0, n).copy_from(&out.c);
        c[n] = k_fb * out.d;
        let ad_minus_i = row_major(&(&a - DMatrix::<f64>::identity(n + 1, n + 1)));
        Ok(SampledPlant {
            h,
            continuous: g_out.clone(),
            model: DiscreteSs { a, b, c, d: out.d },
            ad_minus_i,
        })
    }

    /// Number of states.
    pub fn order(&self) -> usize {
        self.model.a.nrows()
    }

    /// G(z) given z - 1.
    pub fn eval_shifted(&self, zm1: C64) -> C64 {
        self.resolvent(zm1, false).0
    }

    /// (G(z), G'(z)) given z - 1.
    pub fn eval_with_derivative(&self, zm1: C64) -> (C64, C64) {
        self.resolvent(zm1, true)
    }

    fn resolvent(&self, zm1: C64, with_derivative: bool) -> (C64, C64) {
        let m = &self.model;
        let (g, dg) = resolvent(
            &self.ad_minus_i,
            m.b.as_slice(),
            m.c.as_slice(),
            zm1,
            with_derivative,
        );
        (g + m.d, dg)
    }

    /// G(z) at any z.
    pub fn eval_z(&self, z: C64) -> C64 {
        self.eval_shifted(z - 1.0)
    }

    /// G(e^{j w h}).
    pub fn eval_w(&self, w: f64) -> C64 {
        self.eval_shifted(unit_circle(w, self.h).1)
    }
}

/// Log grid on (w_min, 0.999 pi/h) with `per_decade` points, densified
/// around the lightly damped (damping < 0.3) poles of `g` so that the
/// narrow gain and phase swings of a resonance fall on the grid.
pub fn frequency_grid(g: &Tf, h: f64, w_min: f64, per_decade: usize) -> Vec<f64> {
    let w_max = 0.999 * std::f64::consts::PI / h;
    let n = ((w_max / w_min).log10() * per_decade as f64).ceil() as usize + 1;
    let mut w = freq::log_space(w_min, w_max, n.max(2));
    for p in g.poles() {
        let wn = p.norm();
        if p.im <= 0.0 || wn >= w_max || wn <= w_min {
            continue;
        }
        let zeta = (-p.re / wn).max(2e-3);
        if zeta < 0.3 {
            let (lo, hi) = (
                wn * (1.0 - 4.0 * zeta).max(0.5),
                (wn * (1.0 + 4.0 * zeta)).min(w_max),
            );
            w.extend((0..=60).map(|i| lo + (hi - lo) * i as f64 / 60.0));
        }
    }
    w.sort_by(f64::total_cmp);
    w.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * *b);
    w
}

/// Step metrics of a sampled closed loop.
#[derive(Clone, Debug, PartialEq)]
pub struct StepMetrics {
    /// 2 %-style settling time (interpolated between samples); `None` = not
    /// within the horizon.
    pub settling_time: Option<f64>,
    /// Fractional overshoot over the final value.
    pub overshoot: f64,
    /// Final value T(1).
    pub final_value: f64,
    /// Samples simulated; `proven` when the residue bound covers the rest.
    pub samples: usize,
    pub proven: bool,
}

/// Why a step evaluation stopped early.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepAbort {
    /// Still outside the band after the given time limit.
    Slower,
    /// Overshoot beyond the given limit.
    Overshoot,
    /// Some closed-loop pole on or outside the unit circle.
    Unstable,
}

/// Options of [`DelayedLoop::step_metrics`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOptions {
    /// Settling band, fraction of |final value| (0.02 = 2 %).
    pub band: f64,
    /// Give up once a sample beyond this time is outside the band.
    pub abort_after: f64,
    /// Give up once the overshoot exceeds this fraction.
    pub max_overshoot: f64,
    /// Never simulate beyond this time [s].
    pub t_cap: f64,
}

impl Default for StepOptions {
    fn default() -> Self {
        StepOptions {
            band: 0.02,
            abort_after: f64::INFINITY,
            max_overshoot: f64::INFINITY,
            t_cap: 30.0,
        }
    }
}

/// The loop C(z) z^-1 G(z) with unity negative feedback.
#[derive(Clone, Debug)]
pub struct DelayedLoop<'a> {
    pub plant: &'a SampledPlant,
    pub controller: DiscreteSs,
    /// Controller A - I, row major.
    ctrl_a_minus_i: Vec<f64>,
}

impl<'a> DelayedLoop<'a> {
    pub fn new(plant: &'a SampledPlant, controller: DiscreteSs) -> Self {
        let n = controller.a.nrows();
        let ctrl_a_minus_i = row_major(&(&controller.a - DMatrix::<f64>::identity(n, n)));
        DelayedLoop {
            plant,
            controller,
            ctrl_a_minus_i,
        }
    }

    /// (L(z), L'(z)) with z - 1 supplied.
    fn open_shifted(&self, z: C64, zm1: C64) -> (C64, C64) {
        let c = &self.controller;
        let (k, dk) = resolvent(
            &self.ctrl_a_minus_i,
            c.b.as_slice(),
            c.c.as_slice(),
            zm1,
            true,
        );
        let k = k + c.d;
        let (g, dg) = self.plant.eval_with_derivative(zm1);
        let l = k * g / z;
        (l, (dk * g + k * dg) / z - l / z)
    }

    /// L(e^{j w h}).
    pub fn open_loop(&self, w: f64) -> C64 {
        let (z, zm1) = unit_circle(w, self.plant.h);
        self.open_shifted(z, zm1).0
    }

    /// L(z) anywhere.
    pub fn open_loop_z(&self, z: C64) -> C64 {
        self.open_shifted(z, z - 1.0).0
    }

    /// Phase and gain margins of L on the unit circle, searched on `grid`.
    pub fn margins(&self, grid: &[f64]) -> Margins {
        let l = |s: C64| self.open_loop(s.im);
        freq::margins(&l, grid)
    }

    /// Closed loop from the reference r to the plant output y. States:
    /// plant x, the delayed command u (= controller output of the previous
    /// step), controller xi.
    pub fn closed_loop(&self) -> DiscreteSs {
        let p = &self.plant.model;
        let c = &self.controller;
        let (np, nc) = (p.a.nrows(), c.a.nrows());
        let n = np + 1 + nc;
        let mut a = DMatrix::zeros(n, n);
        let mut b = DVector::zeros(n);
        let mut out = DVector::zeros(n);
        // e = r - c_p x - d_p u
        a.view_mut((0, 0), (np, np)).copy_from(&p.a);
        a.view_mut((0, np), (np, 1)).copy_from(&p.b);
        for j in 0..np {
            a[(np, j)] = -c.d * p.c[j];
            for i in 0..nc {
                a[(np + 1 + i, j)] = -c.b[i] * p.c[j];
            }
        }
        a[(np, np)] = -c.d * p.d;
        for i in 0..nc {
            a[(np + 1 + i, np)] = -c.b[i] * p.d;
            a[(np, np + 1 + i)] = c.c[i];
            for k in 0..nc {
                a[(np + 1 + i, np + 1 + k)] = c.a[(i, k)];
            }
            b[np + 1 + i] = c.b[i];
        }
        b[np] = c.d;
        out.rows_mut(0, np).copy_from(&p.c);
        out[np] = p.d;
        DiscreteSs {
            a,
            b,
            c: out,
            d: 0.0,
        }
    }

    /// Closed-loop poles (eigenvalues of the closed-loop matrix, balanced
    /// first); `None` if the eigenvalue iteration fails.
    pub fn poles(&self) -> Option<Vec<C64>> {
        let mut a = self.closed_loop().a;
        balance(&mut a);
        let n = a.nrows();
        Schur::try_new(a, f64::EPSILON, 200 * n)
            .map(|s| s.complex_eigenvalues().iter().copied().collect())
    }

    /// Samples k beyond which the residue bound keeps |y_k - y_inf| <= `tol`;
    /// `None` when a pole is (numerically) repeated.
    fn proven_horizon(&self, poles: &[C64], tol: f64) -> Option<usize> {
        let n = poles.len() as f64;
        let mut k_max: f64 = 0.0;
        for &lam in poles {
            let r = lam.norm();
            if r < 1e-9 {
                continue; // dead-beat modes vanish after n samples
            }
            let deriv = self.open_shifted(lam, lam - 1.0).1;
            let amp = (1.0 / deriv / (lam - 1.0)).norm();
            if !amp.is_finite() {
                return None;
            }
            let k = (n * amp / tol).ln() / (-r.ln());
            k_max = k_max.max(k);
        }
        if !k_max.is_finite() {
            return None;
        }
        Some((1.25 * k_max).ceil() as usize + poles.len() + 8)
    }

    /// Unit reference step from rest, sampled at the steps: settling time
    /// and overshoot, with early exits as set in `opt`.
    pub fn step_metrics(&self, opt: &StepOptions) -> Result<StepMetrics, StepAbort> {
        let cl = self.closed_loop();
        let n = cl.a.nrows();
        let y_inf = final_value(&cl);
        let tol = opt.band * y_inf.abs();
        let h = self.plant.h;
        let cap = (opt.t_cap / h).ceil() as usize;
        // Exact samples y_K = y_inf - c A^K x_inf (x_inf = (I - A)^-1 b) at
        // a few instants after `abort_after`: one outside the band proves
        // the settling time longer, without simulating. The first comes
        // before the eigenvalues, since most designs that get this far in a
        // search fail it.
        let k_a = (opt.abort_after / h).floor() as usize + 1;
        let probe = match steady_state(&cl) {
            Some(x_inf) if opt.abort_after.is_finite() && k_a < cap => {
                let v = powers_applied(&cl.a, &x_inf, &[k_a]).swap_remove(0);
                if cl.c.dot(&v).abs() > tol {
                    return Err(StepAbort::Slower);
                }
                Some(v)
            }
            _ => None,
        };
        let poles = self.poles().ok_or(StepAbort::Unstable)?;
        if poles.iter().any(|p| p.norm() >= 1.0) {
            return Err(StepAbort::Unstable);
        }
        let (k_end, proven) = match self.proven_horizon(&poles, tol) {
            Some(k) if k <= cap => (k, true),
            _ => (cap, false),
        };
        if let Some(mut v) = probe.filter(|_| k_a < k_end) {
            // The rest of up to PROBES instants, evenly from the limit to the horizon.
            let stride = (k_end - k_a).div_ceil(PROBES).max(1);
            let step_by = power(&cl.a, stride);
            let mut k = k_a + stride;
            while k <= k_end {
                v = &step_by * v;
                if cl.c.dot(&v).abs() > tol {
                    return Err(StepAbort::Slower);
                }
                k += stride;
            }
        }
        let a = row_major(&cl.a);
        let (b, c) = (cl.b.as_slice(), cl.c.as_slice());
        let mut x = vec![0.0; n];
        let mut next = vec![0.0; n];
        let mut y = Vec::with_capacity(k_end + 1);
        let mut peak = f64::NEG_INFINITY;
        let sign = y_inf.signum();
        for k in 0..=k_end {
            let yk: f64 = c.iter().zip(&x).map(|(ci, xi)| ci * xi).sum();
            peak = peak.max(sign * yk);
            if (peak - y_inf.abs()) > opt.max_overshoot * y_inf.abs() {
                return Err(StepAbort::Overshoot);
            }
            if (yk - y_inf).abs() > tol && k as f64 * h > opt.abort_after {
                return Err(StepAbort::Slower);
            }
            y.push(yk);
            for i in 0..n {
                let row = &a[i * n..(i + 1) * n];
                next[i] = row.iter().zip(&x).map(|(aij, xj)| aij * xj).sum::<f64>() + b[i];
            }
            std::mem::swap(&mut x, &mut next);
        }
        let t: Vec<f64> = (0..y.len()).map(|k| k as f64 * h).collect();
        Ok(StepMetrics {
            settling_time: step::settling_time(&t, &y, y_inf, opt.band),
            overshoot: step::overshoot(&y, y_inf),
            final_value: y_inf,
            samples: y.len(),
            proven,
        })
    }

    /// Sampled unit-step response up to `t_end`.
    pub fn step_response(&self, t_end: f64) -> Response {
        let cl = self.closed_loop();
        let h = self.plant.h;
        let n = (t_end / h).round() as usize + 1;
        let mut x = DVector::zeros(cl.a.nrows());
        let mut t = Vec::with_capacity(n);
        let mut y = Vec::with_capacity(n);
        for k in 0..n {
            t.push(k as f64 * h);
            y.push(cl.c.dot(&x));
            x = &cl.a * &x + &cl.b;
        }
        Response { t, y }
    }
}

/// Steady state of a unit step, x_inf = (I - A)^-1 b.
fn steady_state(m: &DiscreteSs) -> Option<DVector<f64>> {
    let n = m.a.nrows();
    (DMatrix::<f64>::identity(n, n) - &m.a).lu().solve(&m.b)
}

/// Final value of a unit step, c (I - A)^-1 b + d.
fn final_value(m: &DiscreteSs) -> f64 {
    steady_state(m).map_or(f64::NAN, |x| m.c.dot(&x) + m.d)
}

/// A^k by repeated squaring.
fn power(a: &DMatrix<f64>, mut k: usize) -> DMatrix<f64> {
    let n = a.nrows();
    let mut result = DMatrix::<f64>::identity(n, n);
    let mut base = a.clone();
    while k > 0 {
        if k & 1 == 1 {
            result = &result * &base;
        }
        base = &base * &base;
        k >>= 1;
    }
    result
}

/// A^k v for each k of `ks`, by the binary powers A^(2^i).
fn powers_applied(a: &DMatrix<f64>, v: &DVector<f64>, ks: &[usize]) -> Vec<DVector<f64>> {
    let k_max = ks.iter().copied().max().unwrap_or(0);
    let mut pows = vec![a.clone()];
    while (1usize << pows.len()) <= k_max {
        let last = pows.last().unwrap();
        pows.push(last * last);
    }
    ks.iter()
        .map(|&k| {
            let mut x = v.clone();
            for (i, p) in pows.iter().enumerate() {
                if k & (1 << i) != 0 {
                    x = p * x;
                }
            }
            x
        })
        .collect()
}

/// Osborne balancing by powers of two (eigenvalues unchanged, rounding
/// spread evenly when the states have very different scales).
fn balance(a: &mut DMatrix<f64>) {
    let n = a.nrows();
    for _ in 0..20 {
        let mut done = true;
        for i in 0..n {
            let (mut r, mut c) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    r += a[(i, j)].abs();
                    c += a[(j, i)].abs();
                }
            }
            if r == 0.0 || c == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let s = r + c;
            let (mut rr, mut cc) = (r, c);
            while cc < rr / 2.0 {
                f *= 2.0;
                cc *= 2.0;
                rr /= 2.0;
            }
            while cc > rr * 2.0 {
                f /= 2.0;
                cc /= 2.0;
                rr *= 2.0;
            }
            if (rr + cc) < 0.95 * s {
                done = false;
                for j in 0..n {
                    a[(i, j)] /= f;
                    a[(j, i)] *= f;
                }
            }
        }
        if done {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::poly::Poly;

    fn gain_ctrl(k: f64) -> DiscreteSs {
        DiscreteSs {
            a: DMatrix::zeros(1, 1),
            b: DVector::zeros(1),
            c: DVector::zeros(1),
            d: k,
        }
    }

    #[test]
    fn sampled_first_order_lag_is_the_textbook_zoh() {
        // a/(s+a) behind a ZOH: (1 - e^{-a h}) / (z - e^{-a h}).
        let (a, h) = (30.0, 1e-3);
        let g = Tf::new(Poly::constant(a), Poly::new(vec![a, 1.0]));
        let sp = SampledPlant::new(&g, h).unwrap();
        let q = (-a * h).exp();
        for w in [0.01, 1.0, 100.0, 3000.0] {
            let z = C64::from_polar(1.0, w * h);
            let want = (1.0 - q) / (z - q);
            assert!((sp.eval_w(w) - want).norm() < 1e-12 * want.norm(), "w {w}");
        }
    }

    #[test]
    fn integrator_with_delay_loop_matches_its_recurrence() {
        // G = 1/s sampled: h/(z-1); L = K h / (z (z-1)). With K h = 1/4 the
        // closed loop z^2 - z + 1/4 = (z - 1/2)^2: a double pole (the static
        // controller's dummy state adds a hidden pole at 0).
        let h = 1e-2;
        let sp = SampledPlant::new(&Tf::integrator(), h).unwrap();
        let lp = DelayedLoop::new(&sp, gain_ctrl(0.25 / h));
        let poles = lp.poles().unwrap();
        let moving: Vec<_> = poles.iter().filter(|p| p.norm() > 1e-12).collect();
        assert_eq!(moving.len(), 2);
        for p in moving {
            assert!((p - C64::new(0.5, 0.0)).norm() < 1e-6, "{p}");
        }
        // K h = 0.2: poles 0.5 +- sqrt(0.05); step y_k = 1 - (sum of modes).
        let lp = DelayedLoop::new(&sp, gain_ctrl(0.2 / h));
        let m = lp.step_metrics(&StepOptions::default()).unwrap();
        assert!(m.proven && (m.final_value - 1.0).abs() < 1e-12);
        let r = lp.step_response(1.0);
        // Recurrence y_{k+2} = y_{k+1} - 0.2 y_k + 0.2, y_0 = y_1 = 0.
        let mut yy = vec![0.0, 0.0];
        for k in 0..r.y.len() - 2 {
            yy.push(yy[k + 1] - 0.2 * yy[k] + 0.2);
        }
        for (a, b) in r.y.iter().zip(&yy) {
            assert!((a - b).abs() < 1e-12);
        }
        let ts = step::settling_time(&r.t, &yy, 1.0, 0.02).unwrap();
        assert!((m.settling_time.unwrap() - ts).abs() < 1e-12);
        // The margins: |L| = 1 where 0.2 = |z - 1| = 2 sin(wh/2).
        let grid = freq::log_space(0.1, 0.999 * std::f64::consts::PI / h, 400);
        let mg = lp.margins(&grid);
        let wc = 2.0 * (0.1f64).asin() / h;
        assert!((mg.gain_crossover.unwrap() - wc).abs() < 1e-6 * wc);
        // Phase of 1/(z (z-1)) at w: -(w h) - (pi/2 + w h/2).
        let pm = 180.0 - (1.5 * wc * h).to_degrees() - 90.0;
        assert!((mg.phase_margin_deg - pm).abs() < 1e-6);
    }

    #[test]
    fn unstable_and_overshooting_loops_are_reported() {
        let h = 1e-2;
        let sp = SampledPlant::new(&Tf::integrator(), h).unwrap();
        let lp = DelayedLoop::new(&sp, gain_ctrl(1.1 / h));
        assert_eq!(
            lp.step_metrics(&StepOptions::default()),
            Err(StepAbort::Unstable)
        );
        let lp = DelayedLoop::new(&sp, gain_ctrl(0.8 / h));
        let opt = StepOptions {
            max_overshoot: 0.05,
            ..Default::default()
        };
        assert_eq!(lp.step_metrics(&opt), Err(StepAbort::Overshoot));
        let lp = DelayedLoop::new(&sp, gain_ctrl(0.01 / h));
        let opt = StepOptions {
            abort_after: 0.05,
            ..Default::default()
        };
        assert_eq!(lp.step_metrics(&opt), Err(StepAbort::Slower));
    }

    #[test]
    fn delayed_feedback_plant_is_the_sampled_loop_formula() {
        // y = a/(s+a) u, z = b/(s+a) u, u = w + k z^-1 z:
        // G(z) = Gy(z) / (1 - k z^-1 Gz(z)) with the textbook ZOH terms.
        let (a, b, k, h) = (40.0, 3.0, -2.0, 1e-3);
        let gy = Tf::new(Poly::constant(a), Poly::new(vec![a, 1.0]));
        let gz = Tf::new(Poly::constant(b), Poly::new(vec![a, 1.0]));
        let sp = SampledPlant::with_delayed_feedback(&gy, &gz, k, h).unwrap();
        let q = (-a * h).exp();
        for w in [0.1, 10.0, 1000.0] {
            let z = C64::from_polar(1.0, w * h);
            let zy = (1.0 - q) / (z - q);
            let zz = zy * (b / a);
            let want = zy / (1.0 - zz * k / z);
            assert!((sp.eval_w(w) - want).norm() < 1e-12 * want.norm(), "w {w}");
        }
        let other = Tf::new(Poly::constant(1.0), Poly::new(vec![1.0, 1.0]));
        assert!(SampledPlant::with_delayed_feedback(&gy, &other, k, h).is_err());
    }

    #[test]
    fn grid_covers_a_resonance() {
        let (wn, z) = (400.0, 0.01);
        let g = Tf::new(
            Poly::constant(wn * wn),
            Poly::new(vec![wn * wn, 2.0 * z * wn, 1.0]),
        );
        let w = frequency_grid(&g, 1e-4, 1.0, 20);
        let near = w.iter().filter(|&&x| (x - wn).abs() < 2.0 * z * wn).count();
        assert!(near >= 20, "{near}");
        assert!(w.windows(2).all(|p| p[0] < p[1]));
    }
}
