//! The closed loops shipped as SSP files, one description each.
//!
//! Adding a loop is a few lines: components (FMU type, instance name,
//! parameter values) in Gauss–Seidel order, then connections output ->
//! input. Add it to [`all_systems`]; `package` checks it against the FMUs'
//! declarations and writes `dist/<Name>.ssp`.

use super::ssp::{ParameterValue::*, SystemSpec};
use actuator_fmus::models::{
    ElectricActuator, ElectricTorqueController, HydraulicActuator, HydraulicForceController,
    ReferenceSignal, SeaImpedanceController, SeaPlant,
};

/// Every system `actuator-fmus package` writes.
pub fn all_systems() -> Vec<SystemSpec> {
    vec![
        hydraulic_force_loop(),
        electric_torque_loop(),
        sea_impedance_loop(),
    ]
}

/// Seed 002 Fig. 3: the cascaded impedance controller on the SEA, with a
/// 0.1 rad joint-angle step at 0.05 s (E6: applied after t = 0, so the
/// torque-derivative kick is seen). Components are listed controller before
/// plant, the Gauss–Seidel order in which the plant sees the current
/// command.
pub fn sea_impedance_loop() -> SystemSpec {
    SystemSpec::new(
        "SeaImpedanceLoop",
        "SEA under cascaded impedance and torque control (seed 002 Fig. 3), 0.1 rad step at 0.05 s",
    )
    .experiment(0.5, 1e-4)
    .component::<ReferenceSignal>(
        "reference",
        &[
            ("shape", Enumeration("step")),
            ("amplitude", Real(0.1)),
            ("offset", Real(0.0)),
            ("start_time", Real(0.05)),
        ],
    )
    .component::<SeaImpedanceController>(
        "ctrl",
        &[
            ("gain_mode", Enumeration("critically_damped")),
            ("natural_frequency", Real(14.0)),
            ("gain_scale", Real(1.0)),
        ],
    )
    .component::<SeaPlant>("plant", &[])
    .connect("reference.signal", "ctrl.joint_angle_reference")
    .connect("ctrl.motor_current", "plant.motor_current")
    .connect("plant.joint_angle", "ctrl.joint_angle_measured")
    .connect("plant.spring_torque", "ctrl.spring_torque_measured")
}

/// A step of `amplitude` at t = 0 from a `ReferenceSignal`.
fn step_at_zero(amplitude: f64) -> [(&'static str, super::ssp::ParameterValue); 4] {
    [
        ("shape", Enumeration("step")),
        ("amplitude", Real(amplitude)),
        ("offset", Real(0.0)),
        ("start_time", Real(0.0)),
    ]
}

/// Seed 000 Fig. 5 (E2): a 100 N force step at t = 0 on the HyQ HFE
/// cylinder from rest at mid stroke, under the auto-tuned PID with nominal
/// load motion compensation H(10).
pub fn hydraulic_force_loop() -> SystemSpec {
    SystemSpec::new(
        "HydraulicForceLoop",
        "Hydraulic force control with load motion compensation (seed 000 Fig. 5), 100 N step at t = 0",
    )
    .experiment(0.3, 1e-4)
    .component::<ReferenceSignal>("reference", &step_at_zero(100.0))
    .component::<HydraulicForceController>("ctrl", &[("compensation_gain", Real(1.0))])
    .component::<HydraulicActuator>("plant", &[])
    .connect("reference.signal", "ctrl.force_reference")
    .connect("ctrl.valve_command", "plant.valve_command")
    .connect("plant.force", "ctrl.force_measured")
    .connect("plant.position", "ctrl.position_measured")
    .connect("plant.velocity", "ctrl.velocity_measured")
    .connect("plant.pressure_a", "ctrl.pressure_a_measured")
    .connect("plant.pressure_b", "ctrl.pressure_b_measured")
}

/// Seed 000 Fig. 6 (E3): a 10 N.m torque step at t = 0 on the HyQ HAA
/// harmonic drive (J_l = 1 kg.m2, B_l = 1 N.m.s/rad), under the auto-tuned
/// PID with nominal load motion compensation H(11).
pub fn electric_torque_loop() -> SystemSpec {
    SystemSpec::new(
        "ElectricTorqueLoop",
        "Electric torque control with load motion compensation (seed 000 Fig. 6), 10 N.m step at t = 0",
    )
    .experiment(0.3, 1e-4)
    .component::<ReferenceSignal>("reference", &step_at_zero(10.0))
    .component::<ElectricTorqueController>("ctrl", &[("compensation_gain", Real(1.0))])
    .component::<ElectricActuator>("plant", &[])
    .connect("reference.signal", "ctrl.torque_reference")
    .connect("ctrl.voltage", "plant.voltage")
    .connect("plant.torque", "ctrl.torque_measured")
    .connect("plant.angular_velocity", "ctrl.velocity_measured")
}
