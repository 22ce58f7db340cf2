//! The HydraulicForceController FMU: PID + load motion compensation, H(10),
//! auto-tuned at initialisation on its own model of the cylinder.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::control::load_compensation::{hydraulic_command, hydraulic_loop, CylinderState};
use crate::control::tuned_pid::TunedPid;
use crate::fmi2::{DefaultExperiment, Documentation, FmuModel, ModelError, Provenance, Variable};
use crate::physics::hydraulic::Parameters;
use crate::units::*;
use crate::{real_out, real_var};

#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct Inputs {
    pub force_reference: f64,
    pub force_measured: f64,
    pub state: CylinderState,
}

#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct Outputs {
    pub valve_command: f64,
    pub compensation_command: f64,
}

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct HydraulicForceController {
    /// The controller's model of the actuator (may differ from the plant).
    pub p: Parameters,
    pub c: TunedPid,
    pub u: Inputs,
    pub out: Outputs,
}

type C = HydraulicForceController;

static VARIABLES: LazyLock<Vec<Variable<C>>> = LazyLock::new(|| {
    let mut v = vec![
        real_var!(C, "force_reference", 0, NEWTON, u.force_reference)
            .input(0.0)
            .describe("Desired load-cell force"),
        real_var!(C, "force_measured", 1, NEWTON, u.force_measured)
            .input(0.0)
            .describe("Measured load-cell force F"),
        real_var!(C, "position_measured", 2, METRE, u.state.position)
            .input(0.04)
            .display("mm")
            .describe("Measured piston position x (for A_e and K_qe)"),
        real_var!(
            C,
            "velocity_measured",
            3,
            METRE_PER_SECOND,
            u.state.velocity
        )
        .input(0.0)
        .describe("Measured piston velocity v (the load motion to compensate)"),
        real_var!(C, "pressure_a_measured", 4, PASCAL, u.state.pressure_a)
            .input(4.875e6)
            .display("bar")
            .describe("Measured chamber A pressure (for the valve flow gains)"),
        real_var!(C, "pressure_b_measured", 5, PASCAL, u.state.pressure_b)
            .input(8e6)
            .display("bar")
            .describe("Measured chamber B pressure (for the valve flow gains)"),
        real_out!(C, "valve_command", 10, ONE, |m: &C| m.out.valve_command)
            .discrete_output()
            .describe(
                "sat(PID(force error) + compensation_command) in [-1, 1], held over the step",
            ),
        real_out!(C, "compensation_command", 11, ONE, |m: &C| m
            .out
            .compensation_command)
        .discrete_output()
        .describe("Load motion compensation c A_e v / K_qe, H(10)"),
    ];
    v.extend(crate::hydraulic_parameters!(C, p));
    v.extend(tuned_pid_variables!(
        C,
        c,
        PER_NEWTON,
        PER_NEWTON_SECOND,
        SECOND_PER_NEWTON
    ));
    v
});

impl HydraulicForceController {
    fn command(&mut self, h: f64) -> Outputs {
        let comp = hydraulic_command(&self.p, self.c.compensation_gain, &self.u.state);
        let error = self.u.force_reference - self.u.force_measured;
        Outputs {
            valve_command: self.c.update(error, comp, h),
            compensation_command: comp,
        }
    }
}

impl FmuModel for HydraulicForceController {
    const GUID: &str = super::guids::HYDRAULIC_FORCE_CONTROLLER;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = "HydraulicForceController";
    const DESCRIPTION: &'static str =
        "Force PID with load motion compensation for a valve-controlled cylinder, auto-tuned (seed 000, H(10))";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.3,
        tolerance: 1e-6,
        step_size: 1e-4,
    };

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn documentation() -> Documentation {
        Documentation {
            body_html: include_str!("hydraulic_force_controller.html"),
            references: &[crate::models::hydraulic_actuator::SEED_000],
        }
    }

    /// The cylinder model's rules between parameters; every range is
    /// declared with its parameter and enforced on set.
    fn validate(&self) -> Result<(), ModelError> {
        self.p
            .validate()
            .map_err(|(name, value, why)| ModelError::parameter(name, value, why))
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        let (p, c) = (self.p, self.c.compensation_gain);
        let h = self.c.sample_period;
        self.c
            .initialize((-1.0, 1.0), || hydraulic_loop(&p, c, h).ok())
            .map_err(ModelError::new)?;
        self.out = self.clone().command(h);
        Ok(())
    }

    fn do_step(&mut self, _time: f64, step: f64) -> Result<(), ModelError> {
        self.c.check_step(step).map_err(ModelError::new)?;
        self.out = self.command(step);
        Ok(())
    }
}
