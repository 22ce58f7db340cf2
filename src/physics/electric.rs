//! DC motor driving an inertial load through a harmonic drive (HyQ HAA).
//!
//! Seed 000 (Boaventura et al., "On the role of load motion compensation in
//! high-performance force control") eqs. H(6), H(17), and
//! docs/model-reference.md, section ElectricActuator. Symbols follow the paper:
//!
//! * motor, H(17):        J_m w_m' + B_m w_m + T_l / N = K_i I
//! * load, H(17):         J_l w_l' + B_l w_l - T_l = T_ext
//! * current, H(17):      I = (V - K_w w_m) / R,  V clamped to [-V_max, V_max]
//! * torque, H(17):       T_l = K_te (theta_m / N - theta_l)
//!   integrated as H(6):  T_l' = K_te (w_m / N - w_l)
//!
//! The electrical (inductive) dynamics are neglected, as in the paper.
//! The effects beyond the paper (inductance, current loop and limits,
//! catalogue stiffness, hysteresis, friction, mesh efficiency, heating) are
//! [`super::drive`]'s; with all of them off these equations apply as they are.

use serde::{Deserialize, Serialize};

use super::drive::{self, DriveState, Effects};

/// Parameters, SI units; names as in docs/model-reference.md. Each one's
/// range (inertias, gear ratio, ... > 0; dampings and back-emf >= 0) is
/// declared with its FMU variable (`models::plant_parameters`), where the
/// runtime enforces it on every set; there is no rule between them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    pub gear_ratio: f64,
    pub transmission_stiffness: f64,
    pub motor_inertia: f64,
    pub motor_damping: f64,
    pub torque_constant: f64,
    pub back_emf_constant: f64,
    pub resistance: f64,
    pub voltage_limit: f64,
    pub load_inertia: f64,
    pub load_damping: f64,
}

/// Inputs held over a communication step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Motor voltage V, clamped to [-voltage_limit, voltage_limit].
    pub voltage: f64,
    /// External torque on the load, positive in the positive direction.
    pub external_torque: f64,
}

/// State vector: transmission torque, motor velocity, load angle and velocity.
///
/// The torque T_l stands in for the motor angle theta_m (theta_m = N
/// (theta_l + T_l / K_te)). Why: T_l is the small difference of two angles
/// that grow without bound while the motor runs, so integrating both angles
/// would let the integrator's relative error on theta_m, rtol |theta_m|,
/// show up in the torque, the quantity a torque controller regulates.
pub type State = [f64; 4];
pub const TORQUE: usize = 0;
pub const MOTOR_VELOCITY: usize = 1;
pub const ANGLE: usize = 2;
pub const VELOCITY: usize = 3;

impl Parameters {
    /// Both inertias at rest, transmission relaxed, load angle zero.
    pub fn initial_state(&self) -> State {
        [0.0; 4]
    }

    /// Voltage reaching the motor: the command clamped to the supply.
    pub fn clamped_voltage(&self, u: &Inputs) -> f64 {
        u.voltage.clamp(-self.voltage_limit, self.voltage_limit)
    }

    /// Motor current I = (V - K_w w_m) / R, H(17).
    pub fn current(&self, u: &Inputs, s: &State) -> f64 {
        (self.clamped_voltage(u) - self.back_emf_constant * s[MOTOR_VELOCITY]) / self.resistance
    }

    /// Motor angle theta_m = N (theta_l + T_l / K_te), from H(17)'s torque equation.
    pub fn motor_angle(&self, s: &State) -> f64 {
        self.gear_ratio * (s[ANGLE] + s[TORQUE] / self.transmission_stiffness)
    }

    /// Torque at the load with the load blocked and the motor stalled
    /// (w_m = 0) at full voltage: N K_i V_max / R.
    pub fn stall_torque(&self) -> f64 {
        self.gear_ratio * self.torque_constant * self.voltage_limit / self.resistance
    }

    /// Undamped natural frequency of the two-inertia transmission mode
    /// [rad/s]: sqrt(K_te (J_m N^2 + J_l) / (J_m N^2 J_l)).
    pub fn resonance_frequency(&self) -> f64 {
        let reflected = self.motor_inertia * self.gear_ratio.powi(2);
        (self.transmission_stiffness * (reflected + self.load_inertia)
            / (reflected * self.load_inertia))
            .sqrt()
    }

    /// Right-hand side of the state equations.
    pub fn derivatives(&self, u: &Inputs, s: &State) -> State {
        let [t_l, w_m, _, w_l] = *s;
        let n = self.gear_ratio;
        let i = self.current(u, s);
        let dt_l = self.transmission_stiffness * (w_m / n - w_l);
        let dw_m =
            (self.torque_constant * i - self.motor_damping * w_m - t_l / n) / self.motor_inertia;
        let dw_l = (t_l - self.load_damping * w_l + u.external_torque) / self.load_inertia;
        [dt_l, dw_m, w_l, dw_l]
    }
}

/// ElectricActuator's state with effects ([`super::drive`]): the drive's
/// five states, then the load angle and velocity.
pub type LoadedState = [f64; 7];
pub const LOAD_ANGLE: usize = 5;
pub const LOAD_VELOCITY: usize = 6;

/// The drive's part of a [`LoadedState`].
pub fn drive_part(x: &LoadedState) -> DriveState {
    [x[0], x[1], x[2], x[3], x[4]]
}

impl Parameters {
    /// Right-hand side with the effects: the drive of [`Effects::rates`]
    /// and the load J_l w_l' = T_tr - B_l w_l + T_ext; `r` = R(T_w).
    pub fn loaded_derivatives(
        &self,
        e: &Effects,
        u: &drive::Inputs,
        external_torque: f64,
        r: f64,
        x: &LoadedState,
    ) -> LoadedState {
        let w_l = x[LOAD_VELOCITY];
        let q = e.rates(self, u, r, &drive_part(x), w_l);
        let dw_l =
            (q.transmitted_torque - self.load_damping * w_l + external_torque) / self.load_inertia;
        let [a, b, c, d, f] = q.d;
        [a, b, c, d, f, w_l, dw_l]
    }

    /// The stiff diagonal of [`Self::loaded_derivatives`] (the load's
    /// damping B_l / J_l is not stiff).
    pub fn loaded_stiff_diagonal(&self, e: &Effects, r: f64, x: &LoadedState) -> LoadedState {
        let [a, b, c, d, f] = e.stiff_diagonal(self, r, &drive_part(x), x[LOAD_VELOCITY]);
        [a, b, c, d, f, 0.0, 0.0]
    }
}
