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
//! acceleration term is included (a = 0: velocity term only, the SPEC
//! default), adds c N^2 (a R J_m s + R B_m + K_i K_w) s theta_l to the motor
//! equation. Worked through H(17) it replaces Psi by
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::tf::FreqResponse;
    use crate::fmi2::instance::Simulation;
    use crate::models::ElectricActuator;

    fn defaults() -> Parameters {
        Simulation::<ElectricActuator>::with_start_values().model.p
    }

    #[test]
    fn h7_equals_the_h17_equations_solved_at_each_frequency() {
        // Solve H(17) as a 2x2 linear system in (theta_m, theta_l) at s.
        let p = defaults();
        let g = torque_per_voltage(&p, Compensation::NONE);
        let (n, kte) = (p.gear_ratio, p.transmission_stiffness);
        for w in [0.3, 10.0, 250.0, 4000.0] {
            let s = Complex::new(0.0, w);
            let bm = p.motor_damping + p.torque_constant * p.back_emf_constant / p.resistance;
            // [a11 a12; a21 a22] [th_m; th_l] = [K_i/R V; 0], V = 1
            let a11 = s * s * p.motor_inertia + s * bm + kte / (n * n);
            let a12 = Complex::new(-kte / n, 0.0);
            let a21 = Complex::new(-kte / n, 0.0);
            let a22 = s * s * p.load_inertia + s * p.load_damping + kte;
            let det = a11 * a22 - a12 * a21;
            let rhs = p.torque_constant / p.resistance;
            let th_m = a22 * rhs / det;
            let th_l = -a21 * rhs / det;
            let t_l = (th_m / n - th_l) * kte;
            assert!((g.eval(s) - t_l).norm() < 1e-10 * t_l.norm(), "w {w}");
        }
    }

    #[test]
    fn exact_compensation_cancels_the_load_pole() {
        let p = defaults();
        let full = denominator(&p, Compensation::EXACT);
        assert!(full.eval_real(load_zero(&p)).abs() < 1e-9 * full.coeff(0).abs().max(1.0));
        let reduced = torque_per_voltage(&p, Compensation::EXACT);
        let cubic = Tf::new(
            load(&p).scale(p.torque_constant * p.transmission_stiffness * p.gear_ratio),
            full,
        );
        for w in [1.0, 100.0, 1000.0] {
            let s = Complex::new(0.0, w);
            assert!((reduced.eval(s) - cubic.eval(s)).norm() < 1e-9 * reduced.eval(s).norm());
        }
        // No load parameter left in the reduced form.
        let mut q = p;
        q.load_inertia = 7.0;
        q.load_damping = 0.2;
        assert_eq!(torque_per_voltage(&q, Compensation::EXACT), reduced);
    }

    #[test]
    fn load_velocity_is_torque_over_the_load_impedance() {
        let p = defaults();
        let t = torque_per_voltage(&p, Compensation::NONE);
        let w = load_velocity_per_voltage(&p, Compensation::NONE);
        assert_eq!(t.den, w.den);
        for x in [0.5, 50.0, 5000.0] {
            let s = Complex::new(0.0, x);
            let z = s * p.load_inertia + p.load_damping;
            assert!((w.eval(s) * z - t.eval(s)).norm() < 1e-12 * t.eval(s).norm());
        }
    }

    #[test]
    fn compensation_gains_match_h11() {
        let p = defaults();
        let (kv, ka) = compensation_gains(&p);
        // Defaults: N R / K_i = 1000; K_i K_w / R + B_m = 0.0101; J_m = 4e-5.
        assert!((kv - 10.1).abs() < 1e-12 && (ka - 0.04).abs() < 1e-15);
    }

    #[test]
    fn fig8_ordering_under_and_over() {
        let p = defaults();
        for c in [0.5, 0.8, 0.95] {
            let f = fig8_poles(
                &p,
                Compensation {
                    gain: c,
                    acceleration: true,
                },
            );
            assert_eq!(f.placement, Placement::BothLeft, "c = {c}: {:?}", f.poles);
        }
        for c in [1.05, 1.2, 1.5] {
            let f = fig8_poles(
                &p,
                Compensation {
                    gain: c,
                    acceleration: true,
                },
            );
            assert_eq!(
                f.placement,
                Placement::OneEachSide,
                "c = {c}: {:?}",
                f.poles
            );
        }
        assert_eq!(
            fig8_poles(&p, Compensation::EXACT).placement,
            Placement::Cancelled
        );
    }
}
