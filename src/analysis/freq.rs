//! Frequency-response tools: log grids, Bode data with unwrapped phase,
//! gain/phase crossovers, stability margins and closed-loop bandwidth.
//!
//! Crossovers are bracketed by a sign change between neighbouring grid points
//! and refined by bisection in log-frequency, so the result does not depend on
//! the grid density once the grid resolves each crossing (a crossing pair
//! that falls between two grid points is missed: use a denser grid).

use crate::analysis::tf::FreqResponse;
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

/// Bisection on `f` over [a, b] in log-frequency; `f(a)` and `f(b)` bracket a root.
fn bisect_log(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let mut fa = f(a);
    for _ in 0..200 {
        let m = (a * b).sqrt();
        if (b - a) <= 1e-13 * m {
            return m;
        }
        let fm = f(m);
        if fm == 0.0 {
            return m;
        }
        if (fm > 0.0) == (fa > 0.0) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    (a * b).sqrt()
}

/// Frequencies where |sys(jw)| crosses 1, ascending.
pub fn gain_crossovers(sys: &impl FreqResponse, w: &[f64]) -> Vec<f64> {
    let f = |x: f64| sys.eval_jw(x).norm().ln();
    let vals: Vec<f64> = w.iter().map(|&x| f(x)).collect();
    let mut out = Vec::new();
    for i in 0..w.len().saturating_sub(1) {
        if (vals[i] > 0.0) != (vals[i + 1] > 0.0) {
            out.push(bisect_log(f, w[i], w[i + 1]));
        }
    }
    out
}

/// Frequencies where the unwrapped phase crosses an odd multiple of -180 deg, ascending.
pub fn phase_crossovers(sys: &impl FreqResponse, w: &[f64]) -> Vec<f64> {
    let pts = bode(sys, w);
    let mut out = Vec::new();
    for i in 0..pts.len().saturating_sub(1) {
        let (a, b) = (pts[i].phase, pts[i + 1].phase);
        let (lo, hi) = (a.min(b), a.max(b));
        // Odd multiples m*pi with lo < m*pi <= hi (or lo <= m*pi < hi).
        let m_lo = ((lo / PI - 1.0) / 2.0).ceil() as i64;
        let m_hi = ((hi / PI - 1.0) / 2.0).floor() as i64;
        for m in m_lo..=m_hi {
            let target = (2 * m + 1) as f64 * PI;
            if target == b {
                continue; // counted in the next interval
            }
            // Phase near w[i], unwrapped relative to the left grid point.
            let base = a;
            let g = |x: f64| base + wrap_pi(sys.eval_jw(x).arg() - base) - target;
            out.push(bisect_log(g, pts[i].w, pts[i + 1].w));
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
    let gc = gain_crossovers(sys, w);
    let pc = phase_crossovers(sys, w);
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
            return Some(bisect_log(f, w[i], w[i + 1]));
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
