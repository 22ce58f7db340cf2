//! Real polynomials in one variable.
//!
//! Coefficients are stored in ASCENDING order: `c[i]` multiplies `s^i`, so
//! `Poly::new(vec![2.0, 3.0, 1.0])` is `s^2 + 3 s + 2`. Ascending order keeps
//! the index equal to the power, which makes products and the coefficient
//! comparisons of the gain-selection tests read like the paper's `D_i s^i`.

use nalgebra::{Complex, DMatrix, Schur};
use std::ops::{Add, Mul, Neg, Sub};

/// A real polynomial with coefficients in ascending powers of `s`.
#[derive(Clone, Debug, PartialEq)]
pub struct Poly {
    c: Vec<f64>,
}

impl Poly {
    /// Builds a polynomial from ascending coefficients; trailing zeros are dropped.
    pub fn new(coeffs: Vec<f64>) -> Self {
        let mut p = Poly { c: coeffs };
        p.trim();
        p
    }

    /// Builds a polynomial from coefficients given in descending powers (MATLAB order).
    pub fn from_descending(coeffs: &[f64]) -> Self {
        Poly::new(coeffs.iter().rev().copied().collect())
    }

    /// The constant polynomial `k`.
    pub fn constant(k: f64) -> Self {
        Poly::new(vec![k])
    }

    /// The polynomial `s`.
    pub fn s() -> Self {
        Poly::new(vec![0.0, 1.0])
    }

    /// The monic polynomial with the given real roots, `prod (s - r)`.
    pub fn from_real_roots(roots: &[f64]) -> Self {
        roots
            .iter()
            .fold(Poly::constant(1.0), |p, &r| &p * &Poly::new(vec![-r, 1.0]))
    }

    /// `p^n` by repeated multiplication.
    pub fn powi(&self, n: u32) -> Self {
        (0..n).fold(Poly::constant(1.0), |acc, _| &acc * self)
    }

    /// Ascending coefficients (empty for the zero polynomial).
    pub fn coeffs(&self) -> &[f64] {
        &self.c
    }

    /// Coefficient of `s^i` (zero beyond the degree).
    pub fn coeff(&self, i: usize) -> f64 {
        self.c.get(i).copied().unwrap_or(0.0)
    }

    /// Degree; the zero polynomial reports 0.
    pub fn degree(&self) -> usize {
        self.c.len().saturating_sub(1)
    }

    /// True for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.c.is_empty()
    }

    /// Leading (highest-power) coefficient, 0 for the zero polynomial.
    pub fn leading(&self) -> f64 {
        self.c.last().copied().unwrap_or(0.0)
    }

    /// Multiplies every coefficient by `k`.
    pub fn scale(&self, k: f64) -> Self {
        Poly::new(self.c.iter().map(|a| a * k).collect())
    }

    /// Derivative d/ds.
    pub fn derivative(&self) -> Self {
        Poly::new(
            self.c
                .iter()
                .enumerate()
                .skip(1)
                .map(|(i, a)| a * i as f64)
                .collect(),
        )
    }

    /// Value at a complex point (Horner).
    pub fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        self.c
            .iter()
            .rev()
            .fold(Complex::new(0.0, 0.0), |acc, &a| acc * s + a)
    }

    /// Value at a real point (Horner).
    pub fn eval_real(&self, x: f64) -> f64 {
        self.c.iter().rev().fold(0.0, |acc, &a| acc * x + a)
    }

    /// All complex roots, via eigenvalues of the companion matrix.
    ///
    /// Zero roots are split off exactly first; the rest is rescaled
    /// (s = sigma x with sigma the geometric mean root magnitude) because the
    /// Schur iteration in nalgebra does no balancing and SEA polynomials span
    /// ten decades of coefficients. Each root is then polished by Newton steps
    /// on the original polynomial.
    pub fn roots(&self) -> Vec<Complex<f64>> {
        let mut out = Vec::new();
        let lead_zeros = self.c.iter().take_while(|&&a| a == 0.0).count();
        out.extend((0..lead_zeros).map(|_| Complex::new(0.0, 0.0)));
        let q = &self.c[lead_zeros.min(self.c.len())..];
        let n = q.len().saturating_sub(1);
        if n == 0 {
            return out;
        }
        let sigma = (q[0] / q[n]).abs().powf(1.0 / n as f64);
        // Monic, scaled coefficients: x^n + a_{n-1} x^{n-1} + ... + a_0.
        let a: Vec<f64> = (0..n)
            .map(|i| q[i] / q[n] / sigma.powi((n - i) as i32))
            .collect();
        let mut comp = DMatrix::<f64>::zeros(n, n);
        for i in 1..n {
            comp[(i, i - 1)] = 1.0;
        }
        for i in 0..n {
            comp[(i, n - 1)] = -a[i];
        }
        // nalgebra's Francis iteration has no exceptional shifts and can cycle
        // forever on symmetric-looking companions such as x^4 + 1; bound it
        // and fall back to the Aberth-Ehrlich iteration.
        let scaled: Vec<Complex<f64>> = match Schur::try_new(comp, f64::EPSILON, 100 * n.max(10)) {
            Some(schur) => schur.complex_eigenvalues().iter().copied().collect(),
            None => {
                let mut monic = a.clone();
                monic.push(1.0);
                aberth(&Poly::new(monic))
            }
        };
        let d = self.derivative();
        for x in scaled {
            let mut z = x * sigma;
            for _ in 0..3 {
                let f = self.eval(z);
                let fp = d.eval(z);
                if fp.norm() == 0.0 {
                    break;
                }
                let next = z - f / fp;
                // Keep a Newton step only when it lowers the residual, so a
                // multiple root is not pushed away.
                if self.eval(next).norm() < f.norm() {
                    z = next;
                } else {
                    break;
                }
            }
            out.push(z);
        }
        out
    }

    fn trim(&mut self) {
        while self.c.last() == Some(&0.0) {
            self.c.pop();
        }
    }
}

impl Add for &Poly {
    type Output = Poly;
    fn add(self, o: &Poly) -> Poly {
        let n = self.c.len().max(o.c.len());
        Poly::new((0..n).map(|i| self.coeff(i) + o.coeff(i)).collect())
    }
}

impl Sub for &Poly {
    type Output = Poly;
    fn sub(self, o: &Poly) -> Poly {
        let n = self.c.len().max(o.c.len());
        Poly::new((0..n).map(|i| self.coeff(i) - o.coeff(i)).collect())
    }
}

impl Mul for &Poly {
    type Output = Poly;
    fn mul(self, o: &Poly) -> Poly {
        if self.is_zero() || o.is_zero() {
            return Poly::new(vec![]);
        }
        let mut c = vec![0.0; self.c.len() + o.c.len() - 1];
        for (i, a) in self.c.iter().enumerate() {
            for (j, b) in o.c.iter().enumerate() {
                c[i + j] += a * b;
            }
        }
        Poly::new(c)
    }
}

impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        self.scale(-1.0)
    }
}

impl Add for Poly {
    type Output = Poly;
    fn add(self, o: Poly) -> Poly {
        &self + &o
    }
}

impl Sub for Poly {
    type Output = Poly;
    fn sub(self, o: Poly) -> Poly {
        &self - &o
    }
}

impl Mul for Poly {
    type Output = Poly;
    fn mul(self, o: Poly) -> Poly {
        &self * &o
    }
}

/// Real roots of `a3 x^3 + a2 x^2 + a1 x + a0`, ascending, each polished by Newton.
///
/// Uses the trigonometric form when the depressed cubic has three real roots
/// (no cancellation, no complex arithmetic) and the cancellation-free Cardano
/// form `u - p/(3u)` when it has one. A repeated root is returned once per
/// multiplicity only when rounding keeps the discriminant non-positive; near a
/// double root either one or three (nearly equal) roots may come back. Falls
/// back to the quadratic (or linear) formula when `a3 == 0`.
pub fn real_cubic_roots(a3: f64, a2: f64, a1: f64, a0: f64) -> Vec<f64> {
    if a3 == 0.0 {
        return real_quadratic_roots(a2, a1, a0);
    }
    let (b, c, d) = (a2 / a3, a1 / a3, a0 / a3);
    // x = t - b/3 turns x^3 + b x^2 + c x + d into t^3 + p t + q.
    let shift = b / 3.0;
    let p = c - b * b / 3.0;
    let q = 2.0 * b * b * b / 27.0 - b * c / 3.0 + d;
    let half_q = q / 2.0;
    let third_p = p / 3.0;
    let disc = half_q * half_q + third_p * third_p * third_p;
    let mut t: Vec<f64> = if p == 0.0 && q == 0.0 {
        vec![0.0, 0.0, 0.0]
    } else if disc > 0.0 {
        // One real root. Choose the sign that avoids cancellation.
        let u = (-half_q - half_q.signum() * disc.sqrt()).cbrt();
        let u = if half_q == 0.0 { disc.sqrt().cbrt() } else { u };
        vec![if u != 0.0 { u - third_p / u } else { 0.0 }]
    } else {
        // Three real roots: t = 2 sqrt(-p/3) cos(phi/3 - 2 pi k / 3).
        let r = (-third_p).sqrt();
        let cos_arg = (-half_q / (r * r * r)).clamp(-1.0, 1.0);
        let phi = cos_arg.acos();
        (0..3)
            .map(|k| 2.0 * r * ((phi - 2.0 * std::f64::consts::PI * k as f64) / 3.0).cos())
            .collect()
    };
    for x in t.iter_mut() {
        *x -= shift;
        *x = newton_polish(&[a0, a1, a2, a3], *x);
    }
    t.sort_by(|a, b| a.total_cmp(b));
    t
}

/// Real roots of `a x^2 + b x + c`, ascending (stable form, no cancellation).
pub fn real_quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    if a == 0.0 {
        return if b != 0.0 { vec![-c / b] } else { vec![] };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return vec![];
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let mut r = if q == 0.0 {
        vec![0.0, 0.0]
    } else {
        vec![q / a, c / q]
    };
    r.sort_by(|x, y| x.total_cmp(y));
    r
}

/// All roots of `p` by the Aberth-Ehrlich simultaneous iteration (roots of modulus ~1 assumed).
fn aberth(p: &Poly) -> Vec<Complex<f64>> {
    let n = p.degree();
    let d = p.derivative();
    // Start on a circle, rotated off the real axis so that no start is a
    // symmetric fixed point.
    let mut z: Vec<Complex<f64>> = (0..n)
        .map(|k| Complex::from_polar(1.0, 2.0 * std::f64::consts::PI * k as f64 / n as f64 + 0.4))
        .collect();
    for _ in 0..500 {
        let mut max_step: f64 = 0.0;
        for k in 0..n {
            let ratio = p.eval(z[k]) / d.eval(z[k]);
            let repulsion: Complex<f64> = (0..n)
                .filter(|&j| j != k)
                .map(|j| 1.0 / (z[k] - z[j]))
                .sum();
            let step = ratio / (1.0 - ratio * repulsion);
            if step.is_finite() {
                z[k] -= step;
                max_step = max_step.max(step.norm() / z[k].norm().max(1.0));
            }
        }
        if max_step < 1e-15 {
            break;
        }
    }
    z
}

/// A few Newton steps on an ascending real polynomial, kept only while the residual drops.
fn newton_polish(c: &[f64], mut x: f64) -> f64 {
    let p = Poly::new(c.to_vec());
    let d = p.derivative();
    for _ in 0..4 {
        let f = p.eval_real(x);
        let fp = d.eval_real(x);
        if fp == 0.0 || f == 0.0 {
            break;
        }
        let next = x - f / fp;
        if p.eval_real(next).abs() < f.abs() {
            x = next;
        } else {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sorted_by_re_im(mut r: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
        r.sort_by(|a, b| {
            a.re.partial_cmp(&b.re)
                .unwrap()
                .then(a.im.partial_cmp(&b.im).unwrap())
        });
        r
    }

    #[test]
    fn arithmetic_matches_hand_expansion() {
        // (s + 1)(s + 2) = s^2 + 3 s + 2
        let p = &Poly::new(vec![1.0, 1.0]) * &Poly::new(vec![2.0, 1.0]);
        assert_eq!(p.coeffs(), &[2.0, 3.0, 1.0]);
        // (s + 1)^4 = s^4 + 4 s^3 + 6 s^2 + 4 s + 1 (binomial coefficients)
        assert_eq!(
            Poly::new(vec![1.0, 1.0]).powi(4).coeffs(),
            &[1.0, 4.0, 6.0, 4.0, 1.0]
        );
        let a = Poly::new(vec![1.0, 2.0, 3.0]);
        let b = Poly::new(vec![0.0, 0.0, -3.0]);
        assert_eq!((&a + &b).coeffs(), &[1.0, 2.0]);
        assert_eq!((&a - &a).coeffs(), &[] as &[f64]);
        assert_eq!(a.scale(2.0).coeffs(), &[2.0, 4.0, 6.0]);
        assert_eq!(Poly::from_descending(&[3.0, 2.0, 1.0]), a);
        assert_eq!(a.derivative().coeffs(), &[2.0, 6.0]);
    }

    #[test]
    fn evaluation_at_complex_point() {
        // s^2 + 1 vanishes at s = j; s^2 at s = 1 + j is 2j.
        let p = Poly::new(vec![1.0, 0.0, 1.0]);
        assert!(p.eval(Complex::new(0.0, 1.0)).norm() < 1e-15);
        let q = Poly::new(vec![0.0, 0.0, 1.0]);
        let v = q.eval(Complex::new(1.0, 1.0));
        assert!((v - Complex::new(0.0, 2.0)).norm() < 1e-15);
    }

    #[test]
    fn roots_of_known_polynomials() {
        // (s+1)(s+2)(s+3)
        let r = sorted_by_re_im(Poly::from_real_roots(&[-1.0, -2.0, -3.0]).roots());
        for (z, e) in r.iter().zip([-3.0, -2.0, -1.0]) {
            assert!((z - Complex::new(e, 0.0)).norm() < 1e-10, "{z}");
        }
        // s^2 + 2 s + 5 = (s + 1 - 2j)(s + 1 + 2j)
        let r = sorted_by_re_im(Poly::new(vec![5.0, 2.0, 1.0]).roots());
        assert!((r[0] - Complex::new(-1.0, -2.0)).norm() < 1e-12);
        assert!((r[1] - Complex::new(-1.0, 2.0)).norm() < 1e-12);
        // s^2 (s - 4): exact zero roots are split off
        let r = sorted_by_re_im(Poly::new(vec![0.0, 0.0, -4.0, 1.0]).roots());
        assert_eq!(r[0], Complex::new(0.0, 0.0));
        assert_eq!(r[1], Complex::new(0.0, 0.0));
        assert!((r[2] - Complex::new(4.0, 0.0)).norm() < 1e-12);
        // s^4 + 1: roots exp(j pi (2k+1)/4)
        let r = Poly::new(vec![1.0, 0.0, 0.0, 0.0, 1.0]).roots();
        assert_eq!(r.len(), 4);
        for z in r {
            assert!((z.norm() - 1.0).abs() < 1e-12);
            assert!((z.re.abs() - 0.5f64.sqrt()).abs() < 1e-12);
        }
        // Widely scaled coefficients: (s + 1e3)(s + 1e-2) roots
        let r = sorted_by_re_im(Poly::from_real_roots(&[-1e3, -1e-2]).roots());
        assert!((r[0].re + 1e3).abs() < 1e-9 && (r[1].re + 1e-2).abs() < 1e-14);
    }

    #[test]
    fn aberth_fallback_finds_roots_of_unity() {
        // x^5 - 1: roots exp(2 pi j k / 5).
        let r = aberth(&Poly::new(vec![-1.0, 0.0, 0.0, 0.0, 0.0, 1.0]));
        for k in 0..5 {
            let e = Complex::from_polar(1.0, 2.0 * std::f64::consts::PI * k as f64 / 5.0);
            assert!(r.iter().any(|z| (z - e).norm() < 1e-12), "missing {e}");
        }
    }

    #[test]
    fn cubic_three_real_roots() {
        // 2 (x - 1)(x + 2)(x - 3.5) = 2x^3 - 5x^2 - 11x + 14
        let r = real_cubic_roots(2.0, -5.0, -11.0, 14.0);
        assert_eq!(r.len(), 3);
        for (a, e) in r.iter().zip([-2.0, 1.0, 3.5]) {
            assert!((a - e).abs() < 1e-12, "{a} vs {e}");
        }
        // Widely separated roots 1e-3, 1, 1e3 (no catastrophic loss)
        let p = Poly::from_real_roots(&[1e-3, 1.0, 1e3]);
        let c = p.coeffs();
        let r = real_cubic_roots(c[3], c[2], c[1], c[0]);
        assert_eq!(r.len(), 3);
        assert!((r[0] - 1e-3).abs() < 1e-13);
        assert!((r[1] - 1.0).abs() < 1e-12);
        assert!((r[2] - 1e3).abs() < 1e-9);
        // Triple root (x - 2)^3
        let r = real_cubic_roots(1.0, -6.0, 12.0, -8.0);
        assert!(r.iter().all(|x| (x - 2.0).abs() < 1e-5));
    }

    #[test]
    fn cubic_one_real_root() {
        // (x - 2)(x^2 + x + 1) = x^3 - x^2 - x - 2
        let r = real_cubic_roots(1.0, -1.0, -1.0, -2.0);
        assert_eq!(r.len(), 1);
        assert!((r[0] - 2.0).abs() < 1e-14);
        // x^3 + x + 1: the real root is -0.6823278038280193 (Cardano by hand)
        let r = real_cubic_roots(1.0, 0.0, 1.0, 1.0);
        assert_eq!(r.len(), 1);
        assert!((r[0] + 0.682_327_803_828_019_3).abs() < 1e-14);
        // -x^3 + 8: root 2 with a negative leading coefficient
        let r = real_cubic_roots(-1.0, 0.0, 0.0, 8.0);
        assert_eq!(r.len(), 1);
        assert!((r[0] - 2.0).abs() < 1e-14);
        // Degenerate: a3 = 0 falls back to the quadratic x^2 - 1
        assert_eq!(real_cubic_roots(0.0, 1.0, 0.0, -1.0), vec![-1.0, 1.0]);
    }
}
