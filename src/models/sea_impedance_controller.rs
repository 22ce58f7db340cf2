//! The SeaImpedanceController FMU: declaration of its variables, gain
//! selection at initialisation, and one controller sample per doStep.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::control::sea_gains::{critically_damped_gains, Gains};
use crate::control::sea_impedance::{Command, ImpedanceController, LoopTiming};
use crate::control::sea_loop::{LoopDynamics, SeaLoop};
use crate::fmi2::{
    DefaultExperiment, Documentation, Enumeration, FmuModel, ModelError, Provenance, Variable,
};
use crate::physics::sea;
use crate::units::*;
use crate::{real_out, real_var};

pub const CRITICALLY_DAMPED: i32 = 1;
pub const MANUAL: i32 = 2;

static GAIN_MODE: Enumeration = Enumeration {
    name: "GainMode",
    items: &[
        (
            "critically_damped",
            CRITICALLY_DAMPED,
            "K_q, B_q, K_t, B_t from natural_frequency by S(15)-(17), scaled by gain_scale (S(18))",
        ),
        (
            "manual",
            MANUAL,
            "stiffness_gain, damping_gain, torque_gain, torque_derivative_gain as given",
        ),
    ],
};

#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct Inputs {
    pub joint_angle_reference: f64,
    pub joint_angle_measured: f64,
    pub spring_torque_measured: f64,
}

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct SeaImpedanceController {
    pub natural_frequency: f64,
    pub gain_scale: f64,
    pub gain_mode: i32,
    pub manual: Gains,
    pub timing: LoopTiming,
    /// The controller's model of the SEA (its start angles are not used).
    pub model: sea::Parameters,
    pub u: Inputs,
    /// Gains in use after initialisation.
    pub gains: Gains,
    /// Outer-loop phase margin of the controller's model [rad].
    pub phase_margin: f64,
    pub law: ImpedanceController,
    pub out: Command,
}

type C = SeaImpedanceController;

static VARIABLES: LazyLock<Vec<Variable<C>>> = LazyLock::new(|| {
    let mut v = vec![
        // Inputs
        real_var!(
            C,
            "joint_angle_reference",
            0,
            RADIAN,
            u.joint_angle_reference
        )
        .input(0.0)
        .display("deg")
        .describe("Desired joint angle q_des"),
        real_var!(C, "joint_angle_measured", 1, RADIAN, u.joint_angle_measured)
            .input(0.0)
            .display("deg")
            .describe("Measured joint angle q_j"),
        real_var!(
            C,
            "spring_torque_measured",
            2,
            NEWTON_METRE,
            u.spring_torque_measured
        )
        .input(0.0)
        .describe("Measured spring torque tau_k"),
        // Outputs
        real_out!(C, "motor_current", 10, AMPERE, |m: &C| m.out.motor_current)
            .discrete_output()
            .describe("Motor current command i_m, held over the communication step"),
        real_out!(C, "torque_command", 11, NEWTON_METRE, |m: &C| m
            .out
            .torque_command)
        .discrete_output()
        .describe("Desired torque tau_des of the impedance loop, S(13)"),
        // Gain selection
        real_var!(C, "natural_frequency", 100, HERTZ, natural_frequency)
            .parameter(14.0)
            .positive()
            .describe("Natural frequency f_n of the critically damped closed loop, S(16)"),
        real_var!(C, "gain_scale", 101, ONE, gain_scale)
            .parameter(1.0)
            .positive()
            .describe(
                "Gain scale GS of S(18): torque gains times GS, impedance gains divided by GS",
            ),
        Variable::<C>::integer(
            "gain_mode",
            102,
            |m: &C| m.gain_mode,
            Some(|m: &mut C, v: i32| m.gain_mode = v),
        )
        .parameter_int(CRITICALLY_DAMPED)
        .enumeration(&GAIN_MODE)
        .describe("How the gains are chosen: critically damped from natural_frequency, or manual"),
        real_var!(
            C,
            "stiffness_gain",
            103,
            NEWTON_METRE_PER_RADIAN,
            manual.k_q
        )
        .parameter(83.0)
        .non_negative()
        .describe("Manual virtual stiffness K_q (gain_mode = manual)"),
        real_var!(
            C,
            "damping_gain",
            104,
            NEWTON_METRE_SECOND_PER_RADIAN,
            manual.b_q
        )
        .parameter(0.76)
        .non_negative()
        .describe("Manual virtual damping B_q (gain_mode = manual)"),
        real_var!(C, "torque_gain", 105, AMPERE_PER_NEWTON_METRE, manual.k_t)
            .parameter(1.80)
            .non_negative()
            .describe("Manual torque-loop proportional gain K_t (gain_mode = manual)"),
        real_var!(
            C,
            "torque_derivative_gain",
            106,
            AMPERE_SECOND_PER_NEWTON_METRE,
            manual.b_t
        )
        .parameter(0.067)
        .non_negative()
        .describe("Manual torque-loop derivative gain B_t (gain_mode = manual)"),
        // Filters and delays
        real_var!(
            C,
            "velocity_filter_frequency",
            110,
            HERTZ,
            timing.velocity_filter_frequency
        )
        .parameter(50.0)
        .positive()
        .describe("Corner f_qd of the joint-velocity low-pass filter Q_qd"),
        real_var!(
            C,
            "torque_derivative_filter_frequency",
            111,
            HERTZ,
            timing.torque_derivative_filter_frequency
        )
        .parameter(100.0)
        .positive()
        .describe("Corner f_td of the torque-error-derivative low-pass filter Q_td"),
        real_var!(
            C,
            "torque_feedback_delay",
            112,
            SECOND,
            timing.torque_feedback_delay
        )
        .parameter(0.5e-3)
        .display("ms")
        .range(0.0, 1.0)
        .describe("Delay T_t of the spring-torque feedback"),
        real_var!(
            C,
            "stiffness_feedback_delay",
            113,
            SECOND,
            timing.stiffness_feedback_delay
        )
        .parameter(0.5e-3)
        .display("ms")
        .range(0.0, 1.0)
        .describe("Delay T_qs of the joint-angle feedback of the stiffness loop"),
        real_var!(
            C,
            "damping_feedback_delay",
            114,
            SECOND,
            timing.damping_feedback_delay
        )
        .parameter(0.5e-3)
        .display("ms")
        .range(0.0, 1.0)
        .describe("Delay T_qd of the joint-velocity feedback of the damping loop"),
    ];
    // The controller's SEA model: SeaPlant's declarations (sea_parameters.rs)
    v.extend(crate::sea_parameters!(C, 120, model));
    v.extend([
        // Gains used
        real_out!(
            C,
            "stiffness_gain_used",
            200,
            NEWTON_METRE_PER_RADIAN,
            |m: &C| m.gains.k_q
        )
        .calculated()
        .describe("K_q in use"),
        real_out!(
            C,
            "damping_gain_used",
            201,
            NEWTON_METRE_SECOND_PER_RADIAN,
            |m: &C| m.gains.b_q
        )
        .calculated()
        .describe("B_q in use"),
        real_out!(
            C,
            "torque_gain_used",
            202,
            AMPERE_PER_NEWTON_METRE,
            |m: &C| m.gains.k_t
        )
        .calculated()
        .describe("K_t in use"),
        real_out!(
            C,
            "torque_derivative_gain_used",
            203,
            AMPERE_SECOND_PER_NEWTON_METRE,
            |m: &C| m.gains.b_t
        )
        .calculated()
        .describe("B_t in use"),
        real_out!(C, "phase_margin", 204, RADIAN, |m: &C| m.phase_margin)
            .calculated()
            .display("deg")
            .describe(
                "Outer-loop phase margin on the controller's model, with its filters and delays",
            ),
    ]);
    v
});

impl SeaImpedanceController {
    fn dynamics(&self) -> LoopDynamics {
        let t = self.timing;
        LoopDynamics {
            velocity_filter_hz: Some(t.velocity_filter_frequency),
            torque_derivative_filter_hz: Some(t.torque_derivative_filter_frequency),
            torque_delay: t.torque_feedback_delay,
            stiffness_delay: t.stiffness_feedback_delay,
            damping_delay: t.damping_feedback_delay,
        }
    }

    fn chosen_gains(&self) -> Result<Gains, ModelError> {
        if self.gain_mode == MANUAL {
            return Ok(self.manual);
        }
        // Rules between parameters: f_n must admit positive gains for the
        // model, and GS must keep them finite. The messages name both sides.
        let m = &self.model;
        let g = critically_damped_gains(m, self.natural_frequency)
            .map_err(|e| {
                ModelError::new(format!(
                    "parameter natural_frequency: {e}, for the model motor_inertia = {}, \
                     motor_damping = {}, spring_stiffness = {}, joint_inertia = {}, \
                     joint_damping = {}, current_gain = {}",
                    m.motor_inertia,
                    m.motor_damping,
                    m.spring_stiffness,
                    m.joint_inertia,
                    m.joint_damping,
                    m.current_gain
                ))
            })?
            .scaled(self.gain_scale);
        if ![g.k_q, g.b_q, g.k_t, g.b_t].iter().all(|x| x.is_finite()) {
            return Err(ModelError::new(format!(
                "parameter gain_scale = {}: the critically damped gains at natural_frequency = {} Hz \
                 scaled by it overflow ({g:?})",
                self.gain_scale, self.natural_frequency
            )));
        }
        Ok(g)
    }
}

impl FmuModel for SeaImpedanceController {
    const GUID: &str = super::guids::SEA_IMPEDANCE_CONTROLLER;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = "SeaImpedanceController";
    const DESCRIPTION: &'static str =
        "Cascaded impedance and torque controller of a series elastic actuator with critically damped gains (seed 002)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.5,
        tolerance: 1e-6,
        step_size: 1e-4,
    };

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn documentation() -> Documentation {
        Documentation {
            body_html: include_str!("sea_impedance_controller.html"),
            references: &[
                "Y. Zhao, N. Paine, L. Sentis, \"Feedback parameter selection for impedance control of series \
                 elastic actuators\", IEEE-RAS Humanoids 2014 (seed 002).",
            ],
        }
    }

    /// Every parameter's range is declared (and so enforced at
    /// fmi2SetReal / fmi2SetInteger); what is left are the rules between
    /// parameters of [`Self::chosen_gains`]: critically damped gains that
    /// are all positive must exist at natural_frequency for the model, and
    /// stay finite once scaled by gain_scale.
    fn validate(&self) -> Result<(), ModelError> {
        self.chosen_gains().map(|_| ())
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.gains = self.chosen_gains()?;
        let lp = SeaLoop::new(self.model, self.gains, self.dynamics());
        self.phase_margin = lp.phase_margin_deg().to_radians();
        self.law = ImpedanceController::new(self.gains, self.model.current_gain, self.timing);
        let u = self.u;
        self.out = self.law.peek(
            0.0,
            u.joint_angle_reference,
            u.joint_angle_measured,
            u.spring_torque_measured,
        );
        Ok(())
    }

    fn do_step(&mut self, time: f64, _step: f64) -> Result<(), ModelError> {
        let u = self.u;
        self.out = self.law.update(
            time,
            u.joint_angle_reference,
            u.joint_angle_measured,
            u.spring_torque_measured,
        );
        Ok(())
    }
}
