//! Voltage-to-load-torque dynamics of the DC motor and harmonic drive,
//! seed 000 (Boaventura et al.) H(7), H(11), H(17) and Fig. 8, with the
//! constants of [`crate::physics::electric::Parameters`].
//!
//! From H(17) with I = (V - K_w w_m)/R (electrical dynamics neglected):
//!
//! ```text
//!  T_l              K_i K_te N (J_l s + B_l)
//! ----- = ------------------------------------------------------------   H(7)
//!  V_m    Psi N^2 (R (J_m s + B_m) + K_i K_w) + R K_te (J_l s + B_l)
//!
//! Psi = J_l s^2 + B_l s + K_te
//! ```
//!
//! Load motion compensation, H(11): the voltage
//! V_vc = c (N R / K_i) (a J_m s + K_i K_w / R + B_m) w_l, with gain c
//! (1 nominal, < 1 under-, > 1 over-compensated) and a = 1 when the
//! acceleration term is included (a = 0: velocity term only, the
//! ElectricTorqueController default), adds
//! c N^2 (a R J_m s + R B_m + K_i K_w) s theta_l to the motor equation.
//! Worked through H(17) it replaces Psi by
//! Psi - c K_te (a R J_m s + R B_m + K_i K_w) / (R J_m s + R B_m + K_i K_w):
//!
//! ```text
//! den_c = N^2 (R (J_m s + B_m) + K_i K_w) Psi
//!       - c N^2 K_te (a R J_m s + R B_m + K_i K_w) + R K_te (J_l s + B_l)
//! ```
//!
//! At c = 1, a = 1 this is "K_te removed from Psi": den = (J_l s + B_l)
//! (N^2 s (R (J_m s + B_m) + K_i K_w) + R K_te), the load pole cancels the
//! load zero and
//! T_l / V_m = K_i K_te N / (N^2 s (R (J_m s + B_m) + K_i K_w) + R K_te),
//! a second-order system of motor and transmission only.
//!
//! Fig. 8: the open-loop poles (roots of den_c) against the load zero
//! -B_l / J_l as c varies. The two dominant poles are the two of smallest
//! modulus (a complex pair counts as two); under-compensation leaves both
//! left of the zero, over-compensation moves the slow real pole to its
//! right while the other stays left.

use crate::analysis::poly::Poly;
use crate::analysis::tf::Tf;
use crate::physics::electric::Parameters;
use nalgebra::Complex;

/// Load motion compensation applied by the controller, H(11).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Compensation {
    /// c: 0 = off, 1 = nominal.
    pub gain: f64,
    /// Include the J_m s (acceleration) term of H(11).
    pub acceleration: bool,
}

impl Compensation {
    /// No compensation: plain H(7).
    pub const NONE: Compensation = Compensation {
        gain: 0.0,
        acceleration: false,
    };
    /// Nominal H(11) with the acceleration term: exact cancellation.
    pub const EXACT: Compensation = Compensation {
        gain: 1.0,
        acceleration: true,
    };

    /// Gain `c`, velocity term only (the controller's default law).
    pub fn velocity_only(c: f64) -> Self {
        Compensation {
            gain: c,
            acceleration: false,
        }
    }
}

/// Psi = J_l s^2 + B_l s + K_te.
pub fn psi(p: &Parameters) -> Poly {
    Poly::new(vec![
        p.transmission_stiffness,
        p.load_damping,
        p.load_inertia,
    ])
}

/// R (J_m s + B_m) + K_i K_w.
fn motor(p: &Parameters) -> Poly {
    Poly::new(vec![
        p.resistance * p.motor_damping + p.torque_constant * p.back_emf_constant,
        p.resistance * p.motor_inertia,
    ])
}

/// J_l s + B_l: its root -B_l / J_l is the load zero.
fn load(p: &Parameters) -> Poly {
    Poly::new(vec![p.load_damping, p.load_inertia])
}

/// The load zero -B_l / J_l [rad/s].
pub fn load_zero(p: &Parameters) -> f64 {
    -p.load_damping / p.load_inertia
}

/// Denominator den_c of the module doc (cubic, not reduced).
pub fn denominator(p: &Parameters, comp: Compensation) -> Poly {
    let (n2, kte, r) = (p.gear_ratio.powi(2), p.transmission_stiffness, p.resistance);
    let a = if comp.acceleration { 1.0 } else { 0.0 };
    let fed_back = Poly::new(vec![
        r * p.motor_damping + p.torque_constant * p.back_emf_constant,
        a * r * p.motor_inertia,
    ]);
    &(&(&motor(p) * &psi(p)).scale(n2) + &load(p).scale(r * kte))
        - &fed_back.scale(comp.gain * n2 * kte)
}

/// T_l / V_m: H(7) with compensation `comp`; the nominal exact law returns
/// the reduced second-order form (load pole and zero cancelled algebraically).
pub fn torque_per_voltage(p: &Parameters, comp: Compensation) -> Tf {
    let (n, kte, r) = (p.gear_ratio, p.transmission_stiffness, p.resistance);
    let k = p.torque_constant * kte * n;
    if comp == Compensation::EXACT {
        let den = &(&Poly::s() * &motor(p)).scale(n * n) + &Poly::constant(r * kte);
        return Tf::new(Poly::constant(k), den);
    }
    Tf::new(load(p).scale(k), denominator(p, comp))
}

/// Voltage to load velocity w_l / V_m = K_i K_te N / den_c, over the same
/// denominator as [`torque_per_voltage`] (w_l = T_l / (J_l s + B_l)).
/// Not defined for the exact law, where the load factor has been cancelled.
pub fn load_velocity_per_voltage(p: &Parameters, comp: Compensation) -> Tf {
    assert!(
        comp != Compensation::EXACT,
        "the load velocity is not observable in the cancelled form"
    );
    let k = p.torque_constant * p.transmission_stiffness * p.gear_ratio;
    Tf::new(Poly::constant(k), denominator(p, comp))
}

/// Gains of the compensation voltage H(11): (velocity gain
/// (N R / K_i)(K_i K_w / R + B_m) [V.s/rad], acceleration gain N R J_m / K_i [V.s2/rad]).
pub fn compensation_gains(p: &Parameters) -> (f64, f64) {
    let k = p.gear_ratio * p.resistance / p.torque_constant;
    (
        k * (p.torque_constant * p.back_emf_constant / p.resistance + p.motor_damping),
        k * p.motor_inertia,
    )
}

/// Where the two dominant poles lie relative to the load zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Placement {
    /// Both strictly left of the zero (under-compensation).
    BothLeft,
    /// One left, one right (over-compensation).
    OneEachSide,
    /// Both right of the zero.
    BothRight,
    /// A pole sits on the zero (within 1e-6 relative): nominal, cancelled.
    Cancelled,
}

/// Open-loop pole data of Fig. 8 for one compensation.
#[derive(Clone, Debug, PartialEq)]
pub struct Fig8Poles {
    pub compensation: Compensation,
    /// Load zero -B_l / J_l [rad/s].
    pub zero: f64,
    /// All open-loop poles, by increasing modulus.
    pub poles: Vec<Complex<f64>>,
    /// The two of smallest modulus.
    pub dominant: [Complex<f64>; 2],
    pub placement: Placement,
}

/// Fig. 8 data: poles of den_c and their placement around the load zero.
pub fn fig8_poles(p: &Parameters, comp: Compensation) -> Fig8Poles {
    let zero = load_zero(p);
    let mut poles = denominator(p, comp).roots();
    poles.sort_by(|a, b| a.norm().total_cmp(&b.norm()).then(a.im.total_cmp(&b.im)));
    let dominant = [poles[0], poles[1]];
    let tol = 1e-6 * zero.abs().max(1e-12);
    let placement = if dominant.iter().any(|q| (q - zero).norm() < tol) {
        Placement::Cancelled
    } else {
        match dominant.iter().filter(|q| q.re < zero).count() {
            2 => Placement::BothLeft,
            1 => Placement::OneEachSide,
            _ => Placement::BothRight,
        }
    };
    Fig8Poles {
        compensation: comp,
        zero,
        poles,
        dominant,
        placement,
    }
}
