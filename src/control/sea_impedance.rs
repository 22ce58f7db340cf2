//! Cascaded impedance and torque control of a series elastic actuator,
//! seed 002 Fig. 3:
//!
//! ```text
//! tau_des = K_q (q_des - q_j(t - T_qs)) - B_q Q_qd[s q_j](t - T_qd)      S(13)
//! e       = tau_des - tau_k(t - T_t)
//! i_m     = tau_des / beta + K_t e + B_t Q_td[s e]                       S(10,11)
//! ```
//!
//! Q_x are first-order low-pass filters 2 pi f / (s + 2 pi f) on the
//! derivatives. Delays need not be multiples of the sampling step.

use serde::{Deserialize, Serialize};

use super::discrete::{DelayLine, FilteredDerivative};
use super::sea_gains::Gains;

/// Filter corners [Hz] and feedback delays [s] of the loops.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct LoopTiming {
    pub velocity_filter_frequency: f64,
    pub torque_derivative_filter_frequency: f64,
    pub torque_feedback_delay: f64,
    pub stiffness_feedback_delay: f64,
    pub damping_feedback_delay: f64,
}

/// Controller output for one sample.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Command {
    pub motor_current: f64,
    pub torque_command: f64,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ImpedanceController {
    pub gains: Gains,
    /// beta = eta N k_tau [N.m/A], for the feedforward tau_des / beta.
    pub current_gain: f64,
    pub timing: LoopTiming,
    joint_angle: DelayLine,
    spring_torque: DelayLine,
    velocity: FilteredDerivative,
    error_rate: FilteredDerivative,
}

impl ImpedanceController {
    pub fn new(gains: Gains, current_gain: f64, timing: LoopTiming) -> Self {
        let q_delay = timing
            .stiffness_feedback_delay
            .max(timing.damping_feedback_delay);
        ImpedanceController {
            gains,
            current_gain,
            timing,
            joint_angle: DelayLine::new(q_delay),
            spring_torque: DelayLine::new(timing.torque_feedback_delay),
            velocity: FilteredDerivative::new(timing.velocity_filter_frequency),
            error_rate: FilteredDerivative::new(timing.torque_derivative_filter_frequency),
        }
    }

    /// Take the measurements at time t and return the command to hold until the next sample.
    pub fn update(&mut self, t: f64, q_des: f64, q_j: f64, tau_k: f64) -> Command {
        self.joint_angle.push(t, q_j);
        self.spring_torque.push(t, tau_k);
        let tm = self.timing;
        let g = self.gains;
        let q_stiffness = self.joint_angle.at(t - tm.stiffness_feedback_delay);
        let q_damping = self.joint_angle.at(t - tm.damping_feedback_delay);
        let velocity = self.velocity.update(t, q_damping);
        let tau_des = g.k_q * (q_des - q_stiffness) - g.b_q * velocity;
        let e = tau_des - self.spring_torque.at(t - tm.torque_feedback_delay);
        let e_rate = self.error_rate.update(t, e);
        Command {
            motor_current: tau_des / self.current_gain + g.k_t * e + g.b_t * e_rate,
            torque_command: tau_des,
        }
    }

    /// The command for these measurements, leaving the controller unchanged.
    pub fn peek(&self, t: f64, q_des: f64, q_j: f64, tau_k: f64) -> Command {
        self.clone().update(t, q_des, q_j, tau_k)
    }
}
