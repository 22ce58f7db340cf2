//! The HydraulicActuator FMU: declaration of its variables and the
//! integration of `physics::hydraulic` over one communication step.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::fmi2::{DefaultExperiment, Documentation, FmuModel, ModelError, Provenance, Variable};
use crate::physics::hydraulic::{self, Effects, Inputs, Parameters, State};
use crate::solver::{self, rosenbrock, StepControl, Tolerances};
use crate::units::*;
use crate::{real_out, real_var};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct HydraulicActuator {
    /// Seed 000's cylinder; its supply_pressure and tank_pressure are inputs here.
    pub p: Parameters,
    /// The effects beyond the paper (each off by default).
    pub e: Effects,
    pub u: Inputs,
    pub s: State,
    /// p_a(0), fixed at initialisation (the calculated parameter pressure_a_start).
    pub pressure_a_start: f64,
    pub solver: StepControl,
    /// Relative tolerance from fmi2SetupExperiment; 0 = the default.
    pub rtol: f64,
}

/// Default relative tolerance, also the DefaultExperiment's.
pub const DEFAULT_RTOL: f64 = 1e-7;

/// Integrator settings: relative 1e-7, absolute per state component.
pub const TOLERANCES: Tolerances<6> = Tolerances {
    rtol: 1e-7,
    // spool [1], spool velocity [1/s], p_a, p_b [Pa], x [m], v [m/s]
    atol: [1e-7, 1e-4, 1.0, 1.0, 1e-10, 1e-8],
    max_step: 1e-3,
    max_steps: 2_000_000,
};

type H = HydraulicActuator;

/// The largest air_fraction: the double just below 1 (the range is [0, 1)).
pub const AIR_FRACTION_MAX: f64 = 1.0 - f64::EPSILON / 2.0;

/// The paper the seed 000 FMUs follow.
pub const SEED_000: &str = "T. Boaventura, M. Focchi, M. Frigerio, J. Buchli, C. Semini, G. A. Medrano-Cerda, \
     D. G. Caldwell, \"On the role of load motion compensation in high-performance force control\", \
     IEEE/RSJ IROS 2012 (seed 000).";

static VARIABLES: LazyLock<Vec<Variable<H>>> = LazyLock::new(|| {
    let mut v = vec![
        // Inputs
        real_var!(H, "valve_command", 0, ONE, u.valve_command)
            .input(0.0)
            .describe(
                "Normalised servo-valve command u; clamped to [-1, 1]; positive extends the piston",
            ),
        real_var!(H, "external_force", 1, NEWTON, u.external_force)
            .input(0.0)
            .describe("External force on the load, positive in the extending direction"),
        // Outputs
        real_out!(H, "force", 10, NEWTON, |m: &H| m.p.force(&m.s))
            .output()
            .describe("Load-cell force F = A_a p_a - A_b p_b"),
        real_out!(H, "position", 11, METRE, |m: &H| m.s[hydraulic::POSITION])
            .output()
            .display("mm")
            .describe("Piston (load) position x; 0 = fully retracted"),
        real_out!(H, "velocity", 12, METRE_PER_SECOND, |m: &H| m.s
            [hydraulic::VELOCITY])
        .output()
        .describe("Piston (load) velocity v"),
        real_out!(H, "pressure_a", 13, PASCAL, |m: &H| m.s
            [hydraulic::PRESSURE_A])
        .output()
        .display("bar")
        .describe("Pressure in chamber A (piston side), gauge"),
        real_out!(H, "pressure_b", 14, PASCAL, |m: &H| m.s
            [hydraulic::PRESSURE_B])
        .output()
        .display("bar")
        .describe("Pressure in chamber B (rod side), gauge"),
        real_out!(H, "spool_position", 15, ONE, |m: &H| m.s[hydraulic::SPOOL])
            .output()
            .describe("Normalised spool position x_s in [-1, 1]"),
        real_out!(H, "hydraulic_stiffness", 16, NEWTON_PER_METRE, |m: &H| m
            .p
            .stiffness(&m.e, &m.s))
        .output()
        .display("N/mm")
        .describe(
            "Hydraulic stiffness A_a^2 beta_eff(p_a)/V_a + A_b^2 beta_eff(p_b)/V_b; \
             with pure oil K_th A_e = beta A_a^2 (1/V_a + alpha^2/V_b), seed 000 H(12,14)",
        ),
        real_out!(H, "supply_flow", 17, CUBIC_METRE_PER_SECOND, |m: &H| m
            .p
            .flows(&m.e, &m.s)
            .supply())
        .output()
        .display("l/min")
        .feedthrough(&["supply_pressure", "tank_pressure"])
        .describe("Flow drawn from the supply port, Q_P = Q_PA + Q_PB"),
        real_out!(H, "tank_flow", 18, CUBIC_METRE_PER_SECOND, |m: &H| m
            .p
            .flows(&m.e, &m.s)
            .tank())
        .output()
        .display("l/min")
        .feedthrough(&["supply_pressure", "tank_pressure"])
        .describe("Flow returned to the tank port, Q_T = Q_AT + Q_BT + Q_RA + Q_RB"),
        real_out!(H, "hydraulic_power", 19, WATT, |m: &H| m
            .p
            .hydraulic_power(&m.e, &m.s))
        .output()
        .feedthrough(&["supply_pressure", "tank_pressure"])
        .describe("Hydraulic power taken from the supply, p_s Q_P - p_t Q_T"),
        real_out!(H, "friction_force", 20, NEWTON, |m: &H| m
            .p
            .friction_force(&m.e, &m.s))
        .output()
        .describe("Rod friction F_fr (Coulomb, Stribeck and seal friction), opposing the velocity"),
    ];
    v.extend(crate::hydraulic_parameters!(H, p; supply: input));
    v.extend([
        // Effects beyond seed 000, each off by default.
        real_var!(H, "valve_underlap", 120, ONE, e.valve_underlap)
            .parameter(0.0)
            .range(-1.0, 1.0)
            .describe(
                "Spool underlap x_u as a fraction of the spool travel: > 0 underlapped (leaks \
                 Q_null = 2 K_v x_u sqrt((p_s - p_t)/2) at null), < 0 overlapped (dead band |x_s| < -x_u), \
                 0 critically centred",
            ),
        real_var!(H, "piston_leakage", 121, CUBIC_METRE_PER_SECOND_PASCAL, e.piston_leakage)
            .parameter(0.0)
            .display("l/(min.bar)")
            .non_negative()
            .describe("Cross-piston leakage coefficient C_L: Q_L = C_L (p_a - p_b) from A to B"),
        real_var!(H, "relief_pressure", 122, PASCAL, e.relief_pressure)
            .parameter(0.0)
            .display("bar")
            .non_negative()
            .describe("Cracking pressure p_cr of a relief valve from each chamber to tank; 0 = no relief valves"),
        real_var!(H, "relief_flow_gain", 123, CUBIC_METRE_PER_SECOND_PASCAL, e.relief_flow_gain)
            .parameter(1e-11)
            .display("l/(min.bar)")
            .positive()
            .describe("Relief valve flow gain K_r: Q_R = K_r max(0, p - p_cr)"),
        real_var!(H, "air_fraction", 124, ONE, e.air_fraction)
            .parameter(0.0)
            .range(0.0, AIR_FRACTION_MAX)
            .describe(
                "Entrained free air eps, volume fraction at atmospheric pressure; 0 = pure oil \
                 (with the -1 bar cavitation floor)",
            ),
        real_var!(H, "coulomb_friction", 125, NEWTON, e.coulomb_friction)
            .parameter(0.0)
            .non_negative()
            .describe("Coulomb friction F_C of rod and piston seals"),
        real_var!(H, "breakaway_friction", 126, NEWTON, e.breakaway_friction)
            .parameter(0.0)
            .non_negative()
            .describe("Breakaway (static) friction F_brk >= coulomb_friction, reached at breakaway_velocity"),
        real_var!(H, "breakaway_velocity", 127, METRE_PER_SECOND, e.breakaway_velocity)
            .parameter(1e-3)
            .display("mm/s")
            .positive()
            .describe("Breakaway velocity v_brk: peak of the Stribeck curve; v_St = sqrt(2) v_brk, v_Coul = v_brk/10"),
        real_var!(H, "friction_pressure_coefficient", 128, NEWTON_PER_PASCAL, e.friction_pressure_coefficient)
            .parameter(0.0)
            .display("N/bar")
            .non_negative()
            .describe("Seal friction per chamber pressure f_p: F_C and F_brk grow by f_p (max(p_a,0) + max(p_b,0))"),
        real_var!(H, "end_stop_stiffness", 129, NEWTON_PER_METRE, e.end_stop_stiffness)
            .parameter(1e8)
            .display("N/mm")
            .positive()
            .describe("Contact stiffness k_s of the end stops at x = 0 and x = stroke"),
        real_var!(H, "end_stop_damping_ratio", 130, ONE, e.end_stop_damping_ratio)
            .parameter(0.7)
            .non_negative()
            .describe("Damping ratio zeta_s of the end-stop contact: c_s = 2 zeta_s sqrt(k_s M)"),
        Variable::<H>::boolean(
            "start_in_equilibrium",
            131,
            |m: &H| m.e.start_in_equilibrium,
            Some(|m: &mut H, x: bool| m.e.start_in_equilibrium = x),
        )
        .parameter_bool(false)
        .describe(
            "Start with the load at rest: p_a(0) = (A_b p_b(0) - F_ext(0)) / A_a instead of \
             alpha p_b(0) (F(0) = 0)",
        ),
        // Calculated parameters
        real_out!(H, "pressure_a_start", 200, PASCAL, |m: &H| m.pressure_a_start)
            .calculated()
            .display("bar")
            .describe(
                "Initial pressure in chamber A: alpha * pressure_b_start, or with start_in_equilibrium \
                 (A_b pressure_b_start - F_ext(0)) / A_a",
            ),
        real_out!(H, "piston_area", 201, SQUARE_METRE, |m: &H| m.p.area_a())
            .calculated()
            .describe("Piston area A_a"),
        real_out!(H, "annulus_area", 202, SQUARE_METRE, |m: &H| m.p.area_b())
            .calculated()
            .describe("Annulus area A_b"),
        real_out!(H, "area_ratio", 203, ONE, |m: &H| m.p.alpha())
            .calculated()
            .describe("alpha = A_b / A_a"),
    ]);
    v
});

impl HydraulicActuator {
    /// TOLERANCES scaled to the master's relative tolerance, if it gave one.
    fn tolerances(&self) -> Tolerances<6> {
        TOLERANCES.with_relative(self.rtol)
    }
}

impl FmuModel for HydraulicActuator {
    const GUID: &str = super::guids::HYDRAULIC_ACTUATOR;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = "HydraulicActuator";
    const DESCRIPTION: &'static str =
        "Valve-controlled asymmetric hydraulic cylinder driving a mass (HyQ HFE joint, seed 000)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.3,
        tolerance: DEFAULT_RTOL,
        step_size: 1e-4,
    };

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn documentation() -> Documentation {
        Documentation {
            body_html: include_str!("hydraulic_actuator.html"),
            references: &[
                SEED_000,
                "H. E. Merritt, Hydraulic Control Systems, Wiley, 1967.",
                "E. Hairer, S. P. Nørsett, G. Wanner, Solving Ordinary Differential Equations I, Springer, 1993 (Dormand–Prince 5(4)).",
                "J. Rang, L. Angermann, New Rosenbrock W-methods of order 3 for partial differential algebraic equations of index 1, BIT Numerical Mathematics 45, 2005 (ROS34PW2, used with friction).",
            ],
        }
    }

    /// Rules between parameters. Supply and tank pressures are inputs here:
    /// any finite values are accepted, a supply below the tank pressure
    /// drives oil backwards through the valve (the orifices are signed).
    fn validate(&self) -> Result<(), ModelError> {
        let error = |(name, value, why)| ModelError::parameter(name, value, why);
        self.p.validate_cylinder().map_err(error)?;
        self.e.validate().map_err(error)
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.s = self
            .p
            .initial_state(&self.e, &self.u)
            .map_err(|(name, value, why)| ModelError::parameter(name, value, why))?;
        self.pressure_a_start = self.s[hydraulic::PRESSURE_A];
        self.solver = StepControl::default();
        Ok(())
    }

    fn set_tolerance(&mut self, relative: f64) {
        // Tighter than 1e-12 is below rounding; looser than 1e-3 is not a simulation.
        self.rtol = relative.clamp(1e-12, 1e-3);
    }

    /// Dormand–Prince 5(4); with friction, whose F_C / v_Coul damping makes
    /// the equations stiff near v = 0, the Rosenbrock-W method ROS34PW2 with
    /// the stiff diagonal of the Jacobian (docs/model-reference.md,
    /// Numerical method).
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        let tol = self.tolerances();
        let (p, e, u) = (&self.p, &self.e, &self.u);
        let result = if e.has_friction() {
            rosenbrock::integrate(
                |s| p.derivatives(e, u, s),
                |s| p.stiff_diagonal(e, s),
                |s| p.project(e, s),
                time,
                time + step,
                &mut self.s,
                &mut self.solver,
                &tol,
            )
        } else {
            solver::integrate(
                |_, s| p.derivatives(e, u, s),
                |s| p.project(e, s),
                time,
                time + step,
                &mut self.s,
                &mut self.solver,
                &tol,
            )
        };
        result.map_err(|e| ModelError::new(e.to_string()))
    }
}
