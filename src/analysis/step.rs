//! Time responses of rational (delay-free) LTI models.
//!
//! A transfer function is realised in controllable canonical form and
//! integrated with the zero-order-hold discretisation `Ad = e^{A dt}`,
//! `Bd = int_0^dt e^{A t} dt B`, both read off one matrix exponential of the
//! augmented matrix `[[A, B], [0, 0]] dt`. For a piecewise-constant input
//! (a step in particular) this is exact at the sample instants: no
//! integration error, whatever the stiffness of the model.

use crate::analysis::tf::{Tf, TfError};
use nalgebra::{DMatrix, DVector};

/// Single-input single-output state-space model `x' = A x + B u`, `y = C x + D u`.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    /// State matrix (n x n).
    pub a: DMatrix<f64>,
    /// Input vector (n).
    pub b: DVector<f64>,
    /// Output row (n).
    pub c: DVector<f64>,
    /// Direct feedthrough.
    pub d: f64,
}

impl StateSpace {
    /// Controllable canonical realisation of a proper, delay-free `Tf`, diagonally scaled.
    ///
    /// State `i` is the `i`-th derivative of the canonical state divided by
    /// `sigma^i`, `sigma = |a_0|^(1/n)` (a typical pole magnitude). Without
    /// that scaling the SEA models, whose coefficients span ~12 decades, give
    /// a badly conditioned matrix exponential.
    pub fn from_tf(tf: &Tf) -> Result<Self, TfError> {
        if tf.delay != 0.0 {
            return Err(TfError::HasDelay);
        }
        if tf.den.is_zero() {
            return Err(TfError::ZeroDenominator);
        }
        if !tf.is_proper() {
            return Err(TfError::Improper);
        }
        let n = tf.den.degree();
        let lead = tf.den.leading();
        let a: Vec<f64> = (0..n).map(|i| tf.den.coeff(i) / lead).collect();
        let bn: Vec<f64> = (0..=n).map(|i| tf.num.coeff(i) / lead).collect();
        let d = bn[n];
        let mut sigma = if n > 0 {
            a[0].abs().powf(1.0 / n as f64)
        } else {
            1.0
        };
        if !(sigma.is_finite() && sigma > 0.0) {
            sigma = 1.0;
        }
        let mut am = DMatrix::zeros(n, n);
        let mut b = DVector::zeros(n);
        let mut c = DVector::zeros(n);
        for i in 0..n {
            if i + 1 < n {
                am[(i, i + 1)] = sigma;
            }
            // Last row: -a_j z^(j) / sigma^(n-1) expressed in scaled states.
            am[(n - 1, i)] = -a[i] * sigma.powi(i as i32 - (n as i32 - 1));
            c[i] = (bn[i] - d * a[i]) * sigma.powi(i as i32);
        }
        if n > 0 {
            b[n - 1] = sigma.powi(-(n as i32 - 1));
        }
        Ok(StateSpace { a: am, b, c, d })
    }

    /// Number of states.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// Zero-order-hold discretisation `(Ad, Bd)` for sample time `dt`.
    pub fn discretize_zoh(&self, dt: f64) -> (DMatrix<f64>, DVector<f64>) {
        let n = self.order();
        let mut m = DMatrix::zeros(n + 1, n + 1);
        m.view_mut((0, 0), (n, n)).copy_from(&(&self.a * dt));
        m.view_mut((0, n), (n, 1)).copy_from(&(&self.b * dt));
        let e = m.exp();
        let ad = e.view((0, 0), (n, n)).into_owned();
        let bd = e.view((0, n), (n, 1)).column(0).into_owned();
        (ad, bd)
    }

    /// Response from zero state to inputs `u[k]` held over `[k dt, (k+1) dt)`; `y[k]` at `k dt`.
    pub fn simulate_zoh(&self, dt: f64, u: &[f64]) -> Vec<f64> {
        let (ad, bd) = self.discretize_zoh(dt);
        let mut x = DVector::zeros(self.order());
        let mut y = Vec::with_capacity(u.len());
        for &uk in u {
            y.push(self.c.dot(&x) + self.d * uk);
            x = &ad * &x + &bd * uk;
        }
        y
    }
}

/// Sampled time response.
#[derive(Clone, Debug, PartialEq)]
pub struct Response {
    /// Sample times [s].
    pub t: Vec<f64>,
    /// Output samples.
    pub y: Vec<f64>,
}

impl Response {
    /// 2 %-style settling time for the band `band` (0.02 for 2 %) around `y_final`.
    pub fn settling_time(&self, y_final: f64, band: f64) -> Option<f64> {
        settling_time(&self.t, &self.y, y_final, band)
    }

    /// Fractional overshoot beyond `y_final` (0.1 = 10 %).
    pub fn overshoot(&self, y_final: f64) -> f64 {
        overshoot(&self.y, y_final)
    }

    /// 10-90 % rise time towards `y_final`.
    pub fn rise_time(&self, y_final: f64) -> Option<f64> {
        rise_time(&self.t, &self.y, y_final, 0.1, 0.9)
    }

    /// Last sample, a stand-in for the final value of a settled response.
    pub fn last(&self) -> f64 {
        *self.y.last().unwrap_or(&f64::NAN)
    }
}

/// Unit-step response of a proper, delay-free `Tf` from rest, sampled at `k dt` up to `t_end`.
pub fn step_response(tf: &Tf, t_end: f64, dt: f64) -> Result<Response, TfError> {
    let ss = StateSpace::from_tf(tf)?;
    let n = (t_end / dt).round() as usize + 1;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let y = ss.simulate_zoh(dt, &vec![1.0; n]);
    Ok(Response { t, y })
}

/// Time after which `y` stays within `band * |y_final|` of `y_final`; `None` if it never settles.
///
/// The instant is interpolated linearly between the last sample outside the
/// band and the next one, so it does not snap to the sample grid.
pub fn settling_time(t: &[f64], y: &[f64], y_final: f64, band: f64) -> Option<f64> {
    let tol = band * y_final.abs();
    let err = |k: usize| (y[k] - y_final).abs() - tol;
    let last_out = (0..y.len()).rev().find(|&k| err(k) > 0.0);
    match last_out {
        None => Some(*t.first()?),
        Some(k) if k + 1 >= y.len() => None,
        Some(k) => {
            let (e0, e1) = (err(k), err(k + 1));
            let frac = e0 / (e0 - e1);
            Some(t[k] + frac * (t[k + 1] - t[k]))
        }
    }
}

/// Time for `y` to first go from `lo` to `hi` (fractions of `y_final`, e.g. 0.1 and 0.9).
///
/// Each crossing is interpolated linearly between samples.
pub fn rise_time(t: &[f64], y: &[f64], y_final: f64, lo: f64, hi: f64) -> Option<f64> {
    let crossing = |level: f64| -> Option<f64> {
        let target = level * y_final;
        let above = |v: f64| {
            if y_final >= 0.0 {
                v >= target
            } else {
                v <= target
            }
        };
        let k = y.iter().position(|&v| above(v))?;
        if k == 0 {
            return Some(t[0]);
        }
        let frac = (target - y[k - 1]) / (y[k] - y[k - 1]);
        Some(t[k - 1] + frac * (t[k] - t[k - 1]))
    };
    Some(crossing(hi)? - crossing(lo)?)
}

/// Fractional overshoot of `y` beyond `y_final` in the direction of `y_final` (never negative).
pub fn overshoot(y: &[f64], y_final: f64) -> f64 {
    let sign = if y_final < 0.0 { -1.0 } else { 1.0 };
    let peak = y.iter().map(|v| sign * v).fold(f64::NEG_INFINITY, f64::max);
    ((peak - sign * y_final) / y_final.abs()).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::poly::Poly;

    #[test]
    fn first_order_step_is_exact() {
        // a/(s+a): y = 1 - e^{-a t}; 2 % settling at ln(50)/a, no overshoot.
        let a = 4.0;
        let tf = Tf::new(Poly::constant(a), Poly::new(vec![a, 1.0]));
        let r = step_response(&tf, 3.0, 1e-3).unwrap();
        for (t, y) in r.t.iter().zip(&r.y) {
            assert!((y - (1.0 - (-a * t).exp())).abs() < 1e-12);
        }
        let ts = r.settling_time(1.0, 0.02).unwrap();
        assert!((ts - 50f64.ln() / a).abs() < 1e-6);
        // 10-90 % rise time of a first-order lag: ln(9)/a.
        assert!((r.rise_time(1.0).unwrap() - 9f64.ln() / a).abs() < 1e-6);
        assert_eq!(r.overshoot(1.0), 0.0);
    }

    #[test]
    fn second_order_underdamped_step() {
        // w0^2/(s^2 + 2 z w0 s + w0^2):
        // y = 1 - e^{-z w0 t} (cos wd t + z/sqrt(1-z^2) sin wd t),
        // overshoot exp(-z pi / sqrt(1-z^2)).
        let (w0, z): (f64, f64) = (50.0, 0.3);
        let wd = w0 * (1.0 - z * z).sqrt();
        let tf = Tf::new(
            Poly::constant(w0 * w0),
            Poly::new(vec![w0 * w0, 2.0 * z * w0, 1.0]),
        );
        let r = step_response(&tf, 0.6, 1e-4).unwrap();
        for (t, y) in r.t.iter().zip(&r.y) {
            let e = 1.0
                - (-z * w0 * t).exp()
                    * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin());
            assert!((y - e).abs() < 1e-10, "t={t}: {y} vs {e}");
        }
        let os = (-z * std::f64::consts::PI / (1.0 - z * z).sqrt()).exp();
        assert!((r.overshoot(1.0) - os).abs() < 1e-5);
    }

    #[test]
    fn feedthrough_and_zero() {
        // (s+2)/(s+1) = 1 + 1/(s+1): y = 2 - e^{-t}, y(0) = 1.
        let tf = Tf::new(Poly::new(vec![2.0, 1.0]), Poly::new(vec![1.0, 1.0]));
        let r = step_response(&tf, 2.0, 0.01).unwrap();
        for (t, y) in r.t.iter().zip(&r.y) {
            assert!((y - (2.0 - (-t).exp())).abs() < 1e-12);
        }
    }

    #[test]
    fn stiff_fourth_order_with_wide_coefficients() {
        // (w/(s+w))^4 with w = 2 pi 20: y = 1 - e^{-wt}(1 + wt + (wt)^2/2 + (wt)^3/6).
        let w = 2.0 * std::f64::consts::PI * 20.0;
        let tf = Tf::new(Poly::constant(w.powi(4)), Poly::new(vec![w, 1.0]).powi(4));
        let r = step_response(&tf, 0.2, 1e-4).unwrap();
        for (t, y) in r.t.iter().zip(&r.y) {
            let x = w * t;
            let e = 1.0 - (-x).exp() * (1.0 + x + x * x / 2.0 + x * x * x / 6.0);
            assert!((y - e).abs() < 1e-9);
        }
    }

    #[test]
    fn settling_and_overshoot_helpers() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = [0.0, 1.5, 0.9, 1.01, 1.0];
        // Last sample outside 2 % is t=2 (error 0.1), next error 0.01:
        // crossing of 0.02 at 2 + (0.08/0.09).
        let ts = settling_time(&t, &y, 1.0, 0.02).unwrap();
        assert!((ts - (2.0 + 0.08 / 0.09)).abs() < 1e-12);
        assert!((overshoot(&y, 1.0) - 0.5).abs() < 1e-12);
        assert_eq!(
            settling_time(&t, &[0.0, 0.0, 0.0, 0.0, 0.5], 1.0, 0.02),
            None
        );
        assert!((overshoot(&[0.0, -1.2, -1.0], -1.0) - 0.2).abs() < 1e-12);
        assert!(StateSpace::from_tf(&Tf::s()).is_err());
    }
}
