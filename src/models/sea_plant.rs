//! The SeaPlant FMU: declaration of its variables and the exact
//! zero-order-hold step of `physics::sea` over one communication step.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::fmi2::{DefaultExperiment, Documentation, FmuModel, ModelError, Provenance, Variable};
use crate::physics::sea::{self, Inputs, Parameters, State, StepMap};
use crate::physics::sea_effects::{self, DampedStepMap, Effects, FRICTION_TOLERANCES};
use crate::solver::{self, StepControl};
use crate::units::*;
use crate::{real_out, real_var};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct SeaPlant {
    pub p: Parameters,
    pub u: Inputs,
    pub s: State,
    /// The added effects, off by default.
    pub e: Effects,
    /// The integrator's step-size state, used with friction only.
    pub solver: StepControl,
    /// Phi and Gamma of the last step size. A pure function of the
    /// parameters and the step, so it is rebuilt after a restore instead of
    /// being serialised; the rebuilt map is bitwise the same.
    #[serde(skip)]
    step_map: Option<StepMap>,
    /// The same with the spring damper (rebuilt likewise).
    #[serde(skip)]
    damped_map: Option<DampedStepMap>,
}

type S = SeaPlant;

static VARIABLES: LazyLock<Vec<Variable<S>>> = LazyLock::new(|| {
    let mut v = vec![
        // Inputs
        real_var!(S, "motor_current", 0, AMPERE, u.motor_current)
            .input(0.0)
            .describe("Motor current i_m; the motor torque in joint coordinates is beta i_m"),
        real_var!(S, "external_torque", 1, NEWTON_METRE, u.external_torque)
            .input(0.0)
            .describe("External torque tau_ext on the joint, positive accelerates q_j positively"),
        // Outputs
        real_out!(S, "spring_torque", 10, NEWTON_METRE, |m: &S| m
            .p
            .spring_torque(&m.s))
        .output()
        .describe("Spring torque tau_k = k (q_m - q_j), seed 002 S(1); the torque sensor reading"),
        real_out!(S, "joint_angle", 11, RADIAN, |m: &S| m.s[sea::JOINT_ANGLE])
            .output()
            .display("deg")
            .describe("Joint (load-side) angle q_j"),
        real_out!(S, "joint_velocity", 12, RADIAN_PER_SECOND, |m: &S| m.s
            [sea::JOINT_VELOCITY])
        .output()
        .display("deg/s")
        .describe("Joint (load-side) angular velocity q_j'"),
        real_out!(S, "motor_angle", 13, RADIAN, |m: &S| m.s[sea::MOTOR_ANGLE])
            .output()
            .display("deg")
            .describe(
                "Motor angle q_m in joint coordinates (rotor angle divided by the gear ratio N)",
            ),
        real_out!(S, "motor_velocity", 14, RADIAN_PER_SECOND, |m: &S| m.s
            [sea::MOTOR_VELOCITY])
        .output()
        .display("deg/s")
        .describe("Motor angular velocity q_m' in joint coordinates"),
    ];
    // Parameters: the SEA model, declared with SeaImpedanceController's
    // (sea_parameters.rs), then the start angles.
    v.extend(crate::sea_parameters!(S, 100, p));
    v.extend([
        real_var!(S, "motor_angle_start", 106, RADIAN, p.motor_angle_start)
            .parameter(Parameters::UT_SEA.motor_angle_start)
            .display("deg")
            .describe("Initial motor angle q_m(0); the motor starts at rest"),
        real_var!(S, "joint_angle_start", 107, RADIAN, p.joint_angle_start)
            .parameter(Parameters::UT_SEA.joint_angle_start)
            .display("deg")
            .describe("Initial joint angle q_j(0); the joint starts at rest, the spring at k (q_m(0) - q_j(0))"),
    ]);
    v.extend(effects());
    v
});

/// The added effects' parameters (docs/model-reference.md, SeaPlant:
/// added effects), each off at its default.
fn effects() -> [Variable<S>; 5] {
    let none = Effects::NONE;
    [
        real_var!(S, "current_limit", 120, AMPERE, e.current_limit)
            .parameter(none.current_limit)
            .non_negative()
            .describe("Amplifier current limit I_max: motor_current is clamped to +-I_max; 0 = none"),
        real_var!(S, "coulomb_friction", 121, NEWTON_METRE, e.coulomb_friction)
            .parameter(none.coulomb_friction)
            .non_negative()
            .describe("Coulomb friction torque T_C at the motor in joint coordinates (smooth Stribeck curve, as ElectricActuator's input-side friction); 0 = none"),
        real_var!(S, "breakaway_friction", 122, NEWTON_METRE, e.breakaway_friction)
            .parameter(none.breakaway_friction)
            .non_negative()
            .describe("Breakaway (static) friction torque T_brk >= coulomb_friction at the motor, reached at breakaway_velocity; 0 with coulomb_friction 0 = no friction"),
        real_var!(S, "breakaway_velocity", 123, RADIAN_PER_SECOND, e.breakaway_velocity)
            .parameter(none.breakaway_velocity)
            .positive()
            .display("deg/s")
            .describe("Motor velocity (joint coordinates) at which the friction peaks at breakaway_friction"),
        real_var!(S, "spring_damping", 124, NEWTON_METRE_SECOND_PER_RADIAN, e.spring_damping)
            .parameter(none.spring_damping)
            .non_negative()
            .describe("Damping b_k in parallel with the spring: k (q_m - q_j) + b_k (q_m' - q_j') acts on the joint and, opposite, on the motor; spring_torque stays k (q_m - q_j); 0 = none"),
    ]
}

impl FmuModel for SeaPlant {
    const GUID: &str = super::guids::SEA_PLANT;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = "SeaPlant";
    const DESCRIPTION: &'static str =
        "Series elastic actuator in joint coordinates: motor, spring and joint inertia (UT-SEA, seed 002)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        tolerance: 1e-7,
        step_size: 1e-4,
    };

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn documentation() -> Documentation {
        Documentation {
            body_html: include_str!("sea_plant.html"),
            references: &[
                "Y. Zhao, N. Paine, L. Sentis, \"Feedback parameter selection for impedance control of series \
                 elastic actuators\", IEEE-RAS Humanoids 2014 (seed 002).",
                "N. Paine, S. Oh, L. Sentis, \"Design and control considerations for high-performance series \
                 elastic actuators\", IEEE/ASME Transactions on Mechatronics 19(3), 2014 (UT-SEA).",
                "C. F. Van Loan, \"Computing integrals involving the matrix exponential\", IEEE Transactions on \
                 Automatic Control 23(3), 1978.",
                "A. H. Al-Mohy, N. J. Higham, \"A new scaling and squaring algorithm for the matrix exponential\", \
                 SIAM Journal on Matrix Analysis and Applications 31(3), 2009.",
            ],
        }
    }

    /// Every parameter's range is declared (and so enforced at
    /// fmi2SetReal); no rule ties parameters together.
    fn validate(&self) -> Result<(), ModelError> {
        let e = &self.e;
        if e.has_friction() && e.breakaway_friction < e.coulomb_friction {
            return Err(ModelError::parameter(
                "breakaway_friction",
                e.breakaway_friction,
                &format!("must be at least coulomb_friction = {}", e.coulomb_friction),
            ));
        }
        Ok(())
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.s = self.p.initial_state();
        self.step_map = None;
        self.damped_map = None;
        self.solver = StepControl::default();
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        let (p, e) = (self.p, self.e);
        let u = e.limited(&self.u);
        let next = if e.has_friction() {
            let mut s = self.s;
            let mut control = self.solver;
            solver::integrate(
                |_, s| e.derivatives(&p, &u, s),
                |_| {},
                time,
                time + step,
                &mut s,
                &mut control,
                &FRICTION_TOLERANCES,
            )
            .map_err(|err| ModelError::new(err.to_string()))?;
            self.solver = control;
            s
        } else if e.spring_damping > 0.0 {
            let key = (p, e);
            let map = DampedStepMap::cached(&mut self.damped_map, &key, step, || {
                sea_effects::damped_step_map(&p, &e, step)
            });
            sea::advance_with(map, &self.s, &u)
        } else {
            let map = StepMap::cached(&mut self.step_map, &p, step, || p.step_map(step));
            sea::advance(map, &self.s, &u)
        };
        if !next.iter().all(|x| x.is_finite()) {
            return Err(ModelError::new(format!(
                "state not finite after a step of {step} s (inputs i_m = {} A, tau_ext = {} N.m)",
                self.u.motor_current, self.u.external_torque
            )));
        }
        self.s = next;
        Ok(())
    }
}
