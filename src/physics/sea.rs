//! Series elastic actuator plant in joint coordinates (UT-SEA).
//!
//! Seed 002 (Zhao, Paine, Sentis, "Feedback parameter selection for
//! impedance control of series elastic actuators") eqs. S(1)-(8), and
//! docs/model-reference.md, section SeaPlant. Symbols follow the paper; the motor
//! inertia and damping are reflected through the gear (times N^2):
//!
//! * spring, S(1):           tau_k = k (q_m - q_j)
//! * joint, S(2) + tau_ext:  I_j q_j'' + b_j q_j' = tau_k + tau_ext
//! * motor, S(5), S(8):      I_m q_m'' + b_m q_m' + tau_k = beta i_m,  beta = eta N k_tau
//!
//! The plant is linear and time invariant, x' = A x + B u, so with the
//! inputs held over a step its exact solution is x(t + h) = Phi x(t) + Gamma u
//! with Phi = e^(A h), Gamma = int_0^h e^(A s) ds B (zero-order hold).

use nalgebra::{SMatrix, SVector};

use crate::solver::zoh;
use serde::{Deserialize, Serialize};

/// Parameters, SI units; names as in docs/model-reference.md (SeaPlant).
/// The same struct is the SEA model that the controller's gains are
/// designed and analysed on; gain design ignores the two start angles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Motor inertia I_m reflected to the joint (times N^2) [kg.m2].
    pub motor_inertia: f64,
    /// Motor damping b_m reflected to the joint (times N^2) [N.m.s/rad].
    pub motor_damping: f64,
    /// Spring stiffness k [N.m/rad].
    pub spring_stiffness: f64,
    /// Joint inertia I_j [kg.m2].
    pub joint_inertia: f64,
    /// Joint damping b_j [N.m.s/rad].
    pub joint_damping: f64,
    /// Current-to-joint-torque gain beta = eta N k_tau [N.m/A].
    pub current_gain: f64,
    /// Initial motor angle q_m(0) [rad].
    pub motor_angle_start: f64,
    /// Initial joint angle q_j(0) [rad].
    pub joint_angle_start: f64,
}

impl Default for Parameters {
    /// [`Parameters::UT_SEA`].
    fn default() -> Self {
        Self::UT_SEA
    }
}

/// Inputs held over a communication step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Motor current i_m [A].
    pub motor_current: f64,
    /// External torque on the joint tau_ext [N.m], positive accelerates q_j.
    pub external_torque: f64,
}

/// State vector: motor angle and velocity, joint angle and velocity.
pub type State = [f64; 4];
pub const MOTOR_ANGLE: usize = 0;
pub const MOTOR_VELOCITY: usize = 1;
pub const JOINT_ANGLE: usize = 2;
pub const JOINT_VELOCITY: usize = 3;

impl Parameters {
    /// The UT-SEA of seed 002, starting at rest at zero: the default of
    /// SeaPlant and of SeaImpedanceController's model of it (their
    /// declarations take their start values from here).
    pub const UT_SEA: Parameters = Parameters {
        motor_inertia: 0.2223,
        motor_damping: 1.383,
        spring_stiffness: 219.0,
        joint_inertia: 0.0140,
        joint_damping: 0.0959,
        current_gain: 5.134,
        motor_angle_start: 0.0,
        joint_angle_start: 0.0,
    };

    pub fn initial_state(&self) -> State {
        [self.motor_angle_start, 0.0, self.joint_angle_start, 0.0]
    }

    /// Spring torque tau_k = k (q_m - q_j), S(1).
    pub fn spring_torque(&self, s: &State) -> f64 {
        self.spring_stiffness * (s[MOTOR_ANGLE] - s[JOINT_ANGLE])
    }

    /// Right-hand side of the equations of motion.
    pub fn derivatives(&self, u: &Inputs, s: &State) -> State {
        let [_, w_m, _, w_j] = *s;
        let tau_k = self.spring_torque(s);
        let motor_torque = self.current_gain * u.motor_current;
        let dw_m = (motor_torque - self.motor_damping * w_m - tau_k) / self.motor_inertia;
        let dw_j = (tau_k + u.external_torque - self.joint_damping * w_j) / self.joint_inertia;
        [w_m, dw_m, w_j, dw_j]
    }

    /// A and B of x' = A x + B u, read off `derivatives` column by column so
    /// the equations are written once. Exact: `derivatives` is linear and
    /// each entry is a single product or quotient of the parameters.
    pub fn state_space(&self) -> (SMatrix<f64, 4, 4>, SMatrix<f64, 4, 2>) {
        linear_matrices(|u, s| self.derivatives(u, s))
    }

    /// The exact zero-order-hold map over a step of `h` seconds.
    pub fn step_map(&self, h: f64) -> StepMap {
        let (a, b) = self.state_space();
        StepMap::new::<6>(*self, h, &a, &b)
    }
}

/// A and B of a linear right-hand side `f`, one column per unit state and
/// per unit input (motor current, external torque); shared by the plain and
/// the damped plant so both read their matrices off their own equations.
pub fn linear_matrices(
    f: impl Fn(&Inputs, &State) -> State,
) -> (SMatrix<f64, 4, 4>, SMatrix<f64, 4, 2>) {
    let zero = Inputs::default();
    let mut a = SMatrix::<f64, 4, 4>::zeros();
    for j in 0..4 {
        let mut e = [0.0; 4];
        e[j] = 1.0;
        a.set_column(j, &SVector::from(f(&zero, &e)));
    }
    let mut b = SMatrix::<f64, 4, 2>::zeros();
    let units = [
        Inputs {
            motor_current: 1.0,
            ..zero
        },
        Inputs {
            external_torque: 1.0,
            ..zero
        },
    ];
    for (j, u) in units.iter().enumerate() {
        b.set_column(j, &SVector::from(f(u, &[0.0; 4])));
    }
    (a, b)
}

/// x(t + h) = Phi x(t) + Gamma u for one parameter set and step size.
pub type StepMap = zoh::StepMap<Parameters, 4, 2>;

/// One step of the map with inputs u held.
pub fn advance(map: &StepMap, s: &State, u: &Inputs) -> State {
    advance_with(map, s, u)
}

/// One step of any map of this plant's state and inputs (the added
/// effects' damped map too).
pub fn advance_with<P: PartialEq + Copy>(
    map: &zoh::StepMap<P, 4, 2>,
    s: &State,
    u: &Inputs,
) -> State {
    let u = SVector::from([u.motor_current, u.external_torque]);
    map.advance(&SVector::from(*s), &u).into()
}
