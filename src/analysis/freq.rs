//! Frequency-response tools: log grids, Bode data with unwrapped phase,
//! gain/phase crossovers, stability margins and closed-loop bandwidth.
//!
//! Crossovers are bracketed by a sign change between neighbouring grid points
//! and refined by Brent's method in log-frequency, so the result does not depend on
//! the grid density once the grid resolves each crossing (a crossing pair
//! that falls between two grid points is missed: use a denser grid).

use crate::analysis::tf::FreqResponse;
use nalgebra::Complex;
use std::f64::consts::PI;

/// `n` logarithmically spaced frequencies from `w_min` to `w_max` (inclusive).
pub fn log_space(w_min: f64, w_max: f64, n: usize) -> Vec<f64> {
    assert!(w_min > 0.0 && w_max > w_min && n >= 2, "bad log grid");
    let (a, b) = (w_min.ln(), w_max.ln());
    (0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// One point of a Bode plot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodePoint {
    /// Angular frequency [rad/s].
    pub w: f64,
    /// Magnitude |G(jw)| (linear).
    pub mag: f64,
    /// Phase [rad], unwrapped along the grid starting from the principal value.
    pub phase: f64,
}

impl BodePoint {
    /// Magnitude in dB.
    pub fn mag_db(&self) -> f64 {
        20.0 * self.mag.log10()
    }

    /// Unwrapped phase in degrees.
    pub fn phase_deg(&self) -> f64 {
        self.phase.to_degrees()
    }
}

/// Wraps an angle into (-pi, pi].
pub fn wrap_pi(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(2.0 * PI) - PI;
    if y == -PI {
        PI
    } else {
        y
    }
}

/// Unwraps a phase sequence [rad] so consecutive values differ by less than pi.
pub fn unwrap_phase(phase: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(phase.len());
    for (i, &p) in phase.iter().enumerate() {
        if i == 0 {
            out.push(p);
        } else {
            let prev: f64 = out[i - 1];
            out.push(prev + wrap_pi(p - prev));
        }
    }
    out
}

/// Bode data of `sys` on the grid `w` (rad/s), phase unwrapped.
pub fn bode(sys: &impl FreqResponse, w: &[f64]) -> Vec<BodePoint> {
    let vals: Vec<_> = w.iter().map(|&wi| sys.eval_jw(wi)).collect();
    let ph = unwrap_phase(&vals.iter().map(|v| v.arg()).collect::<Vec<_>>());
    w.iter()
        .zip(vals.iter().zip(ph))
        .map(|(&w, (v, phase))| BodePoint {
            w,
            mag: v.norm(),
            phase,
        })
        .collect()
}

/// Root of `f` between `a` and `b` (`f(a)`, `f(b)` of opposite signs, or
/// one of them zero), found in log-frequency to 1e-13 relative by Brent's
/// method: inverse quadratic or secant steps, bisection whenever they do
/// not shrink the bracket fast enough. A smooth crossover takes 6-10
/// evaluations where bisection takes 45; the bracket is kept, so a root
/// is never lost. (The `roots` crate's Brent re-evaluates an end point on
/// every iteration, which doubles the cost this is here to save.)
pub fn refine_log(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    refine_log_from(&f, (a, f(a)), (b, f(b)))
}

/// [`refine_log`] with the values at the ends already known.
fn refine_log_from(f: impl Fn(f64) -> f64, (a, fa): (f64, f64), (b, fb): (f64, f64)) -> f64 {
    let g = |u: f64| f(u.exp());
    let (mut a, mut b) = (a.ln(), b.ln());
    let (mut fa, mut fb) = (fa, fb);
    if fa == 0.0 {
        return a.exp();
    }
    let (mut c, mut fc) = (b, fb);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            (c, fc) = (a, fa);
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            (a, fa) = (b, fb);
            (b, fb) = (c, fc);
            (c, fc) = (a, fa);
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5e-13;
        let half = 0.5 * (c - b);
        if half.abs() <= tol || fb == 0.0 {
            break;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Interpolate: secant with two points, inverse quadratic with three.
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * half * s, 1.0 - s)
            } else {
                let (qa, r) = (fa / fc, fb / fc);
                (
                    s * (2.0 * half * qa * (qa - r) - (b - a) * (r - 1.0)),
                    (qa - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * half * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = half;
                e = d;
            }
        } else {
            d = half;
            e = d;
        }
        (a, fa) = (b, fb);
        b += if d.abs() > tol { d } else { tol.copysign(half) };
        fb = g(b);
    }
    b.exp()
}

/// Frequencies where |sys(jw)| crosses 1, ascending.
pub fn gain_crossovers(sys: &impl FreqResponse, w: &[f64]) -> Vec<f64> {
    let vals: Vec<_> = w.iter().map(|&x| sys.eval_jw(x)).collect();
    gain_crossovers_on(w, &vals, |x| sys.eval_jw(x))
}

/// Gain crossovers from the values `vals` of the response on the grid `w`;
/// `at` evaluates it between grid points (only there, to refine).
pub fn gain_crossovers_on(
    w: &[f64],
    vals: &[Complex<f64>],
    at: impl Fn(f64) -> Complex<f64>,
) -> Vec<f64> {
    let f = |x: f64| at(x).norm_sqr().ln();
    let mut out = Vec::new();
    for i in 0..w.len().saturating_sub(1) {
        let (a, b) = (vals[i].norm_sqr(), vals[i + 1].norm_sqr());
        if (a > 1.0) != (b > 1.0) {
            out.push(refine_log_from(f, (w[i], a.ln()), (w[i + 1], b.ln())));
        }
    }
    out
}

/// Frequencies where the phase crosses an odd multiple of -180 deg, ascending.
pub fn phase_crossovers(sys: &impl FreqResponse, w: &[f64]) -> Vec<f64> {
    let vals: Vec<_> = w.iter().map(|&x| sys.eval_jw(x)).collect();
    phase_crossovers_on(w, &vals, |x| sys.eval_jw(x))
}

/// Phase crossovers from grid values, as [`gain_crossovers_on`]. The
/// response crosses the negative real axis between two grid points when
/// the chord joining them does: the imaginary part changes sign (a value
/// exactly on the axis counts with the upper half plane) where the real part
/// of the chord is negative. That is the unwrapped phase passing an odd
/// multiple of 180 deg, tested without an arctangent per grid point; the
/// crossing is refined on arg(-L), which is zero there and continuous nearby.
pub fn phase_crossovers_on(
    w: &[f64],
    vals: &[Complex<f64>],
    at: impl Fn(f64) -> Complex<f64>,
) -> Vec<f64> {
    let f = |x: f64| (-at(x)).arg();
    let mut out = Vec::new();
    for i in 0..w.len().saturating_sub(1) {
        let (a, b) = (vals[i], vals[i + 1]);
        if (a.im >= 0.0) == (b.im >= 0.0) {
            continue;
        }
        let t = a.im / (a.im - b.im);
        if a.re + t * (b.re - a.re) < 0.0 {
            out.push(refine_log_from(
                f,
                (w[i], (-a).arg()),
                (w[i + 1], (-b).arg()),
            ));
        }
    }
    out
}

/// Stability margins of an open loop `L` (negative feedback assumed).
#[derive(Clone, Debug, PartialEq)]
pub struct Margins {
    /// Smallest phase margin over all gain crossovers [deg]; +inf without crossover.
    pub phase_margin_deg: f64,
    /// Gain crossover that gives `phase_margin_deg` [rad/s].
    pub gain_crossover: Option<f64>,
    /// Gain margin as a ratio 1/|L| at the phase crossover closest to |L| = 1; +inf if none.
    pub gain_margin: f64,
    /// Phase crossover that gives `gain_margin` [rad/s].
    pub phase_crossover: Option<f64>,
    /// All gain crossovers found [rad/s].
    pub gain_crossovers: Vec<f64>,
    /// All phase crossovers found [rad/s].
    pub phase_crossovers: Vec<f64>,
}

impl Margins {
    /// Gain margin in dB.
    pub fn gain_margin_db(&self) -> f64 {
        20.0 * self.gain_margin.log10()
    }
}

/// Phase margin at one gain crossover: angle from -1 to L(j wc), in (-180, 180] deg.
///
/// Taken modulo 360 so it equals 180 + the unwrapped phase for ordinary loops
/// and stays meaningful when a delay has turned the phase through many turns.
pub fn phase_margin_at(sys: &impl FreqResponse, wc: f64) -> f64 {
    wrap_pi(sys.eval_jw(wc).arg() + PI).to_degrees()
}

/// Phase and gain margins of the open loop `sys` searched on the grid `w`.
pub fn margins(sys: &impl FreqResponse, w: &[f64]) -> Margins {
    let vals: Vec<_> = w.iter().map(|&x| sys.eval_jw(x)).collect();
    let gc = gain_crossovers_on(w, &vals, |x| sys.eval_jw(x));
    let pc = phase_crossovers_on(w, &vals, |x| sys.eval_jw(x));
    let mut m = Margins {
        phase_margin_deg: f64::INFINITY,
        gain_crossover: None,
        gain_margin: f64::INFINITY,
        phase_crossover: None,
        gain_crossovers: gc.clone(),
        phase_crossovers: pc.clone(),
    };
    for &wc in &gc {
        let pm = phase_margin_at(sys, wc);
        if pm < m.phase_margin_deg {
            m.phase_margin_deg = pm;
            m.gain_crossover = Some(wc);
        }
    }
    for &wp in &pc {
        let gm = 1.0 / sys.eval_jw(wp).norm();
        if gm.ln().abs() < m.gain_margin.ln().abs() {
            m.gain_margin = gm;
            m.phase_crossover = Some(wp);
        }
    }
    m
}

/// First frequency on the grid where |T(jw)| falls below |T(0)|/sqrt(2) (-3 dB), refined.
///
/// The reference is `T(0)` when finite and non-zero, else `|T(j w[0])|`.
pub fn bandwidth(closed_loop: &impl FreqResponse, w: &[f64]) -> Option<f64> {
    let t0 = closed_loop.eval(nalgebra::Complex::new(0.0, 0.0)).norm();
    let reference = if t0.is_finite() && t0 > 0.0 {
        t0
    } else {
        closed_loop.eval_jw(*w.first()?).norm()
    };
    let level = reference / 2f64.sqrt();
    let f = |x: f64| closed_loop.eval_jw(x).norm() - level;
    for i in 0..w.len().saturating_sub(1) {
        if f(w[i]) >= 0.0 && f(w[i + 1]) < 0.0 {
            return Some(refine_log(f, w[i], w[i + 1]));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::poly::Poly;
    use crate::analysis::tf::Tf;
    use nalgebra::Complex;

    /// K / (s (s+1) (s+2))
    fn third_order(k: f64) -> Tf {
        Tf::new(Poly::constant(k), Poly::from_real_roots(&[0.0, -1.0, -2.0]))
    }

    #[test]
    fn log_space_endpoints_and_ratio() {
        let w = log_space(0.1, 1000.0, 5);
        let expected = [0.1, 1.0, 10.0, 100.0, 1000.0];
        for (a, e) in w.iter().zip(expected) {
            assert!((a / e - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn unwrap_removes_jumps() {
        let u = unwrap_phase(&[3.0, -3.0, 3.1]);
        assert!((u[1] - (2.0 * PI - 3.0)).abs() < 1e-15);
        assert!((u[2] - 3.1).abs() < 1e-15);
        assert_eq!(wrap_pi(-PI), PI);
        assert!((wrap_pi(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
    }

    #[test]
    fn third_order_gain_margin_is_6_over_k() {
        // Phase -180 deg where atan(w) + atan(w/2) = 90 deg, i.e. w^2 = 2;
        // there |L| = K / (sqrt2 * sqrt3 * sqrt6) = K / 6.
        let w = log_space(1e-2, 1e2, 400);
        for &k in &[1.0, 2.0, 4.0] {
            let m = margins(&third_order(k), &w);
            assert!((m.phase_crossover.unwrap() - 2f64.sqrt()).abs() < 1e-10);
            assert!((m.gain_margin - 6.0 / k).abs() < 1e-9);
            assert!((m.gain_margin_db() - 20.0 * (6.0 / k).log10()).abs() < 1e-8);
        }
    }

    #[test]
    fn third_order_phase_margin_closed_form() {
        // K = 2: crossover solves w^2 (w^2+1)(w^2+4) = 4. With x = w^2:
        // x^3 + 5x^2 + 4x - 4 = 0; PM = 90 - atan(w) - atan(w/2).
        let roots = crate::analysis::poly::real_cubic_roots(1.0, 5.0, 4.0, -4.0);
        let x = *roots.iter().find(|r| **r > 0.0).unwrap();
        let wc = x.sqrt();
        let pm = 90.0 - wc.atan().to_degrees() - (wc / 2.0).atan().to_degrees();
        let m = margins(&third_order(2.0), &log_space(1e-2, 1e2, 300));
        assert!((m.gain_crossover.unwrap() - wc).abs() < 1e-10);
        assert!((m.phase_margin_deg - pm).abs() < 1e-8);
    }

    #[test]
    fn integrator_with_delay_margins() {
        // L = K e^{-Ts}/s: |L| = 1 at w = K, PM = 90 - K T (deg from rad);
        // phase -180 at w = pi/(2T), GM = pi / (2 K T).
        let (k, t) = (10.0, 0.02);
        let l = Tf::integrator().scale(k).with_delay(t);
        let m = margins(&l, &log_space(1e-1, 1e4, 2000));
        assert!((m.gain_crossover.unwrap() - k).abs() < 1e-9);
        assert!((m.phase_margin_deg - (90.0 - (k * t).to_degrees())).abs() < 1e-8);
        assert!((m.phase_crossover.unwrap() - PI / (2.0 * t)).abs() < 1e-7);
        assert!((m.gain_margin - PI / (2.0 * k * t)).abs() < 1e-9);
        // The next crossing of the negative real axis, phase -540 deg, is at 5 pi/(2T).
        assert!((m.phase_crossovers[1] - 5.0 * PI / (2.0 * t)).abs() < 1e-6);
    }

    #[test]
    fn brent_finds_a_crossover_in_few_evaluations() {
        // |K / (jw (jw + 1))| = 1 at w^2 = (sqrt(1 + 4 K^2) - 1) / 2.
        let k: f64 = 30.0;
        let wc = ((1.0 + 4.0 * k * k).sqrt() / 2.0 - 0.5).sqrt();
        let calls = std::cell::Cell::new(0);
        let f = |w: f64| {
            calls.set(calls.get() + 1);
            (k / (w * (1.0 + w * w).sqrt())).ln()
        };
        let root = refine_log(f, 1.0, 10.0);
        assert!((root - wc).abs() <= 1e-12 * wc, "{root} vs {wc}");
        // Bisection to the same 1e-13 bracket takes 45 halvings of ln 10.
        assert!(calls.get() <= 16, "{} evaluations", calls.get());
        // A kink (a function that is not smooth) still converges inside the bracket.
        let root = refine_log(|w: f64| if w < 3.0 { -1.0 } else { w - 2.0 }, 1.0, 10.0);
        assert!((root - 3.0).abs() < 1e-11, "{root}");
    }

    #[test]
    fn first_order_bandwidth_is_its_pole() {
        // a/(s + a) has its -3 dB point exactly at w = a.
        let t = Tf::new(Poly::constant(5.0), Poly::new(vec![5.0, 1.0]));
        let bw = bandwidth(&t, &log_space(1e-2, 1e3, 100)).unwrap();
        assert!((bw - 5.0).abs() < 1e-10);
        // 2nd order w0^2/(s^2 + 2 z w0 s + w0^2), z = 1/sqrt2: bandwidth = w0.
        let w0 = 3.0;
        let t2 = Tf::new(
            Poly::constant(w0 * w0),
            Poly::new(vec![w0 * w0, 2f64.sqrt() * w0, 1.0]),
        );
        let bw = bandwidth(&t2, &log_space(1e-2, 1e3, 100)).unwrap();
        assert!((bw - w0).abs() < 1e-9);
    }

    #[test]
    fn no_crossover_gives_infinite_margins() {
        let l = Tf::new(Poly::constant(0.5), Poly::new(vec![1.0, 1.0]));
        let m = margins(&l, &log_space(1e-2, 1e2, 100));
        assert!(m.phase_margin_deg.is_infinite() && m.gain_margin.is_infinite());
        // A closure works the same way as a Tf.
        let c = |s: Complex<f64>| 2.0 / (s * (s + 1.0) * (s + 2.0));
        let m = margins(&c, &log_space(1e-2, 1e2, 400));
        assert!((m.gain_margin - 3.0).abs() < 1e-9);
    }
}
