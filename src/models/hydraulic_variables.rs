//! Declarations HydraulicActuator and HydraulicCylinder share: the valve
//! and chamber outputs, the effects beyond seed 000, and the areas. Both
//! model types have fields `p` (`physics::hydraulic::Parameters`) and `e`
//! (`Effects`) and a method `state()`, the state at the current
//! communication point (for the cylinder with the rod-port inputs in it).

/// Outputs 13-20. `stiffness: [..]` and `friction: [..]` name the inputs
/// hydraulic_stiffness and friction_force read directly (the rod port of
/// HydraulicCylinder; none for HydraulicActuator, whose rod is a state).
#[macro_export]
macro_rules! hydraulic_outputs {
    ($m:ty; stiffness: [$($st:literal),*]; friction: [$($fr:literal),*]) => {
        [
            $crate::real_out!($m, "pressure_a", 13, $crate::units::PASCAL, |m: &$m| m.state()
                [$crate::physics::hydraulic::PRESSURE_A])
            .output()
            .display("bar")
            .describe("Pressure in chamber A (piston side), gauge"),
            $crate::real_out!($m, "pressure_b", 14, $crate::units::PASCAL, |m: &$m| m.state()
                [$crate::physics::hydraulic::PRESSURE_B])
            .output()
            .display("bar")
            .describe("Pressure in chamber B (rod side), gauge"),
            $crate::real_out!($m, "spool_position", 15, $crate::units::ONE, |m: &$m| m.state()
                [$crate::physics::hydraulic::SPOOL])
            .output()
            .describe("Normalised spool position x_s in [-1, 1]"),
            $crate::real_out!($m, "hydraulic_stiffness", 16, $crate::units::NEWTON_PER_METRE, |m: &$m| m
                .p
                .stiffness(&m.e, &m.state()))
            .output()
            .display("N/mm")
            .feedthrough(&[$($st),*])
            .describe(
                "Hydraulic stiffness A_a^2 beta_eff(p_a)/V_a + A_b^2 beta_eff(p_b)/V_b; \
                 with pure oil K_th A_e = beta A_a^2 (1/V_a + alpha^2/V_b), seed 000 H(12,14)",
            ),
            $crate::real_out!($m, "supply_flow", 17, $crate::units::CUBIC_METRE_PER_SECOND, |m: &$m| m
                .p
                .flows(&m.e, &m.state())
                .supply())
            .output()
            .display("l/min")
            .feedthrough(&["supply_pressure"])
            .describe("Flow drawn from the supply port, Q_P = Q_PA + Q_PB"),
            $crate::real_out!($m, "tank_flow", 18, $crate::units::CUBIC_METRE_PER_SECOND, |m: &$m| m
                .p
                .flows(&m.e, &m.state())
                .tank())
            .output()
            .display("l/min")
            .feedthrough(&["tank_pressure"])
            .describe("Flow returned to the tank port, Q_T = Q_AT + Q_BT + Q_RA + Q_RB"),
            $crate::real_out!($m, "hydraulic_power", 19, $crate::units::WATT, |m: &$m| m
                .p
                .hydraulic_power(&m.e, &m.state()))
            .output()
            .feedthrough(&["supply_pressure", "tank_pressure"])
            .describe("Hydraulic power taken from the supply, p_s Q_P - p_t Q_T"),
            $crate::real_out!($m, "friction_force", 20, $crate::units::NEWTON, |m: &$m| m
                .p
                .friction_force(&m.e, &m.state()))
            .output()
            .feedthrough(&[$($fr),*])
            .describe("Rod friction F_fr (Coulomb, Stribeck and seal friction), opposing the velocity"),
        ]
    };
}

/// The effect parameters 120-129 (each off by default) and the end-stop
/// stiffness; the stop damping differs (a ratio with the actuator's own
/// load mass, a coefficient for the cylinder) and is declared by each model.
#[macro_export]
macro_rules! hydraulic_effect_parameters {
    ($m:ty) => {
        [
            $crate::real_var!($m, "valve_underlap", 120, $crate::units::ONE, e.valve_underlap)
                .parameter(0.0)
                .range(-1.0, 1.0)
                .describe(
                    "Spool underlap x_u as a fraction of the spool travel: > 0 underlapped (leaks \
                     Q_null = 2 K_v x_u sqrt((p_s - p_t)/2) at null), < 0 overlapped (dead band |x_s| < -x_u), \
                     0 critically centred",
                ),
            $crate::real_var!($m, "piston_leakage", 121, $crate::units::CUBIC_METRE_PER_SECOND_PASCAL, e.piston_leakage)
                .parameter(0.0)
                .display("l/(min.bar)")
                .non_negative()
                .describe("Cross-piston leakage coefficient C_L: Q_L = C_L (p_a - p_b) from A to B"),
            $crate::real_var!($m, "relief_pressure", 122, $crate::units::PASCAL, e.relief_pressure)
                .parameter(0.0)
                .display("bar")
                .non_negative()
                .describe("Cracking pressure p_cr of a relief valve from each chamber to tank; 0 = no relief valves"),
            $crate::real_var!($m, "relief_flow_gain", 123, $crate::units::CUBIC_METRE_PER_SECOND_PASCAL, e.relief_flow_gain)
                .parameter(1e-11)
                .display("l/(min.bar)")
                .positive()
                .describe("Relief valve flow gain K_r: Q_R = K_r max(0, p - p_cr)"),
            $crate::real_var!($m, "air_fraction", 124, $crate::units::ONE, e.air_fraction)
                .parameter(0.0)
                .range(0.0, $crate::physics::fluid::AIR_FRACTION_MAX)
                .describe(
                    "Entrained free air eps, volume fraction at atmospheric pressure; 0 = pure oil \
                     (with the -1 bar cavitation floor)",
                ),
            $crate::real_var!($m, "coulomb_friction", 125, $crate::units::NEWTON, e.coulomb_friction)
                .parameter(0.0)
                .non_negative()
                .describe("Coulomb friction F_C of rod and piston seals"),
            $crate::real_var!($m, "breakaway_friction", 126, $crate::units::NEWTON, e.breakaway_friction)
                .parameter(0.0)
                .non_negative()
                .describe("Breakaway (static) friction F_brk >= coulomb_friction, reached at breakaway_velocity"),
            $crate::real_var!($m, "breakaway_velocity", 127, $crate::units::METRE_PER_SECOND, e.breakaway_velocity)
                .parameter(1e-3)
                .display("mm/s")
                .positive()
                .describe("Breakaway velocity v_brk: peak of the Stribeck curve; v_St = sqrt(2) v_brk, v_Coul = v_brk/10"),
            $crate::real_var!($m, "friction_pressure_coefficient", 128, $crate::units::NEWTON_PER_PASCAL, e.friction_pressure_coefficient)
                .parameter(0.0)
                .display("N/bar")
                .non_negative()
                .describe("Seal friction per chamber pressure f_p: F_C and F_brk grow by f_p (max(p_a,0) + max(p_b,0))"),
            $crate::real_var!($m, "end_stop_stiffness", 129, $crate::units::NEWTON_PER_METRE, e.end_stop_stiffness)
                .parameter(1e8)
                .display("N/mm")
                .positive()
                .describe("Contact stiffness k_s of the end stops at x = 0 and x = stroke"),
        ]
    };
}

/// The calculated areas 201-203.
#[macro_export]
macro_rules! cylinder_areas {
    ($m:ty) => {
        [
            $crate::real_out!(
                $m,
                "piston_area",
                201,
                $crate::units::SQUARE_METRE,
                |m: &$m| m.p.area_a()
            )
            .calculated()
            .describe("Piston area A_a"),
            $crate::real_out!(
                $m,
                "annulus_area",
                202,
                $crate::units::SQUARE_METRE,
                |m: &$m| m.p.area_b()
            )
            .calculated()
            .describe("Annulus area A_b"),
            $crate::real_out!($m, "area_ratio", 203, $crate::units::ONE, |m: &$m| m
                .p
                .alpha())
            .calculated()
            .describe("alpha = A_b / A_a"),
        ]
    };
}
