//! SeaPlant's added effects, off at their defaults (docs/model-reference.md,
//! SeaPlant: added effects): a current limit, motor-side Stribeck friction
//! in joint coordinates (the shared curve of [`crate::physics::friction`])
//! and a damper b_k in parallel with the spring. The transmitted torque
//! k (q_m - q_j) + b_k (q_m' - q_j') acts on the joint and, opposite, on the
//! motor; the spring torque a deflection sensor reads stays k (q_m - q_j).
//!
//! Without friction the plant stays linear and keeps its exact step; with
//! friction it is integrated by Dormand–Prince 5(4).

use serde::{Deserialize, Serialize};

use super::friction::Stribeck;
use super::sea::{Inputs, Parameters, State, JOINT_VELOCITY, MOTOR_VELOCITY};
use crate::solver::Tolerances;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Effects {
    /// I_max [A]: motor_current is clamped to +-I_max; 0 = none.
    pub current_limit: f64,
    /// Coulomb friction torque at the motor, joint coordinates [N.m]; 0 = none.
    pub coulomb_friction: f64,
    /// Breakaway (static) friction torque >= coulomb_friction [N.m].
    pub breakaway_friction: f64,
    /// Motor velocity of the breakaway torque, joint coordinates [rad/s].
    pub breakaway_velocity: f64,
    /// b_k [N.m.s/rad], in parallel with the spring; 0 = none.
    pub spring_damping: f64,
}

impl Default for Effects {
    fn default() -> Self {
        Self::NONE
    }
}

/// The integrator's settings with friction: relative 1e-9; absolute per
/// state (motor angle, motor velocity, joint angle, joint velocity).
pub const FRICTION_TOLERANCES: Tolerances<4> = Tolerances {
    rtol: 1e-9,
    atol: [1e-12, 1e-10, 1e-12, 1e-10],
    max_step: 1e-3,
    max_steps: 2_000_000,
};

impl Effects {
    /// Every effect off: the plant of seed 002.
    pub const NONE: Effects = Effects {
        current_limit: 0.0,
        coulomb_friction: 0.0,
        breakaway_friction: 0.0,
        breakaway_velocity: 0.01,
        spring_damping: 0.0,
    };

    pub fn has_friction(&self) -> bool {
        self.coulomb_friction > 0.0 || self.breakaway_friction > 0.0
    }

    /// True when the plant is that of seed 002 apart from a clamped input.
    pub fn is_linear_undamped(&self) -> bool {
        !self.has_friction() && self.spring_damping == 0.0
    }

    pub fn friction(&self) -> Stribeck {
        Stribeck {
            coulomb: self.coulomb_friction,
            breakaway: self.breakaway_friction,
            breakaway_velocity: self.breakaway_velocity,
        }
    }

    /// The current the motor gets: clamped to +-I_max when a limit is set.
    pub fn limited(&self, u: &Inputs) -> Inputs {
        if self.current_limit > 0.0 {
            Inputs {
                motor_current: u
                    .motor_current
                    .clamp(-self.current_limit, self.current_limit),
                ..*u
            }
        } else {
            *u
        }
    }

    /// The friction torque at the motor [N.m] at motor velocity w_m.
    pub fn friction_torque(&self, s: &State) -> f64 {
        if self.has_friction() {
            self.friction().force(s[MOTOR_VELOCITY])
        } else {
            0.0
        }
    }

    /// The plant's derivatives with the effects: seed 002's equations with
    /// the limited current, then the damper's torque b_k (q_m' - q_j') on
    /// the joint and opposite on the motor, and the friction on the motor.
    pub fn derivatives(&self, p: &Parameters, u: &Inputs, s: &State) -> State {
        let mut d = p.derivatives(&self.limited(u), s);
        let damper = self.spring_damping * (s[MOTOR_VELOCITY] - s[JOINT_VELOCITY]);
        d[MOTOR_VELOCITY] -= (damper + self.friction_torque(s)) / p.motor_inertia;
        d[JOINT_VELOCITY] += damper / p.joint_inertia;
        d
    }
}

/// x(t + h) = Phi x(t) + Gamma u of the damped linear plant (no friction).
pub type DampedStepMap = crate::solver::zoh::StepMap<(Parameters, Effects), 4, 2>;

/// The exact zero-order-hold map with the spring damper, A and B read off
/// [`Effects::derivatives`] column by column (linear without friction), so
/// the equations are written once.
pub fn damped_step_map(p: &Parameters, e: &Effects, h: f64) -> DampedStepMap {
    let unlimited = Effects {
        current_limit: 0.0,
        ..*e
    };
    let (a, b) = super::sea::linear_matrices(|u, x| unlimited.derivatives(p, u, x));
    DampedStepMap::new::<6>((*p, *e), h, &a, &b)
}
