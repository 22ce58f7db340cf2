//! A joint load for a drive's shaft port (docs/model-reference.md, section
//! RotationalLoad):
//!
//! J theta'' = tau + tau_ext - B theta' - K (theta - theta_0) - G sin(theta - theta_down)
//!
//! Without gravity (G = 0) it is linear and time invariant in
//! z = theta - theta_0, so with the inputs held over a step the exact
//! zero-order-hold map applies, as for LoadMass. With gravity the
//! pendulum term is integrated by Dormand–Prince 5(4) at tight tolerances
//! ([`GRAVITY_TOLERANCES`]).

use nalgebra::{Matrix2, Vector1, Vector2};
use serde::{Deserialize, Serialize};

use crate::solver::{zoh, Tolerances};

/// Parameters, SI units; names as in docs/model-reference.md (RotationalLoad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Moment of inertia J [kg.m2].
    pub inertia: f64,
    /// Viscous damping B [N.m.s/rad].
    pub damping: f64,
    /// Spring stiffness K [N.m/rad] towards `angle_start`.
    pub stiffness: f64,
    /// theta_0: initial angle and the spring's rest angle [rad].
    pub angle_start: f64,
    /// G = m g l [N.m]: the largest gravity torque (0 = none).
    pub gravity_torque: f64,
    /// The angle at which gravity pulls the load straight down [rad]
    /// (the pendulum's stable rest).
    pub angle_down: f64,
}

impl Default for Parameters {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Inputs held over a communication step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Torque of the shaft port tau [N.m], positive accelerates theta positively.
    pub torque: f64,
    /// Any other external torque tau_ext [N.m], same sign convention.
    pub external_torque: f64,
}

impl Inputs {
    /// Both torques act alike, so the step map has one input.
    fn total(&self) -> f64 {
        self.torque + self.external_torque
    }
}

/// State: angle theta [rad] and angular velocity omega [rad/s].
pub type State = [f64; 2];
pub const ANGLE: usize = 0;
pub const VELOCITY: usize = 1;

/// The integrator's settings with gravity: relative 1e-10, absolute 1e-12
/// rad and rad/s, so the pendulum's error stays far below any master's
/// tolerance (tests/rotational_load.rs measures it against scipy).
pub const GRAVITY_TOLERANCES: Tolerances<2> = Tolerances {
    rtol: 1e-10,
    atol: [1e-12, 1e-12],
    max_step: 1e-3,
    max_steps: 2_000_000,
};

impl Parameters {
    /// 1 kg.m2, 1 N.m.s/rad, no spring, no gravity, starting at 0.
    pub const DEFAULT: Parameters = Parameters {
        inertia: 1.0,
        damping: 1.0,
        stiffness: 0.0,
        angle_start: 0.0,
        gravity_torque: 0.0,
        angle_down: 0.0,
    };

    /// At rest at theta_0.
    pub fn initial_state(&self) -> State {
        [self.angle_start, 0.0]
    }

    /// True while the load is linear (no gravity): the exact step applies.
    pub fn is_linear(&self) -> bool {
        self.gravity_torque == 0.0
    }

    /// theta'' at the state and inputs (the `angular_acceleration` output).
    pub fn acceleration(&self, u: &Inputs, s: &State) -> f64 {
        let gravity = if self.is_linear() {
            0.0
        } else {
            self.gravity_torque * (s[ANGLE] - self.angle_down).sin()
        };
        (u.total()
            - self.damping * s[VELOCITY]
            - self.stiffness * (s[ANGLE] - self.angle_start)
            - gravity)
            / self.inertia
    }

    /// [theta', omega'] for the integrator.
    pub fn derivatives(&self, u: &Inputs, s: &State) -> State {
        [s[VELOCITY], self.acceleration(u, s)]
    }

    /// The exact zero-order-hold map over a step of `h` seconds without
    /// gravity, in z = theta - theta_0 and omega: A = [0 1; -K/J -B/J],
    /// b = [0; 1/J].
    pub fn step_map(&self, h: f64) -> StepMap {
        let a = Matrix2::new(
            0.0,
            1.0,
            -self.stiffness / self.inertia,
            -self.damping / self.inertia,
        );
        let b = Vector2::new(0.0, 1.0 / self.inertia);
        StepMap::new::<3>(*self, h, &a, &b)
    }
}

/// [z, omega](t + h) = Phi [z, omega](t) + Gamma u for one parameter set and step.
pub type StepMap = zoh::StepMap<Parameters, 2, 1>;

/// One exact step without gravity, inputs held.
pub fn advance(map: &StepMap, p: &Parameters, s: &State, u: &Inputs) -> State {
    let theta_0 = p.angle_start;
    let z = Vector2::new(s[ANGLE] - theta_0, s[VELOCITY]);
    let next = map.advance(&z, &Vector1::new(u.total()));
    [theta_0 + next[0], next[1]]
}
