//! The RotationalLoad FMU: declaration of its variables and one
//! communication step of `physics::rotational_load`: the exact
//! zero-order-hold map without gravity, Dormand–Prince 5(4) with it.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::fmi2::{DefaultExperiment, Documentation, FmuModel, ModelError, Provenance, Variable};
use crate::physics::rotational_load::{
    self, Inputs, Parameters, State, StepMap, GRAVITY_TOLERANCES,
};
use crate::solver::{self, StepControl};
use crate::units::*;
use crate::{real_out, real_var};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct RotationalLoad {
    pub p: Parameters,
    pub u: Inputs,
    pub s: State,
    /// The integrator's step-size state with gravity (part of the FMU
    /// state, so a restored instance continues bitwise the same).
    pub solver: StepControl,
    /// Phi and Gamma of the last step size without gravity: a pure
    /// function of the parameters and the step, rebuilt (bitwise the same)
    /// after a restore instead of being serialised.
    #[serde(skip)]
    step_map: Option<StepMap>,
}

type R = RotationalLoad;

const START: Parameters = Parameters::DEFAULT;

static VARIABLES: LazyLock<Vec<Variable<R>>> = LazyLock::new(|| {
    vec![
        // Inputs
        real_var!(R, "torque", 0, NEWTON_METRE, u.torque)
            .input(0.0)
            .describe("Torque tau of the shaft port on the load (ElectricDrive.torque), positive accelerates theta positively"),
        real_var!(R, "external_torque", 1, NEWTON_METRE, u.external_torque)
            .input(0.0)
            .describe("Any other external torque tau_ext on the load (contact, a payload), positive accelerates theta positively"),
        // Outputs
        real_out!(R, "angle", 10, RADIAN, |m: &R| m.s[rotational_load::ANGLE])
            .output()
            .display("deg")
            .describe("Load angle theta (ElectricDrive.shaft_angle)"),
        real_out!(R, "angular_velocity", 11, RADIAN_PER_SECOND, |m: &R| m.s
            [rotational_load::VELOCITY])
        .output()
        .display("deg/s")
        .describe("Load angular velocity omega = theta' (ElectricDrive.shaft_velocity)"),
        real_out!(R, "angular_acceleration", 12, RADIAN_PER_SECOND_SQUARED, |m: &R| m
            .p
            .acceleration(&m.u, &m.s))
        .output()
        .feedthrough(&["torque", "external_torque"])
        .describe("Angular acceleration theta'' = (tau + tau_ext - B omega - K (theta - theta_0) - G sin(theta - theta_down)) / J at the current inputs"),
        // Parameters
        real_var!(R, "inertia", 100, KILOGRAM_SQUARE_METRE, p.inertia)
            .parameter(START.inertia)
            .positive()
            .describe("Moment of inertia J of the load about the joint axis"),
        real_var!(R, "damping", 101, NEWTON_METRE_SECOND_PER_RADIAN, p.damping)
            .parameter(START.damping)
            .non_negative()
            .describe("Viscous damping B"),
        real_var!(R, "stiffness", 102, NEWTON_METRE_PER_RADIAN, p.stiffness)
            .parameter(START.stiffness)
            .non_negative()
            .describe("Spring stiffness K towards angle_start; 0 = no spring"),
        real_var!(R, "angle_start", 103, RADIAN, p.angle_start)
            .parameter(START.angle_start)
            .display("deg")
            .describe("Initial angle theta_0, also the spring's rest angle; the load starts at rest"),
        real_var!(R, "gravity_torque", 104, NEWTON_METRE, p.gravity_torque)
            .parameter(START.gravity_torque)
            .non_negative()
            .describe("Largest gravity torque G = m g l (pendulum: mass m at distance l from the axis); 0 = no gravity, and the step is exact"),
        real_var!(R, "angle_down", 105, RADIAN, p.angle_down)
            .parameter(START.angle_down)
            .display("deg")
            .describe("Angle theta_down at which gravity pulls the load straight down (its stable rest with no spring)"),
    ]
});

impl FmuModel for RotationalLoad {
    const GUID: &str = super::guids::ROTATIONAL_LOAD;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = "RotationalLoad";
    const DESCRIPTION: &'static str =
        "Rotational joint load (inertia, damping, spring, gravity) for a drive's shaft port";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.3,
        tolerance: 1e-10,
        step_size: 1e-4,
    };

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn documentation() -> Documentation {
        Documentation {
            body_html: include_str!("rotational_load.html"),
            references: &[
                "C. F. Van Loan, \"Computing integrals involving the matrix exponential\", IEEE Transactions on \
                 Automatic Control 23(3), 1978.",
                "E. Hairer, S. P. Nørsett, G. Wanner, Solving Ordinary Differential Equations I, Springer, 1993 (Dormand–Prince 5(4)).",
            ],
        }
    }

    /// Every parameter's range is declared (and so enforced at
    /// fmi2SetReal); no rule ties parameters together.
    fn validate(&self) -> Result<(), ModelError> {
        Ok(())
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.s = self.p.initial_state();
        self.solver = StepControl::default();
        self.step_map = None;
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        let next = if self.p.is_linear() {
            let map = StepMap::cached(&mut self.step_map, &self.p, step, || self.p.step_map(step));
            rotational_load::advance(map, &self.p, &self.s, &self.u)
        } else {
            let (p, u) = (&self.p, &self.u);
            let mut s = self.s;
            let mut control = self.solver;
            solver::integrate(
                |_, s| p.derivatives(u, s),
                |_| {},
                time,
                time + step,
                &mut s,
                &mut control,
                &GRAVITY_TOLERANCES,
            )
            .map_err(|e| ModelError::new(e.to_string()))?;
            self.solver = control;
            s
        };
        if !next.iter().all(|x| x.is_finite()) {
            return Err(ModelError::new(format!(
                "state not finite after a step of {step} s (inputs tau = {} N.m, tau_ext = {} N.m)",
                self.u.torque, self.u.external_torque
            )));
        }
        self.s = next;
        Ok(())
    }
}
