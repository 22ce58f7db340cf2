//! The closed loops shipped as SSP files, one description each.
//!
//! Adding a loop is a few lines. Once `HydraulicForceController` exists
//! (names from SPEC.md), the seed 000 force loop of E2 is:
//!
//! ```text
//! SystemSpec::new("HydraulicForceLoop", "...")
//!     .experiment(0.3, 1e-4)
//!     .component::<ReferenceSignal>("reference", &[("amplitude", Real(100.0)), ("start_time", Real(0.0))])
//!     .component::<HydraulicForceController>("ctrl", &[])
//!     .component::<HydraulicActuator>("plant", &[])
//!     .connect("reference.signal", "ctrl.force_reference")
//!     .connect("ctrl.valve_command", "plant.valve_command")
//!     .connect("plant.force", "ctrl.force_measured")
//!     .connect("plant.position", "ctrl.position_measured")
//!     .connect("plant.velocity", "ctrl.velocity_measured")
//!     .connect("plant.pressure_a", "ctrl.pressure_a_measured")
//!     .connect("plant.pressure_b", "ctrl.pressure_b_measured")
//! ```
//!
//! and the E3 torque loop wires `ElectricTorqueController` (voltage,
//! torque_measured, velocity_measured) to `ElectricActuator` the same way.
//! Then add it to [`all_systems`]; `package` checks it against the FMUs'
//! declarations and writes `dist/<Name>.ssp`.

use super::ssp::{ParameterValue::*, SystemSpec};
use crate::models::{ReferenceSignal, SeaImpedanceController, SeaPlant};

/// Every system `actuator-fmus package` writes.
pub fn all_systems() -> Vec<SystemSpec> {
    vec![sea_impedance_loop()]
}

/// Seed 002 Fig. 3: the cascaded impedance controller on the SEA, with a
/// 0.1 rad joint-angle step at 0.05 s (SPEC E6: applied after t = 0, so the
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
