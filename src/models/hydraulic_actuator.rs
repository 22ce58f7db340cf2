//! The HydraulicActuator FMU: declaration of its variables and the
//! integration of `physics::hydraulic` over one communication step.

use serde::{Deserialize, Serialize};

use crate::fmi2::{DefaultExperiment, Documentation, FmuModel, ModelError, Variable};
use crate::physics::hydraulic::{self, Inputs, Parameters, State};
use crate::solver::{self, StepControl, Tolerances};
use crate::units::*;
use crate::{real_out, real_var};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct HydraulicActuator {
    pub p: Parameters,
    pub u: Inputs,
    pub s: State,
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

static VARIABLES: &[Variable<H>] = &[
    // Inputs
    real_var!(H, "valve_command", 0, ONE, u.valve_command)
        .input(0.0)
        .describe("Normalised servo-valve command u; clamped to [-1, 1]; positive extends the piston"),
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
    real_out!(H, "velocity", 12, METRE_PER_SECOND, |m: &H| m.s[hydraulic::VELOCITY])
        .output()
        .describe("Piston (load) velocity v"),
    real_out!(H, "pressure_a", 13, PASCAL, |m: &H| m.s[hydraulic::PRESSURE_A])
        .output()
        .display("bar")
        .describe("Pressure in chamber A (piston side), gauge"),
    real_out!(H, "pressure_b", 14, PASCAL, |m: &H| m.s[hydraulic::PRESSURE_B])
        .output()
        .display("bar")
        .describe("Pressure in chamber B (rod side), gauge"),
    real_out!(H, "spool_position", 15, ONE, |m: &H| m.s[hydraulic::SPOOL])
        .output()
        .describe("Normalised spool position x_s in [-1, 1]"),
    real_out!(H, "hydraulic_stiffness", 16, NEWTON_PER_METRE, |m: &H| m
        .p
        .hydraulic_stiffness(m.s[hydraulic::POSITION]))
    .output()
    .display("N/mm")
    .describe("Hydraulic stiffness K_th A_e = beta A_a^2 (1/V_a + alpha^2/V_b), seed 000 H(12,14)"),
    // Parameters
    real_var!(H, "piston_diameter", 100, METRE, p.piston_diameter)
        .parameter(0.016)
        .display("mm")
        .range(Some(0.0), None)
        .describe("Piston diameter d_p; A_a = pi d_p^2 / 4"),
    real_var!(H, "rod_diameter", 101, METRE, p.rod_diameter)
        .parameter(0.010)
        .display("mm")
        .range(Some(0.0), None)
        .describe("Rod diameter d_r < d_p; A_b = pi (d_p^2 - d_r^2) / 4"),
    real_var!(H, "stroke", 102, METRE, p.stroke)
        .parameter(0.08)
        .display("mm")
        .range(Some(0.0), None)
        .describe("Cylinder stroke L; end stops at x = 0 and x = L"),
    real_var!(H, "dead_volume_a", 103, CUBIC_METRE, p.dead_volume_a)
        .parameter(1.0e-6)
        .display("cm3")
        .range(Some(0.0), None)
        .describe("Oil volume of chamber A at x = 0 (pipes and manifold)"),
    real_var!(H, "dead_volume_b", 104, CUBIC_METRE, p.dead_volume_b)
        .parameter(1.0e-6)
        .display("cm3")
        .range(Some(0.0), None)
        .describe("Oil volume of chamber B at x = L (pipes and manifold)"),
    real_var!(H, "bulk_modulus", 105, PASCAL, p.bulk_modulus)
        .parameter(1.3e9)
        .display("bar")
        .range(Some(0.0), None)
        .describe("Effective bulk modulus beta of the oil"),
    real_var!(H, "supply_pressure", 106, PASCAL, p.supply_pressure)
        .parameter(16e6)
        .display("bar")
        .describe("Supply pressure p_s, gauge"),
    real_var!(H, "tank_pressure", 107, PASCAL, p.tank_pressure)
        .parameter(0.0)
        .display("bar")
        .range(Some(-1e5), None)
        .describe("Tank (return) pressure p_t, gauge"),
    real_var!(H, "nominal_flow", 108, CUBIC_METRE_PER_SECOND, p.nominal_flow)
        .parameter(4.1667e-5)
        .display("l/min")
        .range(Some(0.0), None)
        .describe("Rated flow Q_n of one metering edge at nominal_pressure_drop (Moog E024: 2.5 l/min)"),
    real_var!(H, "nominal_pressure_drop", 109, PASCAL, p.nominal_pressure_drop)
        .parameter(3.5e6)
        .display("bar")
        .range(Some(0.0), None)
        .describe("Pressure drop per metering edge at which nominal_flow is rated"),
    real_var!(H, "valve_natural_frequency", 110, RADIAN_PER_SECOND, p.valve_natural_frequency)
        .parameter(1600.0)
        .range(Some(0.0), None)
        .describe("Spool natural frequency w_v (seed 000: 1600 rad/s)"),
    real_var!(H, "valve_damping", 111, ONE, p.valve_damping)
        .parameter(0.5)
        .range(Some(0.0), None)
        .describe("Spool damping ratio D_v (seed 000: 0.5)"),
    real_var!(H, "load_mass", 112, KILOGRAM, p.load_mass)
        .parameter(50.0)
        .range(Some(0.0), None)
        .describe("Load mass M including the piston (seed 000 Fig. 5: 50 kg)"),
    real_var!(H, "load_damping", 113, NEWTON_SECOND_PER_METRE, p.load_damping)
        .parameter(700.0)
        .range(Some(0.0), None)
        .describe("Viscous load and seal friction B (seed 000 Fig. 5: 700 N.s/m)"),
    real_var!(H, "load_stiffness", 114, NEWTON_PER_METRE, p.load_stiffness)
        .parameter(0.0)
        .range(Some(0.0), None)
        .describe("Spring from the load to ground K_l, relaxed at position_start"),
    real_var!(H, "position_start", 115, METRE, p.position_start)
        .parameter(0.04)
        .display("mm")
        .describe("Initial piston position, within [0, stroke]"),
    real_var!(H, "pressure_b_start", 116, PASCAL, p.pressure_b_start)
        .parameter(8e6)
        .display("bar")
        .describe("Initial pressure in chamber B; chamber A starts at alpha * pressure_b_start so F(0) = 0"),
    // Calculated parameters
    real_out!(H, "pressure_a_start", 200, PASCAL, |m: &H| m.p.pressure_a_start())
        .calculated()
        .display("bar")
        .describe("Initial pressure in chamber A, alpha * pressure_b_start"),
    real_out!(H, "piston_area", 201, SQUARE_METRE, |m: &H| m.p.area_a())
        .calculated()
        .describe("Piston area A_a"),
    real_out!(H, "annulus_area", 202, SQUARE_METRE, |m: &H| m.p.area_b())
        .calculated()
        .describe("Annulus area A_b"),
    real_out!(H, "area_ratio", 203, ONE, |m: &H| m.p.alpha())
        .calculated()
        .describe("alpha = A_b / A_a"),
];

impl HydraulicActuator {
    /// TOLERANCES scaled to the master's relative tolerance, if it gave one.
    fn tolerances(&self) -> Tolerances<6> {
        if self.rtol == 0.0 {
            return TOLERANCES;
        }
        let scale = self.rtol / DEFAULT_RTOL;
        Tolerances {
            rtol: self.rtol,
            atol: TOLERANCES.atol.map(|a| a * scale),
            ..TOLERANCES
        }
    }
}

impl FmuModel for HydraulicActuator {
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
        VARIABLES
    }

    fn documentation() -> Documentation {
        Documentation {
            body_html: include_str!("hydraulic_actuator.html"),
            references: &[
                "T. Boaventura, M. Focchi, M. Frigerio, J. Buchli, C. Semini, G. A. Medrano-Cerda, D. G. Caldwell, \
                 \"On the role of load motion compensation in high-performance force control\", IEEE/RSJ IROS 2012 (seed 000).",
                "H. E. Merritt, Hydraulic Control Systems, Wiley, 1967.",
                "E. Hairer, S. P. Nørsett, G. Wanner, Solving Ordinary Differential Equations I, Springer, 1993 (Dormand–Prince 5(4)).",
            ],
        }
    }

    fn validate(&self) -> Result<(), ModelError> {
        self.p
            .validate()
            .map_err(|(name, value, why)| ModelError::parameter(name, value, why))
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.s = self.p.initial_state();
        self.solver = StepControl::default();
        Ok(())
    }

    fn set_tolerance(&mut self, relative: f64) {
        // Tighter than 1e-12 is below rounding; looser than 1e-3 is not a simulation.
        self.rtol = relative.clamp(1e-12, 1e-3);
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        let tol = self.tolerances();
        let (p, u) = (&self.p, &self.u);
        solver::integrate(
            |_, s| p.derivatives(u, s),
            |s| p.project(s),
            time,
            time + step,
            &mut self.s,
            &mut self.solver,
            &tol,
        )
        .map_err(|e| ModelError::new(e.to_string()))
    }
}
