//! Plant parameter declarations shared by a plant FMU and the controller
//! FMU that carries a model of it (docs/model-reference.md: the controllers'
//! model parameters have the plant's names and defaults).
//!
//! Each declaration carries its parameter's physical range (`.positive()`,
//! `.non_negative()`, `.at_least(..)`): the runtime refuses a value outside
//! it at fmi2SetReal and writes it to min/max in the model description.
//! Rules between parameters (rod thinner than piston, start position within
//! the stroke, ...) are `Parameters::validate`'s.

/// The HydraulicActuator parameters of docs/model-reference.md, declared once.
/// `hydraulic_parameters!(Model, path.to.parameters)`: an array of Variable<Model>, value
/// references 100 and up, so a controller can carry the plant's model under
/// the plant's own names and defaults.
///
/// `supply_pressure` and `tank_pressure` are parameters there (a
/// controller's model of a fixed supply) and inputs of the plant, which a
/// power unit may drive: `hydraulic_parameters!(Model, path; supply: input)`
/// declares them as inputs, with the same names, value references, units,
/// start values and ranges.
#[macro_export]
macro_rules! hydraulic_parameters {
    (@list $m:ty, $($p:ident).+; $supply:ident; [$($load:expr,)*]) => {
        [
    $crate::real_var!($m, "piston_diameter", 100, $crate::units::METRE, $($p).+ . piston_diameter)
        .parameter(0.016)
        .display("mm")
        .positive()
        .describe("Piston diameter d_p; A_a = pi d_p^2 / 4"),
    $crate::real_var!($m, "rod_diameter", 101, $crate::units::METRE, $($p).+ . rod_diameter)
        .parameter(0.010)
        .display("mm")
        .positive()
        .describe("Rod diameter d_r < d_p; A_b = pi (d_p^2 - d_r^2) / 4"),
    $crate::real_var!($m, "stroke", 102, $crate::units::METRE, $($p).+ . stroke)
        .parameter(0.08)
        .display("mm")
        .positive()
        .describe("Cylinder stroke L; end stops at x = 0 and x = L"),
    $crate::real_var!($m, "dead_volume_a", 103, $crate::units::CUBIC_METRE, $($p).+ . dead_volume_a)
        .parameter(1.0e-6)
        .display("cm3")
        .positive()
        .describe("Oil volume of chamber A at x = 0 (pipes and manifold)"),
    $crate::real_var!($m, "dead_volume_b", 104, $crate::units::CUBIC_METRE, $($p).+ . dead_volume_b)
        .parameter(1.0e-6)
        .display("cm3")
        .positive()
        .describe("Oil volume of chamber B at x = L (pipes and manifold)"),
    $crate::real_var!($m, "bulk_modulus", 105, $crate::units::PASCAL, $($p).+ . bulk_modulus)
        .parameter(1.3e9)
        .display("bar")
        .positive()
        .describe("Effective bulk modulus beta of the oil"),
    $crate::real_var!($m, "supply_pressure", 106, $crate::units::PASCAL, $($p).+ . supply_pressure)
        .$supply(16e6)
        .display("bar")
        .describe("Supply pressure p_s, gauge"),
    $crate::real_var!($m, "tank_pressure", 107, $crate::units::PASCAL, $($p).+ . tank_pressure)
        .$supply(0.0)
        .display("bar")
        .at_least($crate::physics::hydraulic::CAVITATION_PRESSURE)
        .describe("Tank (return) pressure p_t, gauge"),
    $crate::real_var!($m, "nominal_flow", 108, $crate::units::CUBIC_METRE_PER_SECOND, $($p).+ . nominal_flow)
        .parameter(4.1667e-5)
        .display("l/min")
        .positive()
        .describe("Rated flow Q_n of one metering edge at nominal_pressure_drop (Moog E024: 2.5 l/min)"),
    $crate::real_var!($m, "nominal_pressure_drop", 109, $crate::units::PASCAL, $($p).+ . nominal_pressure_drop)
        .parameter(3.5e6)
        .display("bar")
        .positive()
        .describe("Pressure drop per metering edge at which nominal_flow is rated"),
    $crate::real_var!($m, "valve_natural_frequency", 110, $crate::units::RADIAN_PER_SECOND, $($p).+ . valve_natural_frequency)
        .parameter(1600.0)
        .display("Hz")
        .positive()
        .describe("Spool natural frequency w_v, where the spool lags the command by 90 deg (seed 000: 1600 rad/s = 254.6 Hz)"),
    $crate::real_var!($m, "valve_damping", 111, $crate::units::ONE, $($p).+ . valve_damping)
        .parameter(0.5)
        .positive()
        .describe("Spool damping ratio D_v (seed 000: 0.5)"),
    $($load,)*
    $crate::real_var!($m, "pressure_b_start", 116, $crate::units::PASCAL, $($p).+ . pressure_b_start)
        .parameter(8e6)
        .display("bar")
        .at_least($crate::physics::hydraulic::CAVITATION_PRESSURE)
        .describe("Initial pressure in chamber B; chamber A starts at alpha * pressure_b_start so F(0) = 0"),
        ]
    };
    ($m:ty, $($p:ident).+) => {
        $crate::hydraulic_parameters!($m, $($p).+; supply: parameter)
    };
    ($m:ty, $($p:ident).+; supply: $supply:ident) => {
        $crate::hydraulic_parameters!(@list $m, $($p).+; $supply; [
    $crate::real_var!($m, "load_mass", 112, $crate::units::KILOGRAM, $($p).+ . load_mass)
        .parameter(50.0)
        .positive()
        .describe("Load mass M including the piston (seed 000 Fig. 5: 50 kg)"),
    $crate::real_var!($m, "load_damping", 113, $crate::units::NEWTON_SECOND_PER_METRE, $($p).+ . load_damping)
        .parameter(700.0)
        .non_negative()
        .describe("Viscous load and seal friction B (seed 000 Fig. 5: 700 N.s/m)"),
    $crate::real_var!($m, "load_stiffness", 114, $crate::units::NEWTON_PER_METRE, $($p).+ . load_stiffness)
        .parameter(0.0)
        .non_negative()
        .describe("Spring from the load to ground K_l, relaxed at position_start"),
    $crate::real_var!($m, "position_start", 115, $crate::units::METRE, $($p).+ . position_start)
        .parameter(0.04)
        .display("mm")
        .non_negative()
        .describe("Initial piston position, within [0, stroke]"),
        ])
    };
    // HydraulicCylinder: no load (the multibody tool or LoadMass owns it,
    // and with it the start position).
    ($m:ty, $($p:ident).+; supply: $supply:ident; no load) => {
        $crate::hydraulic_parameters!(@list $m, $($p).+; $supply; [])
    };
}

/// The ElectricActuator parameters of docs/model-reference.md, declared once.
/// `electric_parameters!(Model, path.to.parameters)`: an array of Variable<Model>, value
/// references 100 and up, so a controller can carry the plant's model under
/// the plant's own names and defaults.
#[macro_export]
macro_rules! electric_parameters {
    ($m:ty, $($p:ident).+) => {
        [
    $crate::real_var!($m, "gear_ratio", 100, $crate::units::ONE, $($p).+ . gear_ratio)
        .parameter(100.0)
        .positive()
        .describe("Harmonic-drive reduction ratio N, motor turns per load turn (seed 000: 100)"),
    $crate::real_var!($m, "transmission_stiffness", 101, $crate::units::NEWTON_METRE_PER_RADIAN, $($p).+ . transmission_stiffness)
        .parameter(2.7e4)
        .positive()
        .describe("Torsional stiffness K_te of the transmission, load side (seed 000: 2.7e4 N.m/rad)"),
    $crate::real_var!($m, "motor_inertia", 102, $crate::units::KILOGRAM_SQUARE_METRE, $($p).+ . motor_inertia)
        .parameter(4.0e-5)
        .positive()
        .describe("Rotor inertia J_m, motor side"),
    $crate::real_var!($m, "motor_damping", 103, $crate::units::NEWTON_METRE_SECOND_PER_RADIAN, $($p).+ . motor_damping)
        .parameter(1.0e-4)
        .non_negative()
        .describe("Viscous friction B_m of rotor and gear box, motor side"),
    $crate::real_var!($m, "torque_constant", 104, $crate::units::NEWTON_METRE_PER_AMPERE, $($p).+ . torque_constant)
        .parameter(0.1)
        .positive()
        .describe("Motor torque constant K_i"),
    $crate::real_var!($m, "back_emf_constant", 105, $crate::units::VOLT_SECOND_PER_RADIAN, $($p).+ . back_emf_constant)
        .parameter(0.1)
        .non_negative()
        .describe("Motor back-emf constant K_w"),
    $crate::real_var!($m, "resistance", 106, $crate::units::OHM, $($p).+ . resistance)
        .parameter(1.0)
        .positive()
        .describe("Winding resistance R"),
    $crate::real_var!($m, "voltage_limit", 107, $crate::units::VOLT, $($p).+ . voltage_limit)
        .parameter(48.0)
        .positive()
        .describe("Supply voltage: the voltage input is clamped to plus or minus this value"),
    $crate::real_var!($m, "load_inertia", 108, $crate::units::KILOGRAM_SQUARE_METRE, $($p).+ . load_inertia)
        .parameter(1.0)
        .positive()
        .describe("Load inertia J_l, load side (seed 000 Fig. 6: 1 kg.m2)"),
    $crate::real_var!($m, "load_damping", 109, $crate::units::NEWTON_METRE_SECOND_PER_RADIAN, $($p).+ . load_damping)
        .parameter(1.0)
        .non_negative()
        .describe("Viscous load damping B_l, load side (seed 000 Fig. 6: 1 N.m.s/rad)"),
        ]
    };
}
