//! The closed loops shipped as SSP files, one description each.
//!
//! Adding a loop is a few lines: components (FMU type, instance name,
//! parameter values that differ from the FMU's start values) in
//! Gauss–Seidel order, connections output -> input, and which components
//! a controller carries a model of (`copies_of`: its parameters with a
//! plant parameter's name are tied to it). Add it to [`all_systems`];
//! `package` checks it against the FMUs' declarations and writes
//! `dist/<Name>.ssp`.

use super::ssp::{ParameterValue::*, SystemSpec};
use actuator_fmus::models::{
    ElectricActuator, ElectricTorqueController, HydraulicActuator, HydraulicCylinder,
    HydraulicForceController, HydraulicPowerUnit, LoadMass, ReferenceSignal,
    SeaImpedanceController, SeaPlant,
};

/// Every system `actuator-fmus package` writes.
pub fn all_systems() -> Vec<SystemSpec> {
    vec![
        hydraulic_force_loop(),
        electric_torque_loop(),
        sea_impedance_loop(),
        cylinder_on_load(),
        hydraulic_force_loop_on_power_unit(),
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
    // A step (the default shape) from 0; critically damped gains at
    // f_n = 14 Hz, GS = 1: the controller's defaults.
    .component::<ReferenceSignal>(
        "reference",
        &[("amplitude", Real(0.1)), ("start_time", Real(0.05))],
    )
    .component::<SeaImpedanceController>("ctrl", &[])
    .component::<SeaPlant>("plant", &[])
    .copies_of("ctrl", &["plant"])
    .connect("reference.signal", "ctrl.joint_angle_reference")
    .connect("ctrl.motor_current", "plant.motor_current")
    .connect("plant.joint_angle", "ctrl.joint_angle_measured")
    .connect("plant.spring_torque", "ctrl.spring_torque_measured")
}

/// A step (the default shape, from offset 0) of `amplitude` at t = 0 from
/// a `ReferenceSignal`.
fn step_at_zero(amplitude: f64) -> [(&'static str, super::ssp::ParameterValue); 2] {
    [("amplitude", Real(amplitude)), ("start_time", Real(0.0))]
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
    .component::<HydraulicForceController>("ctrl", &[])
    .component::<HydraulicActuator>("plant", &[])
    .copies_of("ctrl", &["plant"])
    .wired(force_loop_wiring)
}

/// The E2 loop's connections: reference -> HydraulicForceController `ctrl`
/// -> HydraulicActuator `plant` and its measured signals back.
fn force_loop_wiring(spec: SystemSpec) -> SystemSpec {
    spec.connect("reference.signal", "ctrl.force_reference")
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
    .component::<ElectricTorqueController>("ctrl", &[])
    .component::<ElectricActuator>("plant", &[])
    .copies_of("ctrl", &["plant"])
    .connect("reference.signal", "ctrl.torque_reference")
    .connect("ctrl.voltage", "plant.voltage")
    .connect("plant.torque", "ctrl.torque_measured")
    .connect("plant.angular_velocity", "ctrl.velocity_measured")
}

/// The E2 loop of [`hydraulic_force_loop`] with the plant split in two: a
/// HydraulicCylinder whose rod port drives a LoadMass (what a multibody
/// tool owning the leg's mass would do). Listed cylinder before mass, the
/// Gauss–Seidel order in which the mass integrates with the force at the
/// end of the step. The controller measures the piston force, as it
/// measures HydraulicActuator's load-cell force.
pub fn cylinder_on_load() -> SystemSpec {
    SystemSpec::new(
        "CylinderOnLoad",
        "The E2 force loop (seed 000 Fig. 5) on a HydraulicCylinder driving a LoadMass through its rod port",
    )
    .experiment(0.3, 1e-4)
    .component::<ReferenceSignal>("reference", &step_at_zero(100.0))
    .component::<HydraulicForceController>("ctrl", &[])
    .component::<HydraulicCylinder>("cylinder", &[])
    .component::<LoadMass>("load", &[])
    .copies_of("ctrl", &["cylinder", "load"])
    .renamed_copy("load.mass", "ctrl.load_mass")
    .renamed_copy("load.damping", "ctrl.load_damping")
    .renamed_copy("load.stiffness", "ctrl.load_stiffness")
    .connect("reference.signal", "ctrl.force_reference")
    .connect("ctrl.valve_command", "cylinder.valve_command")
    .connect("cylinder.piston_force", "ctrl.force_measured")
    .connect("load.position", "ctrl.position_measured")
    .connect("load.velocity", "ctrl.velocity_measured")
    .connect("cylinder.pressure_a", "ctrl.pressure_a_measured")
    .connect("cylinder.pressure_b", "ctrl.pressure_b_measured")
    .connect("load.position", "cylinder.rod_position")
    .connect("load.velocity", "cylinder.rod_velocity")
    .connect("cylinder.force", "load.force")
}

/// The E2 loop of [`hydraulic_force_loop`] on a HydraulicPowerUnit (pump,
/// relief valve, 0.5 l accumulator, all defaults) instead of an ideal
/// 16 MPa supply: the actuator's supply flow is the unit's demand, the
/// unit's supply pressure the actuator's. The controller's model is told
/// the unit's no-demand pressure, p_relief + Q_pump / K_r = 161.67 bar:
/// with 160 bar in its model the overshoot grows from 1.9 % to 2.6 %, out
/// of the 2 % band, and the 2 % settling time from 8.5 to 62.8 ms.
pub fn hydraulic_force_loop_on_power_unit() -> SystemSpec {
    SystemSpec::new(
        "HydraulicForceLoopOnPowerUnit",
        "The E2 force loop (seed 000 Fig. 5) supplied by a pump, relief valve and accumulator",
    )
    .experiment(0.3, 1e-4)
    .component::<ReferenceSignal>("reference", &step_at_zero(100.0))
    .component::<HydraulicForceController>("ctrl", &[("supply_pressure", Real(16_166_670.0))])
    .component::<HydraulicActuator>("plant", &[])
    .component::<HydraulicPowerUnit>("supply", &[])
    // plant.supply_pressure is the unit's output here: the controller's
    // supply_pressure models the unit, not a plant parameter.
    .copies_of("ctrl", &["plant"])
    .wired(force_loop_wiring)
    .connect("plant.supply_flow", "supply.supply_flow")
    .connect("supply.supply_pressure", "plant.supply_pressure")
}
