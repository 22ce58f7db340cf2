//! Rod friction: the smooth Stribeck curve ([`Stribeck`]) and the LuGre
//! model with a bristle state ([`LuGre`]).
//!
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

/// LuGre friction (Canudas de Wit, Olsson, Åström, Lischinsky, "A new
/// model for control of systems with friction", IEEE Trans. Automatic
/// Control 40(3), 1995): bristles of stiffness sigma_0 and damping sigma_1
/// deflect by z,
///
/// z' = v - sigma_0 |v| z / g(v),  F_fr = sigma_0 z + sigma_1 z',
/// g(v) = F_C + (F_brk - F_C) exp(-(v/v_St)^2),  v_St = sqrt(2) v_brk.
///
/// At rest under a force below F_brk the bristles hold it with a bounded
/// deflection F / sigma_0 (no creep); sliding steadily, z = g(v)/sigma_0
/// sign(v) and F_fr = g(v) sign(v). The viscous part is the load's damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LuGre {
    pub coulomb: f64,
    pub breakaway: f64,
    pub breakaway_velocity: f64,
    pub bristle_stiffness: f64,
    pub bristle_damping: f64,
}

impl LuGre {
    /// g(v) [N]: the steady sliding friction, F_C at speed, F_brk at rest.
    pub fn steady(&self, v: f64) -> f64 {
        let u = v / (std::f64::consts::SQRT_2 * self.breakaway_velocity);
        self.coulomb + (self.breakaway - self.coulomb) * (-u * u).exp()
    }

    /// z' [m/s] at velocity v and bristle deflection z.
    pub fn bristle_rate(&self, v: f64, z: f64) -> f64 {
        v - self.bristle_stiffness * v.abs() * z / self.steady(v)
    }

    /// F_fr = sigma_0 z + sigma_1 z' [N], opposing the motion.
    pub fn force(&self, v: f64, z: f64) -> f64 {
        self.bristle_stiffness * z + self.bristle_damping * self.bristle_rate(v, z)
    }

    /// d(z')/dz = -sigma_0 |v| / g(v) [1/s]: how fast the bristles settle.
    pub fn bristle_decay(&self, v: f64) -> f64 {
        -self.bristle_stiffness * v.abs() / self.steady(v)
    }

    /// dF_fr/dv at z [N.s/m]: sigma_1 d(z')/dv, the bristles' damping, with
    /// d(z')/dv = 1 - sigma_0 z (sign(v) g - |v| g') / g^2.
    pub fn slope(&self, v: f64, z: f64) -> f64 {
        let v_st = std::f64::consts::SQRT_2 * self.breakaway_velocity;
        let u = v / v_st;
        let g = self.steady(v);
        let dg = -(self.breakaway - self.coulomb) * 2.0 * u / v_st * (-u * u).exp();
        let sign = if v >= 0.0 { 1.0 } else { -1.0 };
        self.bristle_damping
            * (1.0 - self.bristle_stiffness * z * (sign * g - v.abs() * dg) / (g * g))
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

    #[test]
    fn lugre_slides_at_the_steady_curve_and_its_slope_is_the_derivative() {
        let f = LuGre {
            coulomb: 40.0,
            breakaway: 60.0,
            breakaway_velocity: 1e-3,
            bristle_stiffness: 1e7,
            bristle_damping: 4.5e4,
        };
        for v in [-0.05, -1e-3, 2e-4, 3e-3] {
            let z = f.steady(v) / f.bristle_stiffness * v.signum();
            assert!(f.bristle_rate(v, z).abs() < 1e-12);
            assert!((f.force(v, z) - f.steady(v) * v.signum()).abs() < 1e-9);
            let h = 1e-9;
            let numeric = (f.force(v + h, z * 0.5) - f.force(v - h, z * 0.5)) / (2.0 * h);
            let slope = f.slope(v, z * 0.5);
            assert!(
                (numeric - slope).abs() < 1e-5 * slope.abs(),
                "{v}: {numeric} vs {slope}"
            );
        }
        assert_eq!(f.steady(0.0), 60.0);
    }
}
