//! The generic case of seed 000 Sec. II: a velocity source driving a load
//! (mass M_l, damping B_l) through a transmission of stiffness K_t.
//!
//! * H(2): F / x_vs' = K_t (M_l s + B_l) / (s (M_l s + B_l) + K_t): the load
//!   pole -B_l/M_l reappears as a zero of the force dynamics;
//! * H(9): with the load velocity compensated, F / x_vs' = K_t / s.

use super::poly::Poly;
use super::tf::Tf;

/// H(2): force per source velocity with the natural load-velocity feedback.
pub fn force_per_source_velocity(k_t: f64, mass: f64, damping: f64) -> Tf {
    let load = Poly::new(vec![damping, mass]);
    let den = &(&Poly::s() * &load) + &Poly::constant(k_t);
    Tf::new(load.scale(k_t), den)
}

/// H(9): the same with the load velocity compensated, K_t / s.
pub fn compensated_force_per_source_velocity(k_t: f64) -> Tf {
    Tf::new(Poly::constant(k_t), Poly::s())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::tf::FreqResponse;
    use nalgebra::Complex;

    #[test]
    fn the_load_pole_is_a_zero_of_the_force_dynamics() {
        // Seed 000 Fig. 5 load on the E1 minimum stiffness.
        let (k, m, b) = (0.9e7, 50.0, 700.0);
        let h2 = force_per_source_velocity(k, m, b);
        let zeros = h2.zeros();
        assert_eq!(zeros.len(), 1);
        assert!((zeros[0].re + b / m).abs() < 1e-9 && zeros[0].im.abs() < 1e-9);
        // Poles of s (M s + B) + K: the closed form of a quadratic.
        let disc = Complex::new(b * b - 4.0 * m * k, 0.0).sqrt();
        let want = [(-b + disc) / (2.0 * m), (-b - disc) / (2.0 * m)];
        for p in h2.poles() {
            assert!(want.iter().any(|w| (p - w).norm() < 1e-6 * w.norm()), "{p}");
        }
        // Static gain: a constant source velocity ends in the force B v (the load moves at v).
        assert!((h2.dc_gain() - b).abs() < 1e-9 * b);
    }

    #[test]
    fn compensation_leaves_the_pure_integrator() {
        let k = 2.7e4;
        let h9 = compensated_force_per_source_velocity(k);
        for w in [0.1, 10.0, 1e3] {
            let g = h9.eval_jw(w);
            assert!((g - Complex::new(0.0, -k / w)).norm() < 1e-9 * k / w);
        }
        // Far above the load dynamics H(2) behaves like H(9).
        let h2 = force_per_source_velocity(k, 1.0, 1.0);
        let w = 1e4;
        assert!((h2.eval_jw(w) / h9.eval_jw(w) - 1.0).norm() < 1e-3);
    }
}
