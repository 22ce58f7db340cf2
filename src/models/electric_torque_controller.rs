//! The ElectricTorqueController FMU: PID + load motion compensation, H(11),
//! auto-tuned at initialisation on its own model of the drive.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::control::discrete::FilteredDerivative;
use crate::control::load_compensation::{electric_loop, electric_voltage};
use crate::control::tuned_pid::TunedPid;
use crate::fmi2::{DefaultExperiment, Documentation, FmuModel, ModelError, Provenance, Variable};
use crate::physics::electric::Parameters;
use crate::units::*;
use crate::{real_out, real_var};

#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct Inputs {
    pub torque_reference: f64,
    pub torque_measured: f64,
    pub velocity_measured: f64,
}

#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct Outputs {
    pub voltage: f64,
    pub compensation_voltage: f64,
}

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ElectricTorqueController {
    /// The controller's model of the drive (may differ from the plant).
    pub p: Parameters,
    pub c: TunedPid,
    pub include_acceleration_term: bool,
    pub acceleration_filter_frequency: f64,
    pub acceleration: FilteredDerivative,
    pub u: Inputs,
    pub out: Outputs,
    /// Time of the next sample, for the acceleration filter.
    pub time: f64,
}

type C = ElectricTorqueController;

static VARIABLES: LazyLock<Vec<Variable<C>>> = LazyLock::new(|| {
    let mut v = vec![
        real_var!(C, "torque_reference", 0, NEWTON_METRE, u.torque_reference)
            .input(0.0)
            .describe("Desired load torque"),
        real_var!(C, "torque_measured", 1, NEWTON_METRE, u.torque_measured)
            .input(0.0)
            .describe("Measured load torque T_l"),
        real_var!(C, "velocity_measured", 2, RADIAN_PER_SECOND, u.velocity_measured)
            .input(0.0)
            .display("deg/s")
            .describe("Measured load angular velocity w_l (the load motion to compensate)"),
        real_out!(C, "voltage", 10, VOLT, |m: &C| m.out.voltage)
            .discrete_output()
            .describe("sat(PID(torque error) + compensation_voltage) within +-voltage_limit, held over the step"),
        real_out!(C, "compensation_voltage", 11, VOLT, |m: &C| m.out.compensation_voltage)
            .discrete_output()
            .describe("Load motion compensation of H(11): c (N R / K_i)(K_i K_w / R + B_m) w_l [+ (N R / K_i) J_m a_l]"),
        crate::fmi2::Variable::<C>::boolean(
            "include_acceleration_term",
            310,
            |m: &C| m.include_acceleration_term,
            Some(|m: &mut C, v: bool| m.include_acceleration_term = v),
        )
        .parameter_bool(false)
        .describe("Add the J_m a_l term of H(11), a_l from a filtered derivative of velocity_measured (seed 000: negligible)"),
        real_var!(C, "acceleration_filter_frequency", 311, HERTZ, acceleration_filter_frequency)
            .parameter(100.0)
            .positive()
            .describe("Corner of the low-pass filter on the derivative of velocity_measured"),
    ];
    v.extend(crate::electric_parameters!(C, p));
    v.extend(tuned_pid_variables!(
        C,
        c,
        VOLT_PER_NEWTON_METRE,
        VOLT_PER_NEWTON_METRE_SECOND,
        VOLT_SECOND_PER_NEWTON_METRE
    ));
    v
});

impl ElectricTorqueController {
    fn command(&mut self, h: f64) -> Outputs {
        let u = self.u;
        let a = self.acceleration.update(self.time, u.velocity_measured);
        let acceleration = self.include_acceleration_term.then_some(a);
        let comp = electric_voltage(
            &self.p,
            self.c.compensation_gain,
            u.velocity_measured,
            acceleration,
        );
        Outputs {
            voltage: self
                .c
                .update(u.torque_reference - u.torque_measured, comp, h),
            compensation_voltage: comp,
        }
    }
}

impl FmuModel for ElectricTorqueController {
    const GUID: &str = super::guids::ELECTRIC_TORQUE_CONTROLLER;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = "ElectricTorqueController";
    const DESCRIPTION: &'static str =
        "Torque PID with load motion compensation for a geared DC motor, auto-tuned (seed 000, H(11))";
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
            body_html: include_str!("electric_torque_controller.html"),
            references: &[crate::models::hydraulic_actuator::SEED_000],
        }
    }

    /// Nothing to check: every parameter's range (the drive model's,
    /// the PID settings', acceleration_filter_frequency > 0) is declared
    /// with it and enforced on set, and there is no rule between parameters.
    fn validate(&self) -> Result<(), ModelError> {
        Ok(())
    }

    fn set_start_time(&mut self, time: f64) {
        self.time = time;
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        let (p, c) = (self.p, self.c.compensation_gain);
        let h = self.c.sample_period;
        let limit = self.p.voltage_limit;
        self.c
            .initialize((-limit, limit), || electric_loop(&p, c, h).ok())
            .map_err(ModelError::new)?;
        self.acceleration = FilteredDerivative::new(self.acceleration_filter_frequency);
        self.out = self.clone().command(h);
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        self.c.check_step(step).map_err(ModelError::new)?;
        self.time = time;
        self.out = self.command(step);
        Ok(())
    }
}
