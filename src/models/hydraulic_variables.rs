//! Declarations HydraulicActuator and HydraulicCylinder share: the valve
//! and chamber outputs, the effects beyond seed 000, and the areas. Both
//! model types have fields `p` (`physics::hydraulic::Parameters`) and `e`
//! (`Effects`) and a method `state()`, the state at the current
//! communication point (for the cylinder with the rod-port inputs in it).

use crate::fmi2::Enumeration;
use crate::physics::hydraulic::FrictionModel;

/// friction_model's items.
pub static FRICTION_MODEL: Enumeration = Enumeration {
    name: "FrictionModel",
    items: &[
        (
            "smooth",
            1,
            "Smooth Stribeck curve of coulomb_friction, breakaway_friction and breakaway_velocity (no state)",
        ),
        (
            "lugre",
            2,
            "LuGre: bristles of bristle_stiffness and bristle_damping, steady curve \
             g(v) = F_C + (F_brk - F_C) exp(-(v/v_St)^2); a load below breakaway sticks",
        ),
    ],
};

/// friction_model's value.
pub fn friction_model_value(m: FrictionModel) -> i32 {
    match m {
        FrictionModel::Smooth => 1,
        FrictionModel::LuGre => 2,
    }
}

/// friction_model from its value (only items reach here: the runtime
/// refuses any other value).
pub fn friction_model_of(v: i32) -> FrictionModel {
    if v == 2 {
        FrictionModel::LuGre
    } else {
        FrictionModel::Smooth
    }
}

/// Outputs 13-24. `stiffness: [..]` and `friction: [..]` name the inputs
/// hydraulic_stiffness (and the cavity volumes, V_i(x) / beta) and
/// friction_force read directly (the rod port of
/// HydraulicCylinder; none for HydraulicActuator, whose rod is a state).
#[macro_export]
macro_rules! hydraulic_outputs {
    ($m:ty; stiffness: [$($st:literal),*]; friction: [$($fr:literal),*]) => {
        [
            $crate::real_out!($m, "pressure_a", 13, $crate::units::PASCAL, |m: &$m| m
                .p
                .pressures(&m.e, &m.state())
                .0)
            .output()
            .display("bar")
            .describe("Pressure in chamber A (piston side), gauge; pure oil holds -1 bar while a cavity is open"),
            $crate::real_out!($m, "pressure_b", 14, $crate::units::PASCAL, |m: &$m| m
                .p
                .pressures(&m.e, &m.state())
                .1)
            .output()
            .display("bar")
            .describe("Pressure in chamber B (rod side), gauge; pure oil holds -1 bar while a cavity is open"),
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
            .describe("Flow returned to the tank port, Q_T = Q_AT + Q_BT + Q_RA + Q_RB - Q_MA - Q_MB"),
            $crate::real_out!($m, "hydraulic_power", 19, $crate::units::WATT, |m: &$m| m
                .p
                .hydraulic_power(&m.e, &m.state()))
            .output()
            .feedthrough(&["supply_pressure", "tank_pressure"])
            .describe("Hydraulic power taken from the supply, p_s Q_P - p_t Q_T"),
            $crate::real_out!($m, "friction_force", 20, $crate::units::NEWTON, |m: &$m| m
                .p
                .friction_force(&m.e, &m.state(), m.bristle))
            .output()
            .feedthrough(&[$($fr),*])
            .describe("Rod friction F_fr (Coulomb, Stribeck and seal friction, or LuGre's sigma_0 z + sigma_1 z'), opposing the velocity"),
            $crate::real_out!($m, "bristle_deflection", 24, $crate::units::METRE, |m: &$m| m.bristle)
            .output()
            .display("mm")
            .describe("LuGre bristle deflection z (0 with the smooth friction curve)"),
            $crate::real_out!($m, "cavity_volume_a", 22, $crate::units::CUBIC_METRE, |m: &$m| m
                .p
                .cavity_volumes(&m.e, &m.state())
                .0)
            .output()
            .display("cm3")
            .feedthrough(&[$($st),*])
            .describe(
                "Cavity in chamber A (pure oil at the -1 bar floor): the volume the oil does not fill; \
                 V_cav' = V' - Q, so no oil is created",
            ),
            $crate::real_out!($m, "cavity_volume_b", 23, $crate::units::CUBIC_METRE, |m: &$m| m
                .p
                .cavity_volumes(&m.e, &m.state())
                .1)
            .output()
            .display("cm3")
            .feedthrough(&[$($st),*])
            .describe(
                "Cavity in chamber B (pure oil at the -1 bar floor): the volume the oil does not fill; \
                 V_cav' = V' - Q, so no oil is created",
            ),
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
                .describe("Cracking pressure p_cr of a relief valve from each chamber to tank, above tank pressure; 0 = no relief valves"),
            $crate::real_var!($m, "relief_flow_gain", 123, $crate::units::CUBIC_METRE_PER_SECOND_PASCAL, e.relief_flow_gain)
                .parameter($crate::physics::hydraulic::RELIEF_FLOW_GAIN)
                .display("l/(min.bar)")
                .positive()
                .describe(
                    "Relief valve flow gain K_r: Q_R = K_r max(0, p - p_t - p_cr); from a datasheet, \
                     rated flow / pressure override at rated flow (default: 20 l/min at 10 bar)",
                ),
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
            $crate::real_var!($m, "makeup_flow_gain", 133, $crate::units::CUBIC_METRE_PER_SECOND_PASCAL, e.makeup_flow_gain)
                .parameter(0.0)
                .display("l/(min.bar)")
                .non_negative()
                .describe(
                    "Flow gain K_m of an anti-cavitation make-up check valve from tank into each chamber: \
                     Q_M = K_m max(0, p_t - p - p_m); 0 = no make-up valves",
                ),
            $crate::real_var!($m, "makeup_cracking_pressure", 134, $crate::units::PASCAL, e.makeup_cracking_pressure)
                .parameter($crate::physics::hydraulic::MAKEUP_CRACKING_PRESSURE)
                .display("bar")
                .non_negative()
                .describe("Cracking pressure p_m of the make-up check valves (tank above chamber)"),
            $crate::real_var!($m, "spool_velocity_limit", 135, $crate::units::PER_SECOND, e.spool_velocity_limit)
                .parameter(0.0)
                .non_negative()
                .describe(
                    "Largest spool speed |x_s'| (spool travels per second): large commands respond \
                     slower than small ones, as a datasheet's +-100 % and +-25 % frequency responses; 0 = no limit",
                ),
            $crate::real_var!($m, "flow_ratio_b", 136, $crate::units::ONE, e.flow_ratio_b)
                .parameter(1.0)
                .positive()
                .describe(
                    "Flow of the B-side edges (P -> B, B -> T) relative to the A side: their K_v is \
                     flow_ratio_b K_v; 1 = symmetric valve, 0.5 = a 2:1 valve for a 2:1 cylinder",
                ),
            $crate::real_var!($m, "rod_diameter_a", 137, $crate::units::METRE, p.rod_diameter_a)
                .parameter(0.0)
                .display("mm")
                .non_negative()
                .describe(
                    "Diameter d_a of a second rod through chamber A (double-rod cylinder), below \
                     piston_diameter: A_a = pi (d_p^2 - d_a^2) / 4; 0 = single rod",
                ),
            $crate::fmi2::Variable::<$m>::integer(
                "friction_model",
                138,
                |m: &$m| $crate::models::hydraulic_variables::friction_model_value(m.e.friction_model),
                Some(|m: &mut $m, v: i32| {
                    m.e.friction_model = $crate::models::hydraulic_variables::friction_model_of(v)
                }),
            )
            .parameter_int(1)
            .enumeration(&$crate::models::hydraulic_variables::FRICTION_MODEL)
            .describe("Rod friction law: smooth Stribeck curve (1) or LuGre with a bristle state (2)"),
            $crate::real_var!($m, "bristle_stiffness", 139, $crate::units::NEWTON_PER_METRE, e.bristle_stiffness)
                .parameter($crate::physics::hydraulic::BRISTLE_STIFFNESS)
                .display("N/mm")
                .positive()
                .describe("LuGre bristle stiffness sigma_0: a force F below breakaway deflects them F / sigma_0"),
            $crate::real_var!($m, "bristle_damping", 140, $crate::units::NEWTON_SECOND_PER_METRE, e.bristle_damping)
                .parameter($crate::physics::hydraulic::BRISTLE_DAMPING)
                .non_negative()
                .describe("LuGre bristle damping sigma_1 (default critical, 2 sqrt(sigma_0 M), for 50 kg)"),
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
