//! Smooth Stribeck friction, in the form of Simscape's Translational
//! Friction block:
//!
//! F_fr = sqrt(2e) (F_brk - F_C) exp(-(v/v_St)^2) v/v_St + F_C tanh(v/v_Coul),
//! v_St = sqrt(2) v_brk,  v_Coul = v_brk / 10.
//!
//! The Stribeck term peaks at v = v_brk with the value F_brk - F_C, where
//! tanh(10) = 1 - 4e-9, so the friction at the breakaway velocity is the
//! breakaway force. The viscous part (B v) is the load's damping and is not
//! counted here.

/// Coulomb level F_C, breakaway force F_brk >= F_C [N] and breakaway
/// velocity v_brk > 0 [m/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stribeck {
    pub coulomb: f64,
    pub breakaway: f64,
    pub breakaway_velocity: f64,
}

/// sqrt(2e): scales u exp(-u^2) (peak 1/sqrt(2e) at u = 1/sqrt(2)) to a peak of 1.
const PEAK_SCALE: f64 = 2.331_643_981_597_124;

impl Stribeck {
    fn velocities(&self) -> (f64, f64) {
        (
            std::f64::consts::SQRT_2 * self.breakaway_velocity,
            0.1 * self.breakaway_velocity,
        )
    }

    /// F_fr(v) [N], opposing the motion.
    pub fn force(&self, v: f64) -> f64 {
        let (v_st, v_coul) = self.velocities();
        let u = v / v_st;
        PEAK_SCALE * (self.breakaway - self.coulomb) * (-u * u).exp() * u
            + self.coulomb * (v / v_coul).tanh()
    }

    /// dF_fr/dv [N.s/m]: the damping the friction adds at velocity v
    /// (F_C / v_Coul + sqrt(2e) (F_brk - F_C) / v_St at rest, negative on
    /// the falling part of the Stribeck curve).
    pub fn slope(&self, v: f64) -> f64 {
        let (v_st, v_coul) = self.velocities();
        let u = v / v_st;
        let t = (v / v_coul).tanh();
        PEAK_SCALE * (self.breakaway - self.coulomb) * (-u * u).exp() * (1.0 - 2.0 * u * u) / v_st
            + self.coulomb * (1.0 - t * t) / v_coul
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_scale_is_sqrt_2e() {
        assert!((PEAK_SCALE - (2.0 * std::f64::consts::E).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn breakaway_force_at_breakaway_velocity_and_coulomb_force_when_sliding() {
        let f = Stribeck {
            coulomb: 40.0,
            breakaway: 60.0,
            breakaway_velocity: 1e-3,
        };
        assert!((f.force(1e-3) - 60.0).abs() < 1e-6, "{}", f.force(1e-3));
        assert!((f.force(-1e-3) + 60.0).abs() < 1e-6);
        // The Stribeck peak: the largest friction on the curve.
        let peak = (1..2000)
            .map(|i| f.force(i as f64 * 1e-6))
            .fold(0.0, f64::max);
        assert!((peak - 60.0).abs() < 1e-4, "{peak}");
        assert!((f.force(0.05) - 40.0).abs() < 1e-9);
        assert_eq!(f.force(0.0), 0.0);
    }

    #[test]
    fn slope_is_the_derivative_of_the_force() {
        let f = Stribeck {
            coulomb: 40.0,
            breakaway: 60.0,
            breakaway_velocity: 1e-3,
        };
        for v in [-3e-3, -1e-3, -2e-4, 0.0, 5e-5, 1e-4, 7e-4, 1.4e-3, 4e-3] {
            let h = 1e-9;
            let numeric = (f.force(v + h) - f.force(v - h)) / (2.0 * h);
            let slope = f.slope(v);
            assert!(
                (numeric - slope).abs() <= 1e-5 * slope.abs().max(1.0),
                "{v}: {numeric} vs {slope}"
            );
        }
    }
}
