//! Analysis of the designed SEA loop: the series elastic actuator under
//! cascaded impedance + torque control (Zhao, Paine, Sentis, "Feedback
//! Parameter Selection for Impedance Control of Series Elastic Actuators";
//! equation numbers S(n) are the paper's): the loops of Fig. 3 with filters
//! and exact delays, their margins (Table I), the closed loop S(14) and the
//! impedance S(19)-(23).
//!
//! Plant (joint coordinates):
//!   I_m q_m'' + b_m q_m' + k (q_m - q_j) = beta i_m,
//!   I_j q_j'' + b_j q_j'  = k (q_m - q_j) = tau_k.
//! Controller (Fig. 3):
//!   tau_des = K_q (q_des - e^{-T_qs s} q_j) - B_q e^{-T_qd s} Q_qd s q_j      S(13)
//!   i_m = tau_des / beta + C e,  C = K_t + B_t Q_td s,
//!   e = tau_des - e^{-T_t s} tau_k                                        S(10,11)
//!
//! The model is the plant's [`sea::Parameters`], the gains are those of
//! [`super::sea_gains`]; the frequency-domain tools come from
//! [`crate::analysis`].

use super::sea_gains::{critically_damped_gains, GainError, Gains};
use crate::analysis::freq::{self, Margins};
use crate::analysis::poly::Poly;
use crate::analysis::tf::{delay_at, lowpass_at, Tf};
use crate::physics::sea;
use nalgebra::Complex;
use std::f64::consts::PI;

type C64 = Complex<f64>;

/// Filters and delays of the controller (SeaImpedanceController defaults:
/// 50 Hz, 100 Hz, 0.5 ms each).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopDynamics {
    /// Joint velocity filter Q_qd cut-off f_qd [Hz]; `None` = no filter.
    pub velocity_filter_hz: Option<f64>,
    /// Torque derivative filter Q_td cut-off f_td [Hz]; `None` = no filter.
    pub torque_derivative_filter_hz: Option<f64>,
    /// Torque feedback delay T_t [s].
    pub torque_delay: f64,
    /// Stiffness (joint position) feedback delay T_qs [s].
    pub stiffness_delay: f64,
    /// Damping (joint velocity) feedback delay T_qd [s].
    pub damping_delay: f64,
}

impl Default for LoopDynamics {
    fn default() -> Self {
        LoopDynamics {
            velocity_filter_hz: Some(50.0),
            torque_derivative_filter_hz: Some(100.0),
            torque_delay: 0.5e-3,
            stiffness_delay: 0.5e-3,
            damping_delay: 0.5e-3,
        }
    }
}

impl LoopDynamics {
    /// No filters and no delays: the model the gains are designed on.
    pub fn ideal() -> Self {
        LoopDynamics {
            velocity_filter_hz: None,
            torque_derivative_filter_hz: None,
            torque_delay: 0.0,
            stiffness_delay: 0.0,
            damping_delay: 0.0,
        }
    }

    /// Filters kept, delays removed.
    pub fn without_delays(self) -> Self {
        LoopDynamics {
            torque_delay: 0.0,
            stiffness_delay: 0.0,
            damping_delay: 0.0,
            ..self
        }
    }
}

/// Frequency grid used for the SEA margins [rad/s]: 0.1 to 1e5 rad/s, 1000 points/decade.
pub fn default_grid() -> Vec<f64> {
    freq::log_space(0.1, 1e5, 6001)
}

/// One SEA with its controller: model, gains and loop dynamics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeaLoop {
    /// Plant constants (the start angles are not used).
    pub model: sea::Parameters,
    /// Feedback gains.
    pub gains: Gains,
    /// Filters and delays.
    pub dynamics: LoopDynamics,
}

impl SeaLoop {
    /// Bundles model, gains and loop dynamics.
    pub fn new(model: sea::Parameters, gains: Gains, dynamics: LoopDynamics) -> Self {
        SeaLoop {
            model,
            gains,
            dynamics,
        }
    }

    /// `I_m s^2 + b_m s`.
    fn motor(&self, s: C64) -> C64 {
        s * (s * self.model.motor_inertia + self.model.motor_damping)
    }

    /// `I_j s^2 + b_j s`.
    fn joint(&self, s: C64) -> C64 {
        s * (s * self.model.joint_inertia + self.model.joint_damping)
    }

    /// P_L = q_j / tau_k = 1 / (I_j s^2 + b_j s), S(3).
    pub fn load_plant(&self, s: C64) -> C64 {
        1.0 / self.joint(s)
    }

    /// P_F = tau_k / i_m = beta r k / (I_m s^2 + b_m s + r k), r = J/(J + k), S(6,9).
    pub fn force_plant(&self, s: C64) -> C64 {
        let k = self.model.spring_stiffness;
        let j = self.joint(s);
        let rk = j * k / (j + k);
        self.model.current_gain * rk / (self.motor(s) + rk)
    }

    /// Torque compensator C = K_t + B_t Q_td s.
    pub fn torque_compensator(&self, s: C64) -> C64 {
        let q = lowpass_at(self.dynamics.torque_derivative_filter_hz, s);
        self.gains.k_t + self.gains.b_t * q * s
    }

    /// P_C = tau_k / tau_des = P_F (1/beta + C) / (1 + P_F C e^{-T_t s}), S(10).
    pub fn torque_loop(&self, s: C64) -> C64 {
        let pf = self.force_plant(s);
        let c = self.torque_compensator(s);
        let d = delay_at(self.dynamics.torque_delay, s);
        pf * (1.0 / self.model.current_gain + c) / (1.0 + pf * c * d)
    }

    /// Impedance feedback H = e^{-T_qd s} B_q Q_qd s + e^{-T_qs s} K_q (maps q_j to -tau_des).
    pub fn impedance_feedback(&self, s: C64) -> C64 {
        let dy = &self.dynamics;
        let q = lowpass_at(dy.velocity_filter_hz, s);
        delay_at(dy.damping_delay, s) * self.gains.b_q * q * s
            + delay_at(dy.stiffness_delay, s) * self.gains.k_q
    }

    /// Outer-loop return ratio broken at tau_des, inner loop closed: L = P_C P_L H.
    ///
    /// This is the loop whose phase margin reproduces Table I (to <= 0.1 deg)
    /// with no special convention: PM = 180 deg + arg L(j w_c) at its single
    /// gain crossover, delays exact, Q = 2 pi f/(s + 2 pi f) on the velocity
    /// and on the torque-error derivative, feed-forward 1/beta unfiltered.
    /// Breaking the single outer loop anywhere else (e.g. at the q_j
    /// measurement) gives the same L; breaking the inner torque loop does not.
    pub fn outer_loop(&self, s: C64) -> C64 {
        self.torque_loop(s) * self.load_plant(s) * self.impedance_feedback(s)
    }

    /// Closed loop q_j / q_des = K_q P_C P_L / (1 + L), S(14).
    pub fn closed_loop(&self, s: C64) -> C64 {
        self.gains.k_q * self.torque_loop(s) * self.load_plant(s) / (1.0 + self.outer_loop(s))
    }

    /// Margins of the outer loop `outer_loop` on [`default_grid`].
    pub fn margins(&self) -> Margins {
        freq::margins(&|s| self.outer_loop(s), &default_grid())
    }

    /// Phase margin of the outer loop [deg].
    pub fn phase_margin_deg(&self) -> f64 {
        self.margins().phase_margin_deg
    }

    /// Impedance Z = tau_j / (-s q_j) with q_des = 0 and the joint motion imposed, S(19).
    ///
    /// Derived from Fig. 3: with q_j imposed, q_m = q_j + tau_k / k and the
    /// motor equation M q_m + tau_k = beta i_m, M = I_m s^2 + b_m s, give
    ///   tau_k (M/k + 1 + beta C e^{-T_t s}) = -(M + (1 + beta C) H) q_j,
    /// so Z = k (M + (1 + beta C) H) / (s (M + k + k beta C e^{-T_t s})).
    /// tau_j = tau_k is the spring torque acting on the joint; I_j, b_j are
    /// left out (they belong to the environment, as in the paper).
    pub fn impedance(&self, s: C64) -> C64 {
        let k = self.model.spring_stiffness;
        let beta = self.model.current_gain;
        let m = self.motor(s);
        let c = self.torque_compensator(s);
        let h = self.impedance_feedback(s);
        let d = delay_at(self.dynamics.torque_delay, s);
        k * (m + (1.0 + beta * c) * h) / (s * (m + k + k * beta * c * d))
    }

    /// Impedance seen through a load inertia at the joint: Z + I_load s.
    pub fn impedance_with_load(&self, s: C64, load_inertia: f64) -> C64 {
        self.impedance(s) + load_inertia * s
    }

    /// Rational q_j/q_des of S(14) with filters but all delays set to zero.
    ///
    /// Built by polynomial algebra from the block diagram: writing
    /// C = C_n/C_d and H = H_n/H_d, q_j/q_des =
    ///   k K_q (C_d + beta C_n) H_d /
    ///   ([M (k + J) + k J] C_d H_d + k beta J C_n H_d + k (C_d + beta C_n) H_n),
    /// J = I_j s^2 + b_j s. No common factor is left to cancel.
    pub fn closed_loop_without_delays(&self) -> Tf {
        let md = &self.model;
        let g = &self.gains;
        let beta = md.current_gain;
        let k = Poly::constant(md.spring_stiffness);
        let m = Poly::new(vec![0.0, md.motor_damping, md.motor_inertia]);
        let j = Poly::new(vec![0.0, md.joint_damping, md.joint_inertia]);
        // Derivative path B x Q s = B w s / (s + w) or B s without filter.
        let filtered_derivative = |gain: f64, f_hz: Option<f64>| match f_hz {
            Some(f) => {
                let w = 2.0 * PI * f;
                (Poly::new(vec![0.0, gain * w]), Poly::new(vec![w, 1.0]))
            }
            None => (Poly::new(vec![0.0, gain]), Poly::constant(1.0)),
        };
        let (dc_n, c_d) = filtered_derivative(g.b_t, self.dynamics.torque_derivative_filter_hz);
        let c_n = &(&c_d * &Poly::constant(g.k_t)) + &dc_n;
        let (dh_n, h_d) = filtered_derivative(g.b_q, self.dynamics.velocity_filter_hz);
        let h_n = &(&h_d * &Poly::constant(g.k_q)) + &dh_n;
        let cb = &c_d + &c_n.scale(beta);
        let plant = &(&m * &(&k + &j)) + &(&k * &j);
        let den = &(&(&plant * &c_d) * &h_d)
            + &(&(&(&j * &c_n) * &h_d).scale(beta * md.spring_stiffness)
                + &(&cb * &h_n).scale(md.spring_stiffness));
        let num = (&cb * &h_d).scale(md.spring_stiffness * g.k_q);
        Tf::new(num, den)
    }
}

/// One row of Table I: f_n, the critically damped gains and the outer-loop phase margin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table1Row {
    /// Natural frequency f_n [Hz].
    pub f_n: f64,
    /// Critically damped gains at f_n.
    pub gains: Gains,
    /// Outer-loop phase margin with the default filters and delays [deg].
    pub phase_margin_deg: f64,
}

/// Table I for the default model (the UT-SEA) and loop dynamics at the
/// given natural frequencies.
pub fn table1(fns: &[f64]) -> Result<Vec<Table1Row>, GainError> {
    let model = sea::Parameters::UT_SEA;
    fns.iter()
        .map(|&f_n| {
            let gains = critically_damped_gains(&model, f_n)?;
            let sea = SeaLoop::new(model, gains, LoopDynamics::default());
            Ok(Table1Row {
                f_n,
                gains,
                phase_margin_deg: sea.phase_margin_deg(),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::step::step_response;
    use crate::analysis::tf::FreqResponse;
    use crate::control::sea_gains::PAPER_TABLE1;

    const TABLE1_FN: [f64; 5] = [12.0, 14.0, 16.0, 18.0, 20.0];

    fn j(w: f64) -> C64 {
        Complex::new(0.0, w)
    }

    #[test]
    fn e5_phase_margins_match_table1() {
        let rows = table1(&TABLE1_FN).unwrap();
        for (row, p) in rows.iter().zip(&PAPER_TABLE1) {
            assert_eq!(row.f_n, p.f_n);
            let pm = p.phase_margin_deg.unwrap();
            assert!(
                (row.phase_margin_deg - pm).abs() <= 0.5,
                "{} Hz: PM {} vs printed {pm}",
                row.f_n,
                row.phase_margin_deg
            );
        }
    }

    #[test]
    fn ideal_closed_loop_matches_s14_closed_form() {
        // S(14) without filters/delays: K_q (1 + beta K_t + beta B_t s) / (A (s + w)^4).
        let model = sea::Parameters::UT_SEA;
        let f = 16.0;
        let g = critically_damped_gains(&model, f).unwrap();
        let sea = SeaLoop::new(model, g, LoopDynamics::ideal());
        let a = model.motor_inertia * model.joint_inertia / model.spring_stiffness;
        let be = model.current_gain;
        let w = 2.0 * PI * f;
        for x in [0.1, 10.0, 100.0, 1e3, 1e4] {
            let s = j(x);
            let e = g.k_q * (1.0 + be * g.k_t + be * g.b_t * s) / (a * (s + w).powi(4));
            let v = sea.closed_loop(s);
            assert!((v - e).norm() <= 1e-9 * e.norm(), "w={x}");
        }
        // And the rational version agrees with the pointwise block diagram
        // when filters are present (delays removed).
        let sea_f = SeaLoop::new(model, g, LoopDynamics::default().without_delays());
        let tf = sea_f.closed_loop_without_delays();
        assert_eq!(tf.den.degree(), 6);
        for x in [0.1, 30.0, 300.0, 3e3] {
            let (a, b) = (tf.eval_jw(x), sea_f.closed_loop(j(x)));
            assert!((a - b).norm() <= 1e-9 * b.norm(), "w={x}");
        }
        assert!((tf.dc_gain() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn ideal_step_with_torque_derivative_zero() {
        // Step of S(14) ideal = step of w^4/(s+w)^4 plus (beta B_t K_q / A) t^3 e^{-wt} / 6.
        let model = sea::Parameters::UT_SEA;
        let f = 14.0;
        let g = critically_damped_gains(&model, f).unwrap();
        let sea = SeaLoop::new(model, g, LoopDynamics::ideal());
        let r = step_response(&sea.closed_loop_without_delays(), 0.3, 1e-4).unwrap();
        let w = 2.0 * PI * f;
        let a = model.motor_inertia * model.joint_inertia / model.spring_stiffness;
        let c1 = model.current_gain * g.b_t * g.k_q / a;
        for (t, y) in r.t.iter().zip(&r.y) {
            let x = w * t;
            let e = 1.0 - (-x).exp() * (1.0 + x + x * x / 2.0 + x * x * x / 6.0)
                + c1 * t.powi(3) * (-x).exp() / 6.0;
            assert!((y - e).abs() < 1e-8, "t={t}: {y} vs {e}");
        }
        // The zero makes the critically damped loop overshoot (Fig. 4a).
        assert!(r.overshoot(1.0) > 0.05);
    }

    #[test]
    fn e6_paper_claims() {
        let model = sea::Parameters::UT_SEA;
        let dflt = LoopDynamics::default();
        // Fig. 8: larger f_n, higher closed-loop bandwidth.
        let bw: Vec<f64> = TABLE1_FN
            .iter()
            .map(|&f| {
                let g = critically_damped_gains(&model, f).unwrap();
                let sea = SeaLoop::new(model, g, dflt);
                freq::bandwidth(&|s| sea.closed_loop(s), &default_grid()).unwrap()
            })
            .collect();
        assert!(bw.windows(2).all(|p| p[1] > p[0]), "{bw:?}");
        // Fig. 5: GS > 1 slows the rise and raises the overshoot (ideal loop);
        // GS = 0.4 has a phase margin "around 34 deg".
        let g = critically_damped_gains(&model, 14.0).unwrap();
        let step = |gs: f64| {
            let sea = SeaLoop::new(model, g.scaled(gs), LoopDynamics::ideal());
            step_response(&sea.closed_loop_without_delays(), 0.4, 1e-4).unwrap()
        };
        let (r1, r2) = (step(1.0), step(2.0));
        assert!(r2.overshoot(1.0) > r1.overshoot(1.0));
        assert!(r2.rise_time(1.0).unwrap() > r1.rise_time(1.0).unwrap());
        let pm04 = SeaLoop::new(model, g.scaled(0.4), LoopDynamics::ideal()).phase_margin_deg();
        assert!((pm04 - 34.0).abs() < 1.0, "{pm04}");
        // Fig. 4b/c: an 8 ms damping delay costs more phase margin than an
        // 8 ms stiffness delay (holds from ~13.6 Hz up; at 12 Hz it reverses).
        for f in [14.0, 16.0, 18.0, 20.0] {
            let g = critically_damped_gains(&model, f).unwrap();
            let pm = |d: LoopDynamics| SeaLoop::new(model, g, d).phase_margin_deg();
            let damping = pm(LoopDynamics {
                damping_delay: 8e-3,
                ..dflt
            });
            let stiffness = pm(LoopDynamics {
                stiffness_delay: 8e-3,
                ..dflt
            });
            assert!(damping < stiffness, "{f} Hz: {damping} vs {stiffness}");
        }
    }

    #[test]
    fn fig6_phase_margins_at_30_hz() {
        // "two cases without filtering have phase margins larger than 54 deg
        // while two cases with filtering have phase margins larger than 16 deg";
        // the four cases differ in the VELOCITY filter and the delays (the
        // 100 Hz torque-derivative filter stays in).
        let model = sea::Parameters::UT_SEA;
        let g = critically_damped_gains(&model, 30.0).unwrap();
        for vf in [None, Some(50.0)] {
            for delay in [0.0, 0.5e-3] {
                let d = LoopDynamics {
                    velocity_filter_hz: vf,
                    torque_derivative_filter_hz: Some(100.0),
                    torque_delay: delay,
                    stiffness_delay: delay,
                    damping_delay: delay,
                };
                let pm = SeaLoop::new(model, g, d).phase_margin_deg();
                let bound = if vf.is_none() { 54.0 } else { 16.0 };
                assert!(pm > bound, "vf {vf:?} delay {delay}: {pm}");
            }
        }
    }

    #[test]
    fn e7_impedance_asymptotes() {
        let model = sea::Parameters::UT_SEA;
        let g = critically_damped_gains(&model, 30.0).unwrap();
        let k = model.spring_stiffness;
        let (im, be) = (model.motor_inertia, model.current_gain);
        let rel = |a: C64, b: C64| (a - b).norm() / b.norm();
        let with = |d: LoopDynamics| SeaLoop::new(model, g, d);
        // S(20): low frequency -> virtual stiffness K_q / (j w), any case.
        for d in [LoopDynamics::ideal(), LoopDynamics::default()] {
            let w = 1e-4;
            assert!(rel(with(d).impedance(j(w)), g.k_q / j(w)) < 1e-3);
        }
        // S(21): ideal high frequency -> k (I_m + beta B_t B_q) / (I_m j w).
        let w = 1e7;
        let e = k * (im + be * g.b_t * g.b_q) / (im * j(w));
        assert!(rel(with(LoopDynamics::ideal()).impedance(j(w)), e) < 1e-3);
        // S(22): delays only -> k (I_m + beta B_t B_q e^{-T_qd s}) / (I_m s).
        let delays = LoopDynamics {
            velocity_filter_hz: None,
            torque_derivative_filter_hz: None,
            ..LoopDynamics::default()
        };
        for w in [1e7, 1.3e7] {
            let s = j(w);
            let e = k * (im + be * g.b_t * g.b_q * delay_at(delays.damping_delay, s)) / (im * s);
            assert!(rel(with(delays).impedance(s), e) < 1e-3, "w={w}");
        }
        // S(23): filters only -> k / (j w), the bare spring.
        let filt = LoopDynamics::default().without_delays();
        assert!(rel(with(filt).impedance(j(1e7)), k / j(1e7)) < 1e-3);
        // With a load inertia the impedance tends to I_j j w.
        let sea = with(LoopDynamics::default());
        let ij = model.joint_inertia;
        assert!(rel(sea.impedance_with_load(j(1e5), ij), ij * j(1e5)) < 1e-3);
    }

    #[test]
    fn impedance_zeros_are_closed_loop_poles() {
        // Free joint: I_j s^2 q_j + b_j s q_j = tau_k = -s Z q_j, so the
        // closed-loop poles solve Z(s) + I_j s + b_j = 0. Ideal: at s = -w_n.
        let model = sea::Parameters::UT_SEA;
        let (ij, bj) = (model.joint_inertia, model.joint_damping);
        let f = 18.0;
        let g = critically_damped_gains(&model, f).unwrap();
        let ideal = SeaLoop::new(model, g, LoopDynamics::ideal());
        let s = Complex::new(-2.0 * PI * f, 0.0);
        let z = ideal.impedance(s);
        assert!((z + ij * s + bj).norm() < 1e-9 * (ij * s).norm(), "{z}");
        // Filters, no delays: every pole of the 6th-order closed loop.
        let filt = SeaLoop::new(model, g, LoopDynamics::default().without_delays());
        let poles = filt.closed_loop_without_delays().poles();
        assert_eq!(poles.len(), 6);
        for p in poles {
            let residual = filt.impedance(p) + ij * p + bj;
            assert!(
                residual.norm() < 1e-6 * (ij * p).norm(),
                "pole {p}: {residual}"
            );
        }
    }
}
