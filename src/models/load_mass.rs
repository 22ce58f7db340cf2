//! The LoadMass FMU: declaration of its variables and the exact
//! zero-order-hold step of `physics::load_mass` over one communication step.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::fmi2::{DefaultExperiment, Documentation, FmuModel, ModelError, Provenance, Variable};
use crate::physics::load_mass::{self, Inputs, Parameters, State, StepMap};
use crate::units::*;
use crate::{real_out, real_var};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct LoadMass {
    pub p: Parameters,
    pub u: Inputs,
    pub s: State,
    /// Phi and Gamma of the last step size: a pure function of the
    /// parameters and the step, rebuilt (bitwise the same) after a restore
    /// instead of being serialised.
    #[serde(skip)]
    step_map: Option<StepMap>,
}

type L = LoadMass;

const START: Parameters = Parameters::HYQ_LOAD;

static VARIABLES: LazyLock<Vec<Variable<L>>> = LazyLock::new(|| {
    vec![
        // Inputs
        real_var!(L, "force", 0, NEWTON, u.force)
            .input(0.0)
            .describe("Force F of the rod port on the mass (HydraulicCylinder.force), positive accelerates x positively"),
        real_var!(L, "external_force", 1, NEWTON, u.external_force)
            .input(0.0)
            .describe("Any other external force F_ext on the mass (gravity, contact), positive accelerates x positively"),
        // Outputs
        real_out!(L, "position", 10, METRE, |m: &L| m.s[load_mass::POSITION])
            .output()
            .display("mm")
            .describe("Position x of the mass (HydraulicCylinder.rod_position)"),
        real_out!(L, "velocity", 11, METRE_PER_SECOND, |m: &L| m.s
            [load_mass::VELOCITY])
        .output()
        .describe("Velocity v = x' of the mass (HydraulicCylinder.rod_velocity)"),
        real_out!(L, "acceleration", 12, METRE_PER_SECOND_SQUARED, |m: &L| m
            .p
            .acceleration(&m.u, &m.s))
        .output()
        .feedthrough(&["force", "external_force"])
        .describe("Acceleration x'' = (F + F_ext - B v - K (x - x_0)) / M at the current inputs"),
        // Parameters
        real_var!(L, "mass", 100, KILOGRAM, p.mass)
            .parameter(START.mass)
            .positive()
            .describe("Moving mass M (seed 000 Fig. 5: 50 kg, as HydraulicActuator's load_mass)"),
        real_var!(L, "damping", 101, NEWTON_SECOND_PER_METRE, p.damping)
            .parameter(START.damping)
            .non_negative()
            .describe("Viscous damping B (as HydraulicActuator's load_damping)"),
        real_var!(L, "stiffness", 102, NEWTON_PER_METRE, p.stiffness)
            .parameter(START.stiffness)
            .display("N/mm")
            .non_negative()
            .describe("Spring stiffness K towards position_start; 0 = no spring"),
        real_var!(L, "position_start", 103, METRE, p.position_start)
            .parameter(START.position_start)
            .display("mm")
            .describe("Initial position x_0, also the spring's rest position; the mass starts at rest"),
    ]
});

impl FmuModel for LoadMass {
    const GUID: &str = super::guids::LOAD_MASS;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = "LoadMass";
    const DESCRIPTION: &'static str =
        "One-degree-of-freedom mass with spring and damper for a cylinder's rod port, integrated exactly";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.3,
        tolerance: 1e-7,
        step_size: 1e-4,
    };

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn documentation() -> Documentation {
        Documentation {
            body_html: include_str!("load_mass.html"),
            references: &[
                super::hydraulic_actuator::SEED_000,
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
        Ok(())
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.s = self.p.initial_state();
        self.step_map = None;
        Ok(())
    }

    fn do_step(&mut self, _time: f64, step: f64) -> Result<(), ModelError> {
        let map = StepMap::cached(&mut self.step_map, &self.p, step, || self.p.step_map(step));
        let next = load_mass::advance(map, &self.p, &self.s, &self.u);
        if !next.iter().all(|x| x.is_finite()) {
            return Err(ModelError::new(format!(
                "state not finite after a step of {step} s (inputs F = {} N, F_ext = {} N)",
                self.u.force, self.u.external_force
            )));
        }
        self.s = next;
        Ok(())
    }
}
