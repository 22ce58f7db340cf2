//! The ElectricActuator FMU: declaration of its variables and the
//! integration of `physics::electric` over one communication step.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::fmi2::{DefaultExperiment, Documentation, FmuModel, ModelError, Provenance, Variable};
use crate::physics::electric::{self, Inputs, Parameters, State};
use crate::solver::{self, StepControl, Tolerances};
use crate::units::*;
use crate::{real_out, real_var};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ElectricActuator {
    pub p: Parameters,
    pub u: Inputs,
    pub s: State,
    pub solver: StepControl,
    /// Relative tolerance from fmi2SetupExperiment; 0 = the default.
    pub rtol: f64,
    /// Current at the last communication point, with the voltage held over
    /// the step that ended there. Stored rather than computed on get so that
    /// no output depends directly on an input (the model structure says so).
    pub current: f64,
}

/// Default relative tolerance, also the DefaultExperiment's.
pub const DEFAULT_RTOL: f64 = 1e-7;

/// Integrator settings: relative 1e-7, absolute per state component.
pub const TOLERANCES: Tolerances<4> = Tolerances {
    rtol: DEFAULT_RTOL,
    // torque [N.m], motor velocity [rad/s], load angle [rad], load velocity [rad/s]
    atol: [1e-6, 1e-6, 1e-10, 1e-8],
    max_step: 1e-3,
    max_steps: 2_000_000,
};

type E = ElectricActuator;

static VARIABLES: LazyLock<Vec<Variable<E>>> = LazyLock::new(|| {
    let mut v = vec![
    // Inputs
    real_var!(E, "voltage", 0, VOLT, u.voltage)
        .input(0.0)
        .describe("Motor voltage V; clamped to [-voltage_limit, voltage_limit]; positive turns the load in the positive direction"),
    real_var!(E, "external_torque", 1, NEWTON_METRE, u.external_torque)
        .input(0.0)
        .describe("External torque on the load, positive in the positive direction"),
    // Outputs
    real_out!(E, "torque", 10, NEWTON_METRE, |m: &E| m.s[electric::TORQUE])
        .output()
        .describe("Torque transmitted to the load T_l = K_te (theta_m / N - theta_l), seed 000 H(17)"),
    real_out!(E, "angle", 11, RADIAN, |m: &E| m.s[electric::ANGLE])
        .output()
        .display("deg")
        .describe("Load (joint) angle theta_l; 0 at the start"),
    real_out!(E, "angular_velocity", 12, RADIAN_PER_SECOND, |m: &E| m.s[electric::VELOCITY])
        .output()
        .display("deg/s")
        .describe("Load (joint) angular velocity theta_l'"),
    real_out!(E, "motor_angle", 13, RADIAN, |m: &E| m.p.motor_angle(&m.s))
        .output()
        .display("deg")
        .describe("Rotor angle theta_m, before the gear; 0 at the start"),
    real_out!(E, "motor_velocity", 14, RADIAN_PER_SECOND, |m: &E| m.s[electric::MOTOR_VELOCITY])
        .output()
        .display("deg/s")
        .describe("Rotor angular velocity theta_m', before the gear"),
    real_out!(E, "current", 15, AMPERE, |m: &E| m.current)
        .output()
        .describe("Motor current I = (V - K_w theta_m') / R with the voltage held over the last step"),
    ];
    v.extend(crate::electric_parameters!(E, p));
    v.extend([
        // Calculated parameters
        real_out!(E, "stall_torque", 200, NEWTON_METRE, |m: &E| m
            .p
            .stall_torque())
        .calculated()
        .describe("Load torque with the motor stalled at voltage_limit, N K_i V_max / R"),
        real_out!(E, "resonance_frequency", 201, RADIAN_PER_SECOND, |m: &E| m
            .p
            .resonance_frequency())
        .calculated()
        .describe("Undamped transmission resonance sqrt(K_te (J_m N^2 + J_l) / (J_m N^2 J_l))"),
    ]);
    v
});

impl ElectricActuator {
    /// TOLERANCES scaled to the master's relative tolerance, if it gave one.
    fn tolerances(&self) -> Tolerances<4> {
        TOLERANCES.with_relative(self.rtol)
    }
}

impl FmuModel for ElectricActuator {
    const GUID: &str = super::guids::ELECTRIC_ACTUATOR;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = "ElectricActuator";
    const DESCRIPTION: &'static str =
        "DC motor driving an inertial load through an elastic harmonic drive (HyQ HAA joint, seed 000)";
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
            body_html: include_str!("electric_actuator.html"),
            references: &[
                crate::models::hydraulic_actuator::SEED_000,
                "E. Hairer, S. P. Nørsett, G. Wanner, Solving Ordinary Differential Equations I, Springer, 1993 (Dormand–Prince 5(4)).",
            ],
        }
    }

    /// Nothing to check: every parameter's range is declared with it (and
    /// enforced on set), and there is no rule between parameters.
    fn validate(&self) -> Result<(), ModelError> {
        Ok(())
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.s = self.p.initial_state();
        self.solver = StepControl::default();
        self.current = self.p.current(&self.u, &self.s);
        Ok(())
    }

    fn set_tolerance(&mut self, relative: f64) {
        self.rtol = solver::master_rtol(relative);
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        let tol = self.tolerances();
        let (p, u) = (&self.p, &self.u);
        solver::integrate(
            |_, s| p.derivatives(u, s),
            |_| {},
            time,
            time + step,
            &mut self.s,
            &mut self.solver,
            &tol,
        )
        .map_err(|e| ModelError::new(e.to_string()))?;
        self.current = self.p.current(&self.u, &self.s);
        Ok(())
    }
}
