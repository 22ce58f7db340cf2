//! Transfer functions: rational `num(s)/den(s)` times an optional pure delay
//! `e^{-T s}`, evaluated exactly at any complex `s` (the delay is never
//! replaced by a Padé approximant, so phase at `s = jw` is exact).
//!
//! Loops that contain delays are not rational, so they cannot be closed into a
//! `Tf`. For those, anything implementing [`FreqResponse`] (including plain
//! closures `Fn(Complex<f64>) -> Complex<f64>`) can be composed pointwise and
//! handed to the frequency-domain tools in `freq`.

use crate::analysis::poly::Poly;
use nalgebra::Complex;
use std::f64::consts::PI;
use std::fmt;
use std::ops::Mul;

/// Anything that can be evaluated at a complex frequency `s`.
pub trait FreqResponse {
    /// Value of the system at the complex point `s`.
    fn eval(&self, s: Complex<f64>) -> Complex<f64>;

    /// Value on the imaginary axis, `s = j w` with `w` in rad/s.
    fn eval_jw(&self, w: f64) -> Complex<f64> {
        self.eval(Complex::new(0.0, w))
    }
}

impl<F: Fn(Complex<f64>) -> Complex<f64>> FreqResponse for F {
    fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        self(s)
    }
}

/// Errors of operations that would leave the class of rational-with-delay systems.
#[derive(Clone, Debug, PartialEq)]
pub enum TfError {
    /// A feedback loop containing a delay is not rational (use a closure instead).
    DelayInLoop,
    /// Adding two systems with different delays gives no single delay.
    DelayMismatch,
    /// The denominator is the zero polynomial.
    ZeroDenominator,
    /// The operation needs a proper transfer function.
    Improper,
    /// The operation needs a delay-free transfer function.
    HasDelay,
}

impl fmt::Display for TfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let msg = match self {
            TfError::DelayInLoop => "a feedback loop with a delay is not rational",
            TfError::DelayMismatch => "cannot add transfer functions with different delays",
            TfError::ZeroDenominator => "denominator is the zero polynomial",
            TfError::Improper => "transfer function is improper (deg num > deg den)",
            TfError::HasDelay => "transfer function has a delay",
        };
        f.write_str(msg)
    }
}

impl std::error::Error for TfError {}

/// `num(s) / den(s) * e^{-delay s}`, delay in seconds.
#[derive(Clone, Debug, PartialEq)]
pub struct Tf {
    /// Numerator polynomial.
    pub num: Poly,
    /// Denominator polynomial.
    pub den: Poly,
    /// Pure delay T >= 0 in seconds.
    pub delay: f64,
}

impl Tf {
    /// Rational transfer function without delay.
    pub fn new(num: Poly, den: Poly) -> Self {
        Tf {
            num,
            den,
            delay: 0.0,
        }
    }

    /// Same system with the delay set to `t` seconds.
    pub fn with_delay(mut self, t: f64) -> Self {
        self.delay = t;
        self
    }

    /// Static gain `k`.
    pub fn gain(k: f64) -> Self {
        Tf::new(Poly::constant(k), Poly::constant(1.0))
    }

    /// Differentiator `s`.
    pub fn s() -> Self {
        Tf::new(Poly::s(), Poly::constant(1.0))
    }

    /// Integrator `1/s`.
    pub fn integrator() -> Self {
        Tf::new(Poly::constant(1.0), Poly::s())
    }

    /// Pure delay `e^{-t s}`.
    pub fn pure_delay(t: f64) -> Self {
        Tf::gain(1.0).with_delay(t)
    }

    /// First-order low-pass `2 pi f / (s + 2 pi f)`, `f` in Hz (unity DC gain).
    pub fn lowpass(f_hz: f64) -> Self {
        let w = 2.0 * PI * f_hz;
        Tf::new(Poly::constant(w), Poly::new(vec![w, 1.0]))
    }

    /// Series connection (product); delays add.
    pub fn series(&self, other: &Tf) -> Tf {
        Tf {
            num: &self.num * &other.num,
            den: &self.den * &other.den,
            delay: self.delay + other.delay,
        }
    }

    /// Parallel connection (sum); both must carry the same delay.
    pub fn parallel(&self, other: &Tf) -> Result<Tf, TfError> {
        if self.delay != other.delay {
            return Err(TfError::DelayMismatch);
        }
        Ok(Tf {
            num: &(&self.num * &other.den) + &(&other.num * &self.den),
            den: &self.den * &other.den,
            delay: self.delay,
        })
    }

    /// Negative feedback `G / (1 + G H)` with `self = G`; the loop must be delay-free.
    pub fn feedback(&self, h: &Tf) -> Result<Tf, TfError> {
        if self.delay != 0.0 || h.delay != 0.0 {
            return Err(TfError::DelayInLoop);
        }
        let den = &(&self.den * &h.den) + &(&self.num * &h.num);
        if den.is_zero() {
            return Err(TfError::ZeroDenominator);
        }
        Ok(Tf::new(&self.num * &h.den, den))
    }

    /// Scales the numerator by `k`.
    pub fn scale(&self, k: f64) -> Tf {
        Tf {
            num: self.num.scale(k),
            den: self.den.clone(),
            delay: self.delay,
        }
    }

    /// Poles (roots of the denominator).
    pub fn poles(&self) -> Vec<Complex<f64>> {
        self.den.roots()
    }

    /// Finite zeros (roots of the numerator).
    pub fn zeros(&self) -> Vec<Complex<f64>> {
        self.num.roots()
    }

    /// Value at s = 0 (the delay contributes 1); infinite for a pole at 0.
    pub fn dc_gain(&self) -> f64 {
        self.num.coeff(0) / self.den.coeff(0)
    }

    /// True when deg num <= deg den.
    pub fn is_proper(&self) -> bool {
        self.num.is_zero() || self.num.degree() <= self.den.degree()
    }
}

impl FreqResponse for Tf {
    fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        let r = self.num.eval(s) / self.den.eval(s);
        if self.delay == 0.0 {
            r
        } else {
            r * (-s * self.delay).exp()
        }
    }
}

impl Mul for &Tf {
    type Output = Tf;
    fn mul(self, o: &Tf) -> Tf {
        self.series(o)
    }
}

/// `e^{-t s}` evaluated exactly, for building block diagrams as closures.
pub fn delay_at(t: f64, s: Complex<f64>) -> Complex<f64> {
    (-s * t).exp()
}

/// `2 pi f / (s + 2 pi f)` at `s`; `None` means no filter (returns 1).
pub fn lowpass_at(f_hz: Option<f64>, s: Complex<f64>) -> Complex<f64> {
    match f_hz {
        Some(f) => {
            let w = 2.0 * PI * f;
            Complex::new(w, 0.0) / (s + w)
        }
        None => Complex::new(1.0, 0.0),
    }
}

/// Pointwise negative feedback `g / (1 + g h)`.
pub fn feedback_at(g: Complex<f64>, h: Complex<f64>) -> Complex<f64> {
    g / (1.0 + g * h)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn j(w: f64) -> Complex<f64> {
        Complex::new(0.0, w)
    }

    #[test]
    fn delay_phase_is_exactly_minus_w_t() {
        let t = 0.5e-3;
        let d = Tf::pure_delay(t);
        for &w in &[1.0, 100.0, 1000.0, 5000.0] {
            let v = d.eval_jw(w);
            assert!((v.norm() - 1.0).abs() < 1e-15);
            // Compare as a rotation so wrapping at +-pi does not matter.
            let expected = Complex::new((w * t).cos(), -(w * t).sin());
            assert!((v - expected).norm() < 1e-14);
        }
        // Below pi, the principal argument equals -w T itself.
        assert!((d.eval_jw(2000.0).arg() + 1.0).abs() < 1e-15);
    }

    #[test]
    fn lowpass_is_minus_3db_at_cutoff() {
        let q = Tf::lowpass(50.0);
        let v = q.eval_jw(2.0 * PI * 50.0);
        assert!((v.norm() - 0.5f64.sqrt()).abs() < 1e-14);
        assert!((v.arg() + PI / 4.0).abs() < 1e-14);
        assert!((q.dc_gain() - 1.0).abs() < 1e-15);
        assert_eq!(lowpass_at(None, j(3.0)), Complex::new(1.0, 0.0));
        assert!((lowpass_at(Some(50.0), j(314.159)) - q.eval_jw(314.159)).norm() < 1e-15);
    }

    #[test]
    fn feedback_of_integrator_is_first_order_lag() {
        // k/s closed with unity feedback is k/(s + k).
        let g = Tf::integrator().scale(3.0);
        let t = g.feedback(&Tf::gain(1.0)).unwrap();
        assert_eq!(t.num.coeffs(), &[3.0]);
        assert_eq!(t.den.coeffs(), &[3.0, 1.0]);
        let w = 2.0;
        let expected = Complex::new(3.0, 0.0) / Complex::new(3.0, w);
        assert!((t.eval_jw(w) - expected).norm() < 1e-15);
        assert!((feedback_at(g.eval_jw(w), Complex::new(1.0, 0.0)) - expected).norm() < 1e-15);
        assert_eq!(g.feedback(&Tf::pure_delay(1e-3)), Err(TfError::DelayInLoop));
    }

    #[test]
    fn series_and_parallel() {
        // 1/(s+1) + 1/(s+2) = (2s + 3)/((s+1)(s+2))
        let a = Tf::new(Poly::constant(1.0), Poly::new(vec![1.0, 1.0]));
        let b = Tf::new(Poly::constant(1.0), Poly::new(vec![2.0, 1.0]));
        let p = a.parallel(&b).unwrap();
        assert_eq!(p.num.coeffs(), &[3.0, 2.0]);
        assert_eq!(p.den.coeffs(), &[2.0, 3.0, 1.0]);
        let s = &a.with_delay(1e-3) * &b.with_delay(2e-3);
        assert!((s.delay - 3e-3).abs() < 1e-18);
        let w = 7.0;
        let expected = Complex::new(1.0, 0.0) / (Complex::new(1.0, w) * Complex::new(2.0, w))
            * Complex::new(0.0, -w * 3e-3).exp();
        assert!((s.eval_jw(w) - expected).norm() < 1e-15);
        assert_eq!(
            Tf::pure_delay(1.0).parallel(&Tf::gain(1.0)),
            Err(TfError::DelayMismatch)
        );
    }

    #[test]
    fn closures_are_frequency_responses() {
        let f = |s: Complex<f64>| 1.0 / (s + 1.0);
        assert!((f.eval_jw(1.0) - Complex::new(0.5, -0.5)).norm() < 1e-15);
    }
}
