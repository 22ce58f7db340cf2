//! Load motion compensation of seed 000 and the loops the PID is tuned on.
//!
//! * hydraulic, H(10): u_c = c A_e v / K_qe, with A_e and K_qe of H(14),
//!   H(15) evaluated at the measured position and pressures, the valve
//!   branch chosen by the direction of motion;
//! * electric, H(11): V_c = c (N R / K_i) (K_i K_w / R + B_m) w_l
//!   [+ (N R / K_i) J_m a_l].
//!
//! The tuning loops are the compensation as the controller runs it: computed
//! from the velocity sampled at a step and applied one step later through
//! the valve or motor (`SampledPlant::with_delayed_feedback`).

use crate::analysis::electric_linear::{self, Compensation};
use crate::analysis::hydraulic_linear::{linearise, OperatingPoint};
use crate::analysis::sampled::SampledPlant;
use crate::analysis::tf::TfError;
use crate::physics::{electric, hydraulic};

/// Measured state of the cylinder.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CylinderState {
    pub position: f64,
    pub velocity: f64,
    pub pressure_a: f64,
    pub pressure_b: f64,
}

/// Valve command of H(10) that supplies the flow A_e v the load motion takes away.
pub fn hydraulic_command(p: &hydraulic::Parameters, gain: f64, m: &CylinderState) -> f64 {
    if gain == 0.0 || m.velocity == 0.0 {
        return 0.0;
    }
    let op = OperatingPoint {
        position: m.position.clamp(0.0, p.stroke),
        pressure_a: m.pressure_a,
        pressure_b: m.pressure_b,
        spool: 0.0,
        direction: m.velocity.signum(),
    };
    let lin = linearise(p, &op);
    if lin.k_qe.abs() < f64::EPSILON {
        // No pressure drop left to drive flow: the valve is already saturated.
        return gain * m.velocity.signum();
    }
    gain * lin.compensation_command(m.velocity)
}

/// Voltage of H(11); `acceleration` is the filtered load acceleration or None.
pub fn electric_voltage(
    p: &electric::Parameters,
    gain: f64,
    velocity: f64,
    acceleration: Option<f64>,
) -> f64 {
    let (k_v, k_a) = electric_linear::compensation_gains(p);
    gain * (k_v * velocity + acceleration.map_or(0.0, |a| k_a * a))
}

/// F/u at the start point (valve opening P->A), with compensation gain `c`.
pub fn hydraulic_loop(p: &hydraulic::Parameters, c: f64, h: f64) -> Result<SampledPlant, TfError> {
    let lin = linearise(p, &OperatingPoint::at_start(p, 1.0));
    let plant = lin.force_per_command(0.0);
    if c == 0.0 {
        return SampledPlant::new(&plant, h);
    }
    SampledPlant::with_delayed_feedback(
        &plant,
        &lin.velocity_per_command(0.0),
        c * lin.a_e / lin.k_qe,
        h,
    )
}

/// T_l/V of H(7), with compensation gain `c` (velocity term of H(11)).
pub fn electric_loop(p: &electric::Parameters, c: f64, h: f64) -> Result<SampledPlant, TfError> {
    let plant = electric_linear::torque_per_voltage(p, Compensation::NONE);
    if c == 0.0 {
        return SampledPlant::new(&plant, h);
    }
    let velocity = electric_linear::load_velocity_per_voltage(p, Compensation::NONE);
    SampledPlant::with_delayed_feedback(
        &plant,
        &velocity,
        c * electric_linear::compensation_gains(p).0,
        h,
    )
}
