//! The HydraulicActuator FMU: declaration of its variables and the
//! integration of `physics::hydraulic` over one communication step.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::fmi2::{DefaultExperiment, Documentation, FmuModel, ModelError, Provenance, Variable};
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
            .hydraulic_stiffness(m.s[hydraulic::POSITION]))
        .output()
        .display("N/mm")
        .describe(
            "Hydraulic stiffness K_th A_e = beta A_a^2 (1/V_a + alpha^2/V_b), seed 000 H(12,14)",
        ),
    ];
    v.extend(crate::hydraulic_parameters!(H, p));
    v.extend([
        // Calculated parameters
        real_out!(H, "pressure_a_start", 200, PASCAL, |m: &H| m
            .p
            .pressure_a_start())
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
