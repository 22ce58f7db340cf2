//! A hydraulic power unit (docs/model-reference.md, section
//! HydraulicPowerUnit): a constant-speed fixed-displacement pump feeds a
//! supply line with a gas-charged accumulator, and a relief valve limits
//! the pressure. The supply pressure p_s (gauge) obeys:
//!
//! * relief:       Q_r = K_r max(0, p_s - p_r)
//! * accumulator:  P = p_s + p_atm, P_0 = precharge + p_atm (absolute);
//!   V_oil = V_0 (1 - (P_0/P)^(1/n)) for P > P_0, else 0 (the gas fills it)
//! * capacitance:  C(p_s) = V_line/beta + C_acc,  C_acc = dV_oil/dp_s
//!   = V_0 (P_0/P)^(1/n) / (n P) above the precharge, 0 below
//! * supply line:  C(p_s) p_s' = Q_pump - Q_r - Q_demand
//!
//! C_acc jumps at the precharge (from 0 to V_0/(n P_0)), so p_s' is
//! discontinuous there while p_s itself is continuous.
//!
//! The oil in the accumulator is carried as a second state beside p_s, on
//! the gas law, so that C_acc = V_gas/(n P), V_gas = V_0 - V_oil (from
//! d(P V_gas^n) = 0), needs no power function. A communication step is
//! solved in closed form (`step.rs`: `Parameters::advance`), which keeps the
//! stored oil V_line xi/beta + V_oil exact while the relief valve is closed;
//! [`Parameters::settle`] finds the pressure on the gas law for a stored
//! oil volume.
//!
//! Pure oil cavitates: as in HydraulicActuator, the line cannot be drawn
//! below -1 bar gauge. There it holds the floor p_v and opens a cavity
//! V_cav' = Q_demand + Q_r - Q_pump (the demand is met from the cavity),
//! closed again once the pump has refilled it. The pressure state xi
//! carries it ([`crate::physics::hydraulic::floored`]): p_s = max(xi, p_v),
//! V_cav = (p_v - xi) V_line/beta below the floor, where the accumulator is
//! empty (its precharge is at least 0 gauge), so the line's equation
//! V_line/beta xi' = Q_pump - Q_r - Q_demand holds on both sides.
//!
//! Stored energy, the work the oil has taken to reach p_s from 0 gauge,
//! E = int_0^p_s p dV_stored: the line's compressed oil V_line p_s^2/(2 beta),
//! plus the gas's polytropic compression work minus what the atmosphere
//! gives back, W_gas - p_atm V_oil with
//! W_gas = (P V_gas - P_0 V_0)/(n - 1) = P_0 V_0 ((V_0/V_gas)^(n-1) - 1)/(n - 1)
//! (P_0 V_0 ln(V_0/V_gas) for n = 1).

use serde::{Deserialize, Serialize};

use super::fluid::ATMOSPHERIC_PRESSURE;
use super::hydraulic::{floored, CAVITATION_PRESSURE};

mod step;
pub use step::StepError;

/// Parameters, SI units; names as in docs/model-reference.md
/// (HydraulicPowerUnit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Pump delivery Q_pump [m3/s] (constant speed, fixed displacement).
    pub pump_flow: f64,
    /// Relief cracking pressure p_r [Pa, gauge].
    pub relief_pressure: f64,
    /// Relief flow gain K_r [m3/(s.Pa)].
    pub relief_flow_gain: f64,
    /// Oil volume of the supply line V_line [m3].
    pub line_volume: f64,
    /// Accumulator (gas) volume V_0 [m3]; 0 = no accumulator.
    pub accumulator_volume: f64,
    /// Gas precharge pressure [Pa, gauge]; P_0 = this + p_atm.
    pub precharge_pressure: f64,
    /// Polytropic exponent n of the gas (1 isothermal, 1.4 adiabatic N2).
    pub polytropic_exponent: f64,
    /// Oil bulk modulus beta [Pa].
    pub bulk_modulus: f64,
}

impl Default for Parameters {
    /// [`Parameters::DEFAULT`].
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Input held over a communication step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Flow drawn by the consumer Q_demand [m3/s] (an actuator's supply_flow).
    pub supply_flow: f64,
}

/// Newton iterations of [`Parameters::settle`] at most: a step across
/// the precharge needs a few, an ordinary step one.
const PROJECTION_ITERATIONS: usize = 20;

/// State: the supply pressure p_s [Pa, gauge] and the oil in the
/// accumulator V_oil [m3].
pub type State = [f64; 2];
pub const PRESSURE: usize = 0;
pub const OIL: usize = 1;

impl Parameters {
    /// 10 l/min into 0.1 l of line and a 0.5 l accumulator precharged to
    /// 100 bar, relief at 160 bar (HyQ's supply pressure). The FMU's
    /// declaration takes its start values from here.
    pub const DEFAULT: Parameters = Parameters {
        pump_flow: 1.6667e-4,
        relief_pressure: 16e6,
        relief_flow_gain: 1e-9,
        line_volume: 1e-4,
        accumulator_volume: 5e-4,
        precharge_pressure: 10e6,
        polytropic_exponent: 1.4,
        bulk_modulus: 1.3e9,
    };

    /// The steady pressure with no demand: the relief valve passes the
    /// whole pump flow, p_r + Q_pump / K_r. The initial state.
    pub fn steady_pressure(&self) -> f64 {
        self.relief_pressure + self.pump_flow / self.relief_flow_gain
    }

    pub fn initial_state(&self) -> State {
        let p = self.steady_pressure();
        [p, self.accumulator_oil(p)]
    }

    /// Q_r [m3/s] at supply pressure p.
    pub fn relief_flow(&self, p: f64) -> f64 {
        self.relief_flow_gain * (p - self.relief_pressure).max(0.0)
    }

    /// P_0, the absolute precharge [Pa].
    fn precharge_absolute(&self) -> f64 {
        self.precharge_pressure + ATMOSPHERIC_PRESSURE
    }

    /// Whether the gas is compressed beyond its precharge at pressure p
    /// (else the accumulator is empty).
    fn charged(&self, p: f64) -> bool {
        self.accumulator_volume > 0.0 && p > self.precharge_pressure
    }

    /// V_oil [m3]: oil in the accumulator at supply pressure p, by the gas law.
    pub fn accumulator_oil(&self, p: f64) -> f64 {
        if self.charged(p) {
            let big_p = p + ATMOSPHERIC_PRESSURE;
            // 1 - (P_0/P)^(1/n) loses digits just above the precharge, but
            // only about 1e-16 V_0 in absolute terms.
            let gas = (self.precharge_absolute() / big_p).powf(1.0 / self.polytropic_exponent);
            self.accumulator_volume * (1.0 - gas)
        } else {
            0.0
        }
    }

    /// V_oil at p as [`Self::accumulator_oil`] gives it, from a nearby
    /// point of the gas law when there is one, `anchor` = (P_a absolute,
    /// V_gas there): V_gas = V_gas,a (P_a/P)^(1/n) by seven terms of the
    /// binomial series while |P/P_a - 1| <= 1e-3 (truncation below 1e-21),
    /// else the power function. Why: the power function was a fifth of a
    /// step's cost through the C ABI (perf), the series a few
    /// multiplications; its rounding accumulates from anchor to anchor, so
    /// the caller anchors on the power function now and then.
    pub fn accumulator_oil_near(&self, p: f64, anchor: Option<(f64, f64)>) -> f64 {
        if !self.charged(p) {
            return 0.0;
        }
        if let Some((big_p_a, gas_a)) = anchor {
            let x = (p + ATMOSPHERIC_PRESSURE - big_p_a) / big_p_a;
            if x.abs() <= 1e-3 {
                // (1 + x)^a = sum_k binom(a, k) x^k, a = -1/n.
                let a = -1.0 / self.polytropic_exponent;
                let c2 = a * (a - 1.0) * 0.5;
                let c3 = c2 * (a - 2.0) * (1.0 / 3.0);
                let c4 = c3 * (a - 3.0) * 0.25;
                let c5 = c4 * (a - 4.0) * 0.2;
                let c6 = c5 * (a - 5.0) * (1.0 / 6.0);
                let ratio = 1.0 + x * (a + x * (c2 + x * (c3 + x * (c4 + x * (c5 + x * c6)))));
                return self.accumulator_volume - gas_a * ratio;
            }
        }
        self.accumulator_oil(p)
    }

    /// The anchor for [`Self::accumulator_oil_near`] at state s (on the gas
    /// law), if the accumulator is charged there.
    fn gas_anchor(&self, s: &State) -> Option<(f64, f64)> {
        self.charged(s[PRESSURE]).then(|| {
            (
                s[PRESSURE] + ATMOSPHERIC_PRESSURE,
                self.accumulator_volume - s[OIL],
            )
        })
    }

    /// C_acc = dV_oil/dp [m3/Pa] = V_gas/(n P) with V_gas = V_0 - V_oil,
    /// from the state's oil volume; 0 at or below the precharge.
    pub fn accumulator_capacitance(&self, s: &State) -> f64 {
        let p = s[PRESSURE];
        if self.charged(p) {
            (self.accumulator_volume - s[OIL])
                / (self.polytropic_exponent * (p + ATMOSPHERIC_PRESSURE))
        } else {
            0.0
        }
    }

    /// C = V_line/beta + C_acc [m3/Pa].
    pub fn capacitance(&self, s: &State) -> f64 {
        self.line_volume / self.bulk_modulus + self.accumulator_capacitance(s)
    }

    /// The supply pressure p_s at state s: the floor while a cavity is open.
    pub fn pressure(&self, s: &State) -> f64 {
        floored(s[PRESSURE])
    }

    /// V_cav [m3]: the cavity in the line at the floor (module documentation).
    pub fn cavity_volume(&self, s: &State) -> f64 {
        (CAVITATION_PRESSURE - s[PRESSURE]).max(0.0) * self.line_volume / self.bulk_modulus
    }

    /// V_line/beta [m3/Pa], the line's capacitance.
    fn line_capacitance(&self) -> f64 {
        self.line_volume / self.bulk_modulus
    }

    /// The stored oil V_line xi/beta + V_oil [m3] at state s (less the
    /// cavity below the floor, where xi < p_v).
    pub fn stored_oil(&self, s: &State) -> f64 {
        self.line_capacitance() * s[PRESSURE] + s[OIL]
    }

    /// The state on the gas law holding `stored` oil, from a guess of its
    /// pressure: the pressure solves V_line p/beta + V_oil(p) = stored,
    /// below the precharge directly, above it by Newton's method, which for
    /// this concave increasing function approaches the root from below
    /// after its first iterate. From a guess within a few Pa one iterate
    /// (one power function) moves the pressure by far less than 1e-7 of
    /// itself.
    pub fn settle(&self, stored: f64, guess: f64, anchor: Option<(f64, f64)>) -> State {
        let c_line = self.line_capacitance();
        if self.accumulator_volume <= 0.0 || stored <= c_line * self.precharge_pressure {
            return [stored / c_line, 0.0];
        }
        let mut p = guess.max(self.precharge_pressure);
        for _ in 0..PROJECTION_ITERATIONS {
            let oil = self.accumulator_oil_near(p, anchor);
            let n_p = self.polytropic_exponent * (p + ATMOSPHERIC_PRESSURE);
            // (g(p) - stored) / g'(p), g' = V_line/beta + V_gas/(n P).
            let d =
                (c_line * p + oil - stored) * n_p / (c_line * n_p + self.accumulator_volume - oil);
            p -= d;
            // The oil below follows the tangent: off the gas law by
            // C_acc' d^2/2, under 1e-17 m3 at this bound.
            if d.abs() <= 1e-7 * (p + ATMOSPHERIC_PRESSURE) {
                break;
            }
        }
        [p, stored - c_line * p]
    }

    /// The state back on the gas law (by the power function), keeping its
    /// stored oil ([`Parameters::settle`]). Resetting V_oil alone would
    /// drop what a step across the precharge left in the accumulator.
    pub fn project(&self, s: &mut State) {
        *s = self.settle(self.stored_oil(s), s[PRESSURE], None);
    }

    /// p_s Q_pump [W].
    pub fn pump_power(&self, p: f64) -> f64 {
        p * self.pump_flow
    }

    /// E [J]: energy stored in the line's oil and the accumulator's gas at
    /// the state, relative to 0 gauge (module documentation).
    pub fn stored_energy(&self, s: &State) -> f64 {
        let p = self.pressure(s);
        let line = self.line_volume * p * p / (2.0 * self.bulk_modulus);
        if !self.charged(p) {
            return line;
        }
        let n = self.polytropic_exponent;
        let (v_0, p_0) = (self.accumulator_volume, self.precharge_absolute());
        let v_gas = v_0 - s[OIL];
        let work = if n - 1.0 > 1e-4 {
            // Cancellation costs about 1e-16 P_0 V_0/(n - 1): 1e-12 of P_0 V_0 here.
            ((p + ATMOSPHERIC_PRESSURE) * v_gas - p_0 * v_0) / (n - 1.0)
        } else {
            // P_0 V_0 l expm1(a)/a, l = ln(V_0/V_gas), a = (n - 1) l: n = 1 is its limit.
            let l = (v_0 / v_gas).ln();
            let a = (n - 1.0) * l;
            let ratio = if a == 0.0 { 1.0 } else { a.exp_m1() / a };
            p_0 * v_0 * l * ratio
        };
        line + work - ATMOSPHERIC_PRESSURE * s[OIL]
    }
}
