//! Oil with entrained air: the equation of state of the mixture and its
//! effective bulk modulus.
//!
//! A unit volume of mixture at atmospheric pressure holds 1 - eps of oil and
//! eps of free air. At absolute pressure P = p + p_atm the oil (bulk modulus
//! beta) takes E = exp(-(P - p_atm)/beta) of its volume at p_atm and the air
//! (isothermal) p_atm/P of its own, so the volume of the mixture per unit
//! volume of its oil at p_atm is
//!
//! v(P) = E + R p_atm / P,   R = eps / (1 - eps),
//!
//! and the effective bulk modulus -v / (dv/dP) is
//!
//! beta_eff(P) = (E + R p_atm/P) / (E/beta + R p_atm/P^2).
//!
//! A chamber of volume V holds V / v(P) of oil (measured at p_atm); its
//! pressure equation p' = beta_eff/V (Q - V') is exactly d/dt (V / v(P)) =
//! Q / v(P): no oil is created or lost. As P -> 0, beta_eff -> P, so the
//! pressure approaches absolute zero only exponentially and never reaches
//! it. With eps = 0, beta_eff = beta and v = E.

/// Atmospheric pressure [Pa]: gauge pressures are relative to it.
pub const ATMOSPHERIC_PRESSURE: f64 = 101_325.0;

/// The largest air fraction: the double just below 1 (the range is [0, 1)).
pub const AIR_FRACTION_MAX: f64 = 1.0 - f64::EPSILON / 2.0;

/// Lowest absolute pressure [Pa] at which the mixture law is evaluated: a
/// trial stage of the integrator may step below absolute zero (the step is
/// then rejected by the error control); there beta_eff stays this small
/// and positive instead of changing sign.
const MINIMUM_ABSOLUTE_PRESSURE: f64 = 1.0;

/// Oil with a fraction `air_fraction` (eps, at p_atm) of free air.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mixture {
    /// beta of the oil alone [Pa].
    pub bulk_modulus: f64,
    /// eps in [0, 1).
    pub air_fraction: f64,
}

impl Mixture {
    /// (E, R p_atm / P) at gauge pressure p.
    fn parts(&self, p: f64) -> (f64, f64, f64) {
        let big_p = (p + ATMOSPHERIC_PRESSURE).max(MINIMUM_ABSOLUTE_PRESSURE);
        let r = self.air_fraction / (1.0 - self.air_fraction);
        let e = (-(big_p - ATMOSPHERIC_PRESSURE) / self.bulk_modulus).exp();
        (e, r * ATMOSPHERIC_PRESSURE / big_p, big_p)
    }

    /// beta_eff at gauge pressure p [Pa].
    pub fn bulk_modulus_at(&self, p: f64) -> f64 {
        if self.air_fraction == 0.0 {
            return self.bulk_modulus;
        }
        let (e, air, big_p) = self.parts(p);
        (e + air) / (e / self.bulk_modulus + air / big_p)
    }

    /// v(P): volume of the mixture per unit volume (at p_atm) of its oil.
    pub fn specific_volume(&self, p: f64) -> f64 {
        let (e, air, _) = self.parts(p);
        e + air
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bulk_modulus_is_minus_v_over_dv_dp() {
        let m = Mixture {
            bulk_modulus: 1.3e9,
            air_fraction: 0.01,
        };
        for p in [-0.9e5, 0.0, 1e5, 1e6, 8e6, 3e7] {
            let h = 1e-4 * (p + ATMOSPHERIC_PRESSURE);
            let dv = (m.specific_volume(p + h) - m.specific_volume(p - h)) / (2.0 * h);
            let want = -m.specific_volume(p) / dv;
            let got = m.bulk_modulus_at(p);
            assert!((got - want).abs() < 1e-6 * want, "{p}: {got} vs {want}");
        }
    }

    #[test]
    fn pure_oil_is_beta_and_air_softens_low_pressures() {
        let oil = Mixture {
            bulk_modulus: 1.3e9,
            air_fraction: 0.0,
        };
        assert_eq!(oil.bulk_modulus_at(-1e5), 1.3e9);
        let m = Mixture {
            air_fraction: 0.01,
            ..oil
        };
        // At p_atm the air dominates: beta_eff ~ P (1 + R) / R ~ 100 p_atm.
        let at_atm = m.bulk_modulus_at(0.0);
        assert!(at_atm > 5e6 && at_atm < 2e7, "{at_atm}");
        // At 160 bar the air is compressed to 1/159 of its volume.
        assert!(m.bulk_modulus_at(16e6) > 0.9e9);
        // Near absolute zero beta_eff tends to P.
        let p = -ATMOSPHERIC_PRESSURE + 10.0;
        assert!((m.bulk_modulus_at(p) / 10.0 - 1.0).abs() < 0.02);
    }
}
