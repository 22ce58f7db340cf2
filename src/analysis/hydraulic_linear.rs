//! Linearised force dynamics of the valve-controlled asymmetric cylinder,
//! seed 000 (Boaventura et al.) H(3)-H(5), H(10), H(12)-H(16), at any
//! operating point (x, p_a, p_b, spool x_s, spool direction), with the
//! constants of [`crate::physics::hydraulic::Parameters`].
//!
//! Orifice law of `physics::hydraulic` (g = the regularised signed root,
//! g(dp) = dp (dp^2 + dp_0^2)^(-1/4), dp_0 = `FLOW_REGULARISATION_DP`):
//!
//! ```text
//! x_s >= 0:  Q_a = K_v x_s g(p_s - p_a),  Q_b = K_v x_s g(p_b - p_t)
//! x_s <  0:  Q_a = K_v x_s g(p_a - p_t),  Q_b = K_v x_s g(p_s - p_b)
//! g'(dp) = (dp^2/2 + dp_0^2) / (dp^2 + dp_0^2)^(5/4)   (-> 1/(2 sqrt dp), dp >> dp_0)
//! ```
//!
//! Gains (Q_a into A, Q_b out of B, plain partial derivatives):
//!
//! ```text
//! K_qa = dQ_a/dx_s = K_v g(dp_a)              K_qb = dQ_b/dx_s = K_v g(dp_b)
//! K_pa = dQ_a/dp_a = -K_v |x_s| g'(dp_a) <= 0  K_pb = dQ_b/dp_b = +K_v |x_s| g'(dp_b) >= 0
//! ```
//!
//! with dp_a, dp_b the drops across the open metering edges of the branch
//! (x_s >= 0: p_s - p_a and p_b - p_t; x_s < 0: p_a - p_t and p_s - p_b).
//!
//! Equivalent quantities, H(12)-H(16), A_p = A_a, alpha = A_b / A_a:
//!
//! ```text
//! K_th = A_p beta (1/V_a + alpha/V_b)                             H(12)
//! Q_e  = (V_b Q_a + alpha V_a Q_b) / (V_b + alpha V_a)            H(13)
//! A_e  = A_p (V_b + alpha^2 V_a) / (V_b + alpha V_a)              H(14)
//! K_qe = (V_b K_qa + alpha V_a K_qb) / (V_b + alpha V_a)          H(15)
//! K_pe = (V_b K_pa - alpha^3 V_a K_pb) / (A_p (1 + alpha^3) (V_b + alpha V_a))   H(16)
//! ```
//!
//! **Sign convention of K_pe.** With K_pa, K_pb the plain partial
//! derivatives above, H(16) is exactly K_pe = dQ_e/dF under the pressure
//! split of a steadily moving piston (Q_a / Q_b = 1 / alpha through matched
//! orifices gives dp_a = dF / (A_p (1 + alpha^3)), dp_b = -alpha^2 dp_a, in
//! both spool directions). So K_pe <= 0: more force means less equivalent
//! flow. H(5) is written for this sign, F' = K_th (K_qe x_s + K_pe F - A_e v):
//!
//! ```text
//!  F      (K_qe/K_pe)(M s + B)                        K_th K_qe (M s + B)
//! --- = ------------------------------------------ = -------------------------------------   H(5)
//! x_s   (M s + B)(-1 + s/(K_th K_pe)) + A_e/K_pe     (M s + B)(s - K_th K_pe) + K_th A_e
//! ```
//!
//! The right-hand form (multiplied through by K_th K_pe) is the one used:
//! it stays finite at K_pe = 0, which is the case at a critically centred
//! valve (x_s = 0: K_pa = K_pb = 0, e.g. the E2 start point), where H(5)
//! becomes H(2) with K_t = K_th A_e and the velocity source K_qe x_s / A_e.
//! A load spring K_l replaces M s + B by (M s^2 + B s + K_l)/s.
//!
//! At x_s = 0 the valve is not differentiable (K_qa, K_qb jump between the
//! two branches), so the linearisation is one-sided: `direction` picks the
//! branch that a command of that sign opens. For x_s != 0 the sign of x_s
//! decides, as in `physics::hydraulic::valve_flows`.
//!
//! Load motion compensation, H(10): the valve command V_vc = A_e v / K_qe
//! supplies the flow A_e v, which is "A_e -> 0" in H(5) (the spool
//! dynamics neglected, as in the paper). A compensation gain c (1 nominal,
//! < 1 under-, > 1 over-compensated) leaves (1 - c) A_e; at c = 1 the load
//! factor cancels exactly: F/x_s = K_th K_qe / (s - K_th K_pe).
//!
//! The spool, x_s / u = w_v^2 / (s^2 + 2 D_v w_v s + w_v^2), is in series
//! from the normalised valve command u.
//!
//! A controller applies V_vc through the spool and, sampling at its step,
//! one step late; the uncancelled part A_e v (1 - G_v(s) e^{-~1.5 h s}) is
//! large because K_th is (5.6e10 Pa/m at the E2 point). That loop is
//! modelled exactly by
//! `SampledPlant::with_delayed_feedback(force_per_command(0), velocity_per_command(0), c A_e / K_qe, h)`
//! ([`crate::analysis::sampled`]).

use crate::analysis::poly::Poly;
use crate::analysis::tf::Tf;
use crate::physics::hydraulic::{signed_sqrt, Parameters, FLOW_REGULARISATION_DP};

/// Where the cylinder is linearised.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OperatingPoint {
    /// Piston position x [m].
    pub position: f64,
    /// Chamber pressures [Pa].
    pub pressure_a: f64,
    pub pressure_b: f64,
    /// Normalised spool position x_s (0 = centred).
    pub spool: f64,
    /// Branch of the valve when `spool == 0`: +1 opens P->A, B->T (extends),
    /// -1 opens P->B, A->T. Ignored (sign of `spool` used) when `spool != 0`.
    pub direction: f64,
}

impl OperatingPoint {
    /// The E2 start point: `position_start`, p_b = `pressure_b_start`,
    /// p_a = alpha p_b (F = 0), spool centred, opening in `direction`.
    pub fn at_start(p: &Parameters, direction: f64) -> Self {
        OperatingPoint {
            position: p.position_start,
            pressure_a: p.pressure_a_start(),
            pressure_b: p.pressure_b_start,
            spool: 0.0,
            direction,
        }
    }

    /// True when the branch x_s >= 0 (P->A, B->T) applies.
    pub fn extending(&self) -> bool {
        if self.spool != 0.0 {
            self.spool > 0.0
        } else {
            self.direction >= 0.0
        }
    }
}

/// Slope of the regularised signed root, d/d(dp) [dp (dp^2 + dp_0^2)^(-1/4)].
pub fn signed_sqrt_slope(dp: f64) -> f64 {
    let d0 = FLOW_REGULARISATION_DP;
    let r = dp * dp + d0 * d0;
    (0.5 * dp * dp + d0 * d0) / (r * r.sqrt().sqrt())
}

/// All linear coefficients at one operating point (SI units; flow gains per
/// unit of normalised spool position).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linearisation {
    pub point: OperatingPoint,
    /// Chamber volumes V_a, V_b [m3].
    pub volume_a: f64,
    pub volume_b: f64,
    /// A_p = A_a [m2] and alpha = A_b / A_a.
    pub area_p: f64,
    pub alpha: f64,
    /// Flow gains [m3/s] and flow-pressure gains [m3/(s Pa)], see the module doc for signs.
    pub k_qa: f64,
    pub k_qb: f64,
    pub k_pa: f64,
    pub k_pb: f64,
    /// Hydraulic stiffness K_th [Pa/m], H(12).
    pub k_th: f64,
    /// Equivalent area A_e [m2], H(14).
    pub a_e: f64,
    /// Equivalent flow Q_e [m3/s] at the operating point, H(13).
    pub q_e: f64,
    /// Equivalent flow gain K_qe [m3/s], H(15).
    pub k_qe: f64,
    /// Equivalent flow-force gain K_pe = dQ_e/dF <= 0 [m/(s Pa) = m3/(s N)], H(16).
    pub k_pe: f64,
    /// Load mass, damping and stiffness (from the parameters).
    pub mass: f64,
    pub damping: f64,
    pub stiffness: f64,
    /// Spool natural frequency w_v [rad/s] and damping D_v.
    pub valve_frequency: f64,
    pub valve_damping: f64,
}

/// Linearises the cylinder of `p` at `op`.
pub fn linearise(p: &Parameters, op: &OperatingPoint) -> Linearisation {
    let (va, vb) = p.volumes(op.position);
    let (ap, alpha) = (p.area_a(), p.alpha());
    let (ps, pt) = (p.supply_pressure, p.tank_pressure);
    let (pa, pb) = (op.pressure_a, op.pressure_b);
    let kv = p.flow_coefficient();
    // Drops across the open edges: into A, out of B.
    let (dp_a, dp_b) = if op.extending() {
        (ps - pa, pb - pt)
    } else {
        (pa - pt, ps - pb)
    };
    let k_qa = kv * signed_sqrt(dp_a);
    let k_qb = kv * signed_sqrt(dp_b);
    let opening = kv * op.spool.abs();
    let k_pa = -opening * signed_sqrt_slope(dp_a);
    let k_pb = opening * signed_sqrt_slope(dp_b);
    let (q_a, q_b) = p.valve_flows(op.spool, pa, pb);
    let w = vb + alpha * va;
    let a3 = alpha.powi(3);
    Linearisation {
        point: *op,
        volume_a: va,
        volume_b: vb,
        area_p: ap,
        alpha,
        k_qa,
        k_qb,
        k_pa,
        k_pb,
        k_th: ap * p.bulk_modulus * (1.0 / va + alpha / vb),
        a_e: ap * (vb + alpha * alpha * va) / w,
        q_e: (vb * q_a + alpha * va * q_b) / w,
        k_qe: (vb * k_qa + alpha * va * k_qb) / w,
        k_pe: (vb * k_pa - a3 * va * k_pb) / (ap * (1.0 + a3) * w),
        mass: p.load_mass,
        damping: p.load_damping,
        stiffness: p.load_stiffness,
        valve_frequency: p.valve_natural_frequency,
        valve_damping: p.valve_damping,
    }
}

impl Linearisation {
    /// Hydraulic stiffness in N/m, K_th A_e (Fig. 9).
    pub fn stiffness_n_per_m(&self) -> f64 {
        self.k_th * self.a_e
    }

    /// Load factor Z(s) with v = F / Z: M s + B, or (M s^2 + B s + K_l)/s
    /// returned as (numerator, whether it carries the 1/s).
    fn load(&self) -> (Poly, bool) {
        if self.stiffness == 0.0 {
            (Poly::new(vec![self.damping, self.mass]), false)
        } else {
            (
                Poly::new(vec![self.stiffness, self.damping, self.mass]),
                true,
            )
        }
    }

    /// F / x_s of H(5) with the compensation gain `c` (0 = uncompensated,
    /// 1 = nominal: A_e -> 0 and the load factor cancels exactly).
    pub fn force_per_spool(&self, c: f64) -> Tf {
        let gain = self.k_th * self.k_qe;
        // s - K_th K_pe
        let force_pole = Poly::new(vec![-self.k_th * self.k_pe, 1.0]);
        if c == 1.0 {
            return Tf::new(Poly::constant(gain), force_pole);
        }
        let (z, over_s) = self.load();
        // (s - K_th K_pe) Z + (1 - c) K_th A_e [times s when Z carries 1/s]
        let velocity = if over_s {
            Poly::s()
        } else {
            Poly::constant(1.0)
        };
        let den = &(&force_pole * &z) + &velocity.scale((1.0 - c) * self.k_th * self.a_e);
        Tf::new(z.scale(gain), den)
    }

    /// Spool dynamics x_s / u = w_v^2 / (s^2 + 2 D_v w_v s + w_v^2).
    pub fn valve(&self) -> Tf {
        let w = self.valve_frequency;
        Tf::new(
            Poly::constant(w * w),
            Poly::new(vec![w * w, 2.0 * self.valve_damping * w, 1.0]),
        )
    }

    /// Valve command to force, F / u = valve * H(5), compensation gain `c`.
    pub fn force_per_command(&self, c: f64) -> Tf {
        self.valve().series(&self.force_per_spool(c))
    }

    /// Valve command to load velocity, v / u, over the same denominator as
    /// [`Self::force_per_command`] (v = F / (M s + B), or F s / (M s^2 + B s + K_l)).
    /// Not defined for c = 1, where the load factor has been cancelled.
    pub fn velocity_per_command(&self, c: f64) -> Tf {
        assert!(
            c != 1.0,
            "the load velocity is not observable in the cancelled form"
        );
        let f = self.force_per_command(c);
        let (_, over_s) = self.load();
        let w = self.valve_frequency;
        let num = if over_s {
            Poly::s()
        } else {
            Poly::constant(1.0)
        };
        Tf::new(num.scale(self.k_th * self.k_qe * w * w), f.den)
    }

    /// Valve command of H(10), V_vc = A_e v / K_qe, for the load velocity `v`.
    pub fn compensation_command(&self, v: f64) -> f64 {
        self.a_e * v / self.k_qe
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_signed_root_matches_a_central_difference() {
        for dp in [-3e6f64, -1e5, -1e3, 0.0, 2e4, 1e5, 8e6, 1.1e7] {
            let d = 1e-3 * (dp.abs() + 1e4);
            let fd = (signed_sqrt(dp + d) - signed_sqrt(dp - d)) / (2.0 * d);
            let exact = signed_sqrt_slope(dp);
            assert!(
                (fd - exact).abs() < 1e-6 * exact,
                "dp {dp}: {fd} vs {exact}"
            );
        }
        // Far from the regularisation: 1 / (2 sqrt dp).
        let dp = 8e6;
        assert!((signed_sqrt_slope(dp) * 2.0 * dp.sqrt() - 1.0).abs() < 1e-3);
    }
}
