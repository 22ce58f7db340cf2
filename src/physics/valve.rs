//! Four-edge servo valve: the metering edges of a spool with underlap or
//! overlap, and the regularised orifice law they share.
//!
//! * edge openings: a_PA = a_BT = max(0, x_u + x_s),  a_PB = a_AT = max(0, x_u - x_s)
//! * orifices:      Q_PA = K_v a_PA sqrt~(p_s - p_a),  Q_AT = K_v a_AT sqrt~(p_a - p_t),
//!   Q_PB = K_v a_PB sqrt~(p_s - p_b),  Q_BT = K_v a_BT sqrt~(p_b - p_t)
//! * into the ports: Q_A = Q_PA - Q_AT,  Q_B = Q_PB - Q_BT
//! * a valve with unequal edges (`flow_ratio_b` r, a 2:1 valve for a 2:1
//!   cylinder has r = 0.5) meters the B-side edges P -> B and B -> T with r K_v
//!
//! x_u > 0 is underlap (every edge open at null: the valve leaks
//! Q_null = 2 K_v x_u sqrt((p_s - p_t)/2) with blocked ports), x_u < 0 is
//! overlap (a dead band |x_s| <= -x_u), x_u = 0 the critically centred valve
//! of seed 000. Every edge meters in both directions: a reversed pressure
//! drop gives a reversed flow (so a supply pressure below the tank pressure
//! drives oil backwards through the valve, it is not an error).

use serde::{Deserialize, Serialize};

/// Pressure drop below which the orifice law is smoothed [Pa]: sqrt(dp)
/// has an infinite slope at 0, which no integrator can follow. The
/// regularised root differs from sqrt(dp) by (1 + (dp0/dp)^2)^(-1/4) - 1:
/// -16 % at 1 bar, -1 % at 5 bar, -0.25 % at 10 bar, -0.01 % at 50 bar
/// (`tests/hydraulic_physics.rs` prints these).
pub const FLOW_REGULARISATION_DP: f64 = 1e5;

/// sign(dp) sqrt(|dp|), smoothed below FLOW_REGULARISATION_DP:
/// dp / (dp^2 + dp0^2)^(1/4) is smooth, odd, has slope 1/sqrt(dp0) at 0 and
/// tends to sign(dp) sqrt(|dp|) for |dp| >> dp0.
#[inline]
pub fn signed_sqrt(dp: f64) -> f64 {
    let dp0 = FLOW_REGULARISATION_DP;
    dp / (dp * dp + dp0 * dp0).sqrt().sqrt()
}

/// Flows through the four metering edges [m3/s], each counted positive in
/// its nominal direction (P -> A, A -> T, P -> B, B -> T).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct EdgeFlows {
    pub pa: f64,
    pub at: f64,
    pub pb: f64,
    pub bt: f64,
}

impl EdgeFlows {
    /// Q_A = Q_PA - Q_AT, into port A.
    pub fn into_a(&self) -> f64 {
        self.pa - self.at
    }

    /// Q_B = Q_PB - Q_BT, into port B.
    pub fn into_b(&self) -> f64 {
        self.pb - self.bt
    }
}

/// Edge openings (a_PA = a_BT, a_PB = a_AT) of a spool at x_s with underlap x_u.
#[inline]
pub fn openings(x_u: f64, x_s: f64) -> (f64, f64) {
    ((x_u + x_s).max(0.0), (x_u - x_s).max(0.0))
}

/// Orifice coefficients of the A-side edges (P -> A, A -> T) and of the
/// B-side edges (P -> B, B -> T) [m3/(s.Pa^0.5)].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeCoefficients {
    pub a: f64,
    pub b: f64,
}

/// The four edge flows of a spool at x_s (normalised, |x_s| <= 1) with
/// underlap x_u, orifice coefficients K_v, supply and tank pressures p_s,
/// p_t and port pressures p_a, p_b. The edges open in pairs (P -> A with
/// B -> T, P -> B with A -> T); a closed pair passes nothing and costs no
/// root.
#[inline]
pub fn edge_flows(
    k_v: EdgeCoefficients,
    x_u: f64,
    x_s: f64,
    p_s: f64,
    p_t: f64,
    p_a: f64,
    p_b: f64,
) -> EdgeFlows {
    let (a_pa, a_pb) = openings(x_u, x_s);
    let (pa, bt) = if a_pa > 0.0 {
        (
            k_v.a * a_pa * signed_sqrt(p_s - p_a),
            k_v.b * a_pa * signed_sqrt(p_b - p_t),
        )
    } else {
        (0.0, 0.0)
    };
    let (pb, at) = if a_pb > 0.0 {
        (
            k_v.b * a_pb * signed_sqrt(p_s - p_b),
            k_v.a * a_pb * signed_sqrt(p_a - p_t),
        )
    } else {
        (0.0, 0.0)
    };
    EdgeFlows { pa, at, pb, bt }
}

/// Slope d(sqrt~)/d(dp) = (dp^2/2 + dp0^2) / (dp^2 + dp0^2)^(5/4).
pub fn signed_sqrt_slope(dp: f64) -> f64 {
    let dp0 = FLOW_REGULARISATION_DP;
    let s = dp * dp + dp0 * dp0;
    (0.5 * dp * dp + dp0 * dp0) / (s * s.sqrt().sqrt())
}

/// Port conductances (-dQ_A/dp_a, -dQ_B/dp_b) [m3/(s.Pa)]: how fast the
/// valve pulls each port pressure back towards its own balance.
pub fn port_conductances(
    k_v: EdgeCoefficients,
    x_u: f64,
    x_s: f64,
    p_s: f64,
    p_t: f64,
    p_a: f64,
    p_b: f64,
) -> (f64, f64) {
    let (a_pa, a_pb) = openings(x_u, x_s);
    (
        k_v.a * (a_pa * signed_sqrt_slope(p_s - p_a) + a_pb * signed_sqrt_slope(p_a - p_t)),
        k_v.b * (a_pb * signed_sqrt_slope(p_s - p_b) + a_pa * signed_sqrt_slope(p_b - p_t)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_is_the_derivative_of_the_root() {
        for dp in [-3e7f64, -2e5, -1e5, -3e4, 0.0, 5e3, 1e5, 7e5, 2e7] {
            let h = 1e-3 * dp.abs().max(1e3);
            let numeric = (signed_sqrt(dp + h) - signed_sqrt(dp - h)) / (2.0 * h);
            let slope = signed_sqrt_slope(dp);
            assert!(
                (numeric - slope).abs() <= 1e-6 * slope,
                "{dp}: {numeric} vs {slope}"
            );
        }
    }

    #[test]
    fn critically_centred_spool_opens_one_path_each_way() {
        let (kv, ps, pt, pa, pb) = (2e-8, 16e6, 0.0, 5e6, 8e6);
        let k = EdgeCoefficients { a: kv, b: kv };
        let q = edge_flows(k, 0.0, 0.3, ps, pt, pa, pb);
        assert_eq!((q.at, q.pb), (0.0, 0.0));
        assert!((q.pa - kv * 0.3 * signed_sqrt(ps - pa)).abs() < 1e-20);
        assert!((q.bt - kv * 0.3 * signed_sqrt(pb - pt)).abs() < 1e-20);
        let q = edge_flows(k, 0.0, -0.3, ps, pt, pa, pb);
        assert_eq!((q.pa, q.bt), (0.0, 0.0));
        // Overlap: nothing flows inside the dead band.
        assert_eq!(
            edge_flows(k, -0.05, 0.04, ps, pt, pa, pb),
            EdgeFlows::default()
        );
    }
}
