//! A one-degree-of-freedom mass on a spring and damper, driven by the force
//! of a rod port (docs/model-reference.md, section LoadMass):
//!
//! M x'' = F + F_ext - B x' - K (x - x_0)
//!
//! Linear and time invariant in z = x - x_0, so with the inputs held over
//! a step its exact solution is [z, v](t + h) = Phi [z, v](t) + Gamma u,
//! u = F + F_ext, with Phi = e^(A h) and Gamma = int_0^h e^(A s) ds B
//! (zero-order hold), as for the SEA plant.

use nalgebra::{Matrix2, Vector1, Vector2};

use crate::solver::zoh;
use serde::{Deserialize, Serialize};

/// Parameters, SI units; names as in docs/model-reference.md (LoadMass).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Moving mass M [kg].
    pub mass: f64,
    /// Viscous damping B [N.s/m].
    pub damping: f64,
    /// Spring stiffness K [N/m] towards `position_start`.
    pub stiffness: f64,
    /// x_0: initial position and the spring's rest position [m].
    pub position_start: f64,
}

impl Default for Parameters {
    /// [`Parameters::HYQ_LOAD`].
    fn default() -> Self {
        Self::HYQ_LOAD
    }
}

/// Inputs held over a communication step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Force of the rod port F [N], positive accelerates x positively.
    pub force: f64,
    /// Any other external force F_ext [N], same sign convention.
    pub external_force: f64,
}

impl Inputs {
    /// Both forces act on the mass alike, so the step map has one input.
    fn total(&self) -> f64 {
        self.force + self.external_force
    }
}

/// State: position x [m] and velocity v [m/s].
pub type State = [f64; 2];
pub const POSITION: usize = 0;
pub const VELOCITY: usize = 1;

impl Parameters {
    /// HydraulicActuator's load of seed 000 Fig. 5: 50 kg, 700 N.s/m, no
    /// spring, starting at 40 mm (its position_start). The FMU's
    /// declaration takes its start values from here.
    pub const HYQ_LOAD: Parameters = Parameters {
        mass: 50.0,
        damping: 700.0,
        stiffness: 0.0,
        position_start: 0.04,
    };

    /// At rest at x_0.
    pub fn initial_state(&self) -> State {
        [self.position_start, 0.0]
    }

    /// x'' at the state and inputs (the `acceleration` output).
    pub fn acceleration(&self, u: &Inputs, s: &State) -> f64 {
        (u.total()
            - self.damping * s[VELOCITY]
            - self.stiffness * (s[POSITION] - self.position_start))
            / self.mass
    }

    /// The exact zero-order-hold map over a step of `h` seconds, in
    /// z = x - x_0 and v: A = [0 1; -K/M -B/M], b = [0; 1/M]. A is nilpotent
    /// for K = B = 0 and the exponential is still exact there.
    pub fn step_map(&self, h: f64) -> StepMap {
        let a = Matrix2::new(
            0.0,
            1.0,
            -self.stiffness / self.mass,
            -self.damping / self.mass,
        );
        let b = Vector2::new(0.0, 1.0 / self.mass);
        StepMap::new::<3>(*self, h, &a, &b)
    }
}

/// [z, v](t + h) = Phi [z, v](t) + Gamma u for one parameter set and step.
pub type StepMap = zoh::StepMap<Parameters, 2, 1>;

/// One step of the map with the inputs held.
pub fn advance(map: &StepMap, p: &Parameters, s: &State, u: &Inputs) -> State {
    let x_0 = p.position_start;
    let z = Vector2::new(s[POSITION] - x_0, s[VELOCITY]);
    let next = map.advance(&z, &Vector1::new(u.total()));
    [x_0 + next[0], next[1]]
}
