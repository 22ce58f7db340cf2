//! Discrete PID for a controller that runs once per communication step
//! (docs/model-reference.md, "Conventions"): at the start of step k it reads
//! the error e_k and the feedforward f_k, advances its state over the step
//! h, and returns the output it holds until the next step:
//!
//! ```text
//! I_{k+1} = I_k + K_i h e_k                                  (exact for e held over the step)
//! D_k     = (T_f D_{k-1} + K_d (e_k - e_{k-1})) / (T_f + h)  (backward Euler of K_d s / (T_f s + 1))
//! v_k     = K_p e_k + I_{k+1} + D_k + f_k
//! u_k     = clamp(v_k, u_min, u_max)
//! ```
//!
//! The output is therefore the continuous PI at the end of the step (a PI
//! on a constant error e reports K_p e + K_i e t_{k+1}) plus the filtered
//! derivative; with T_f = 0 the derivative is K_d (e_k - e_{k-1}) / h. The
//! controller starts at rest, I_0 = D_{-1} = e_{-1} = 0, so a reference
//! step at the first sample gives the derivative kick that the linear
//! model C(z) predicts.
//!
//! Error to output, without saturation and feedforward:
//!
//! ```text
//! C(z) = K_p + K_i h z / (z - 1) + K_d (z - 1) / ((T_f + h) z - T_f)
//! ```
//!
//! In a co-simulation the output computed in step k is what the plant sees
//! during step k+1: the loop carries C(z) z^-1 in series with the
//! zero-order-hold plant (see [`crate::analysis::sampled`]).
//!
//! Anti-windup by clamping (conditional integration): the integrator
//! increment K_i h e_k is cut so that it never carries the unsaturated
//! output v_k (feedforward included) beyond a limit; when v_k is already
//! beyond the limit the integrator holds. It therefore never winds up while
//! saturated, lets the output reach the limit exactly, and integrates again
//! the moment the error turns back.

use nalgebra::{Complex, DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::analysis::sampled::DiscreteSs;

/// Parallel-form gains: K_p + K_i / s + K_d s / (T_f s + 1).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PidGains {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    /// Derivative filter time constant T_f [s], >= 0.
    pub tf: f64,
}

impl PidGains {
    /// C(z) of the module doc at the complex point `z`, for step `h`.
    pub fn eval_z(&self, z: Complex<f64>, h: f64) -> Complex<f64> {
        let one = Complex::new(1.0, 0.0);
        let zm1 = z - one;
        self.eval_shifted(z, zm1, h)
    }

    /// C(z) with `zm1 = z - 1` supplied (accurate near z = 1).
    pub fn eval_shifted(&self, z: Complex<f64>, zm1: Complex<f64>, h: f64) -> Complex<f64> {
        let mut c = Complex::new(self.kp, 0.0) + integral_term(z, zm1, h) * self.ki;
        if self.kd != 0.0 {
            c += derivative_term(z, zm1, h, self.tf) * self.kd;
        }
        c
    }

    /// State-space realisation of C(z): states (I_k, D_{k-1}, e_{k-1}).
    pub fn realisation(&self, h: f64) -> DiscreteSs {
        let a = self.tf / (self.tf + h);
        let b = self.kd / (self.tf + h);
        DiscreteSs {
            a: DMatrix::from_row_slice(3, 3, &[1.0, 0.0, 0.0, 0.0, a, -b, 0.0, 0.0, 0.0]),
            b: DVector::from_vec(vec![self.ki * h, b, 1.0]),
            c: DVector::from_vec(vec![1.0, a, -b]),
            d: self.kp + self.ki * h + b,
        }
    }
}

/// C(z) is linear in the gains, K_p + K_i I(z) + K_d D(z): I(z) = h z / (z - 1).
pub fn integral_term(z: Complex<f64>, zm1: Complex<f64>, h: f64) -> Complex<f64> {
    z * h / zm1
}

/// D(z) = (z - 1) / ((T_f + h) z - T_f), the filtered backward difference.
pub fn derivative_term(z: Complex<f64>, zm1: Complex<f64>, h: f64, tf: f64) -> Complex<f64> {
    zm1 / (z * (tf + h) - tf)
}

/// The controller's discrete state and limits.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Pid {
    pub gains: PidGains,
    /// Output limits u_min < u_max.
    pub limits: (f64, f64),
    /// Integrator I_k.
    pub integral: f64,
    /// Filtered derivative D_{k-1}.
    pub derivative: f64,
    /// Previous error e_{k-1}.
    pub last_error: f64,
    /// Last output u_{k-1} (held).
    pub output: f64,
}

impl Pid {
    /// At rest, with output limits `(u_min, u_max)`.
    pub fn new(gains: PidGains, limits: (f64, f64)) -> Self {
        Pid {
            gains,
            limits,
            integral: 0.0,
            derivative: 0.0,
            last_error: 0.0,
            output: 0.0,
        }
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        *self = Pid::new(self.gains, self.limits);
    }

    /// One communication step of length `h`: error `e` and feedforward `ff`
    /// read at its start; returns the output held over the next step.
    pub fn update(&mut self, e: f64, ff: f64, h: f64) -> f64 {
        let g = self.gains;
        let d = (g.tf * self.derivative + g.kd * (e - self.last_error)) / (g.tf + h);
        let without = g.kp * e + self.integral + d + ff;
        let (lo, hi) = self.limits;
        let mut increment = g.ki * h * e;
        if increment > 0.0 && without + increment > hi {
            increment = (hi - without).clamp(0.0, increment);
        } else if increment < 0.0 && without + increment < lo {
            increment = (lo - without).clamp(increment, 0.0);
        }
        self.integral += increment;
        let v = without + increment;
        self.derivative = d;
        self.last_error = e;
        self.output = v.clamp(lo, hi);
        self.output
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FREE: (f64, f64) = (f64::NEG_INFINITY, f64::INFINITY);

    #[test]
    fn pi_on_a_constant_error_ramps_exactly() {
        // u(t_{k+1}) = K_p e + K_i e t_{k+1}, the continuous PI at the output time.
        let (kp, ki, e, h) = (2.0, 30.0, 0.5, 1e-3);
        let mut pid = Pid::new(
            PidGains {
                kp,
                ki,
                kd: 0.0,
                tf: 0.0,
            },
            FREE,
        );
        for k in 0..1000 {
            let u = pid.update(e, 0.0, h);
            let t = (k + 1) as f64 * h;
            assert!((u - (kp * e + ki * e * t)).abs() < 1e-12, "k {k}");
        }
    }

    #[test]
    fn derivative_of_a_ramp_approaches_kd_times_slope() {
        // e = r t_k: D_k = K_d r h / (T_f + h) sum (T_f/(T_f+h))^j -> K_d r,
        // exactly K_d r (1 - (T_f/(T_f+h))^(k+1)) after the start at rest.
        let (kd, tf, h, r) = (0.3, 2e-3, 1e-3, 4.0);
        let mut pid = Pid::new(
            PidGains {
                kp: 0.0,
                ki: 0.0,
                kd,
                tf,
            },
            FREE,
        );
        let a: f64 = tf / (tf + h);
        for k in 1..200 {
            let u = pid.update(r * (k as f64) * h, 0.0, h);
            let want = kd * r * (1.0 - a.powi(k));
            assert!((u - want).abs() < 1e-12, "k {k}: {u} vs {want}");
        }
        // T_f = 0: the backward difference K_d (e_k - e_{k-1}) / h.
        let mut pid = Pid::new(
            PidGains {
                kp: 0.0,
                ki: 0.0,
                kd,
                tf: 0.0,
            },
            FREE,
        );
        pid.update(1.0, 0.0, h);
        assert!((pid.update(1.5, 0.0, h) - kd * 0.5 / h).abs() < 1e-9);
    }

    #[test]
    fn saturation_stops_the_integrator_and_it_resumes_on_sign_change() {
        let g = PidGains {
            kp: 1.0,
            ki: 100.0,
            kd: 0.0,
            tf: 0.0,
        };
        let mut pid = Pid::new(g, (-1.0, 1.0));
        let h = 1e-3;
        // e = 0.3: the integral grows by 0.03 per step until K_p e + I = 1,
        // the last increment cut to land exactly on the limit.
        let mut outs = Vec::new();
        for _ in 0..50 {
            outs.push(pid.update(0.3, 0.0, h));
        }
        assert!((pid.integral - 0.7).abs() < 1e-12, "{}", pid.integral);
        assert!(outs.iter().all(|&u| u <= 1.0));
        assert!((outs[22] - 0.99).abs() < 1e-12 && (outs[23] - 1.0).abs() < 1e-12);
        let frozen = pid.integral;
        for _ in 0..100 {
            assert!((pid.update(0.3, 0.0, h) - 1.0).abs() < 1e-12);
        }
        assert!((pid.integral - frozen).abs() < 1e-12);
        // A negative error integrates again at once.
        pid.update(-0.2, 0.0, h);
        assert!((pid.integral - (frozen - 100.0 * h * 0.2)).abs() < 1e-12);
        // The feedforward counts towards saturation (added before the clamp).
        let mut pid = Pid::new(g, (-1.0, 1.0));
        assert_eq!(pid.update(0.1, 2.0, h), 1.0);
        assert_eq!(pid.integral, 0.0);
        assert!((pid.update(0.1, 0.5, h) - (0.1 + 100.0 * h * 0.1 + 0.5)).abs() < 1e-15);
    }

    #[test]
    fn runtime_realisation_and_closed_form_agree() {
        let g = PidGains {
            kp: 0.7,
            ki: 40.0,
            kd: 0.02,
            tf: 5e-4,
        };
        let h = 2e-4;
        // Runtime vs state-space realisation on an arbitrary sequence.
        let ss = g.realisation(h);
        let mut x = DVector::zeros(3);
        let mut pid = Pid::new(g, FREE);
        for k in 0..300 {
            let e = (0.37 * k as f64).sin() + 0.01 * k as f64;
            let y = ss.c.dot(&x) + ss.d * e;
            x = &ss.a * &x + &ss.b * e;
            let u = pid.update(e, 0.0, h);
            assert!((u - y).abs() < 1e-9 * (1.0 + y.abs()), "k {k}: {u} vs {y}");
        }
        // Realisation vs C(z) on and off the unit circle.
        for z in [
            Complex::from_polar(1.0, 0.01),
            Complex::from_polar(1.0, 2.5),
            Complex::new(0.3, -0.8),
        ] {
            let a = ss.eval_z(z);
            let b = g.eval_z(z, h);
            assert!((a - b).norm() < 1e-9 * b.norm(), "{z}: {a} vs {b}");
        }
    }
}
