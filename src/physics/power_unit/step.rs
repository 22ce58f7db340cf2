//! One communication step of the supply line with the demand held, solved
//! piece by piece in closed form instead of by a Runge–Kutta method
//! (docs/model-reference.md, HydraulicPowerUnit, Numerical method):
//!
//! * Relief valve closed: the stored oil V_line xi/beta + V_oil grows at
//!   the net flow a = Q_pump - Q_demand, a constant over the step, so its
//!   value at the end is exact and the pressure follows from the gas law
//!   ([`Parameters::settle`], one power function). Exact across the
//!   precharge and the -1 bar floor (the cavity) too.
//! * Relief valve open: p' = (a - K_r (p - p_r)) / C(p) with C held at
//!   its value halfway through the piece (C_acc ~ P^-(1 + 1/n) to first
//!   order from the start), p = p_ss + (p_0 - p_ss) exp(-K_r t / C),
//!   p_ss = p_r + a/K_r: exact with no accumulator (C = V_line/beta) and at
//!   the steady pressure. A piece's error is then of order dp (dp/P)^2;
//!   a piece moves the pressure by at most sqrt(rtol) P, so the pieces of
//!   a move of Dp err by about rtol Dp together. (C held at the piece's
//!   start erred by about Dp dp/P: 13 Pa, 8 rtol P, in the benchmark's
//!   square wave.)
//!
//! A piece ends where the relief valve opens or closes or the pressure
//! reaches the precharge while the valve passes oil, so no piece straddles
//! a kink. Why: the Runge–Kutta methods need 4 (ROS34PW2) or 7
//! (Dormand–Prince) right-hand sides one after the other per step, and a
//! 0.1 ms step is one piece here.

use super::{Parameters, State, ATMOSPHERIC_PRESSURE, OIL, PRESSURE};

/// Pieces of one step at most; only a long step through a fast relief
/// transient needs more than a few.
const MAX_PIECES: usize = 100_000;

#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    TooManyPieces { pieces: usize },
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepError::TooManyPieces { pieces } => write!(
                f,
                "the supply line needed more than {pieces} pieces in one step: \
                 use a shorter communication step or a smaller relief_flow_gain"
            ),
        }
    }
}

impl Parameters {
    /// Advance the state s by h seconds with the demand `supply_flow`
    /// held, at relative accuracy `rtol`; s stays on the gas law, by the
    /// power function if `exact`, else by the series from the state before
    /// ([`Parameters::accumulator_oil_near`]). On error s is unchanged.
    pub fn advance(
        &self,
        supply_flow: f64,
        s: &mut State,
        h: f64,
        rtol: f64,
        exact: bool,
    ) -> Result<(), StepError> {
        let a = self.pump_flow - supply_flow;
        let mut state = *s;
        let mut left = h;
        let mut pieces = 0;
        while left > 0.0 {
            pieces += 1;
            if pieces > MAX_PIECES {
                return Err(StepError::TooManyPieces { pieces: MAX_PIECES });
            }
            let p = state[PRESSURE];
            let open = p > self.relief_pressure || (p == self.relief_pressure && a > 0.0);
            let anchor = if exact { None } else { self.gas_anchor(&state) };
            left -= if open {
                self.relief_open(a, &mut state, left, rtol, anchor)
            } else {
                self.relief_closed(a, &mut state, left, anchor)
            };
        }
        *s = state;
        Ok(())
    }

    /// 1/C [Pa/m3] at state s, over one division.
    fn inverse_capacitance(&self, s: &State) -> f64 {
        let p = s[PRESSURE];
        if !self.charged(p) {
            return self.bulk_modulus / self.line_volume;
        }
        let n_p = self.polytropic_exponent * (p + ATMOSPHERIC_PRESSURE);
        self.bulk_modulus * n_p
            / (self.line_volume * n_p + self.bulk_modulus * (self.accumulator_volume - s[OIL]))
    }

    /// The relief valve closed: the stored oil grows by a t. Returns the
    /// time taken, all of `left` or until the pressure reaches p_r.
    fn relief_closed(&self, a: f64, s: &mut State, left: f64, anchor: Option<(f64, f64)>) -> f64 {
        let start = self.stored_oil(s);
        let guess = s[PRESSURE] + a * left * self.inverse_capacitance(s);
        let next = self.settle(start + a * left, guess, anchor);
        if next[PRESSURE] <= self.relief_pressure {
            *s = next;
            return left;
        }
        // The valve cracks within the piece (a > 0): where the stored oil
        // reaches its value at p_r.
        let cracking = [
            self.relief_pressure,
            self.accumulator_oil(self.relief_pressure),
        ];
        let dt = ((self.stored_oil(&cracking) - start) / a).clamp(0.0, left);
        *s = cracking;
        dt
    }

    /// The relief valve open, C held at its value halfway through the
    /// piece (module documentation). Returns the time taken: all of
    /// `left`, the accuracy bound, or until p reaches p_r or the precharge.
    fn relief_open(
        &self,
        a: f64,
        s: &mut State,
        left: f64,
        rtol: f64,
        anchor: Option<(f64, f64)>,
    ) -> f64 {
        let p0 = s[PRESSURE];
        let p_ss = self.relief_pressure + a / self.relief_flow_gain;
        let big_p = p0 + ATMOSPHERIC_PRESSURE;
        let c_line = self.line_volume / self.bulk_modulus;
        let n = self.polytropic_exponent;
        // 1/(n P): C_acc = V_gas/(n P) and its change below share it, so
        // that the chain of divisions to the piece's end stays short.
        let per_n_p = 1.0 / (n * big_p);
        let gas = if self.charged(p0) {
            self.accumulator_volume - s[OIL]
        } else if self.accumulator_volume > 0.0 && p0 == self.precharge_pressure && p_ss > p0 {
            // Rising from the precharge: the gas takes oil at once.
            self.accumulator_volume
        } else {
            0.0
        };
        let c_acc = gas * per_n_p;
        let rate_0 = self.relief_flow_gain / (c_line + c_acc);
        let speed = (p0 - p_ss).abs() * rate_0;
        let max_move = rtol.sqrt() * big_p;
        let mut dt = if speed * left > max_move {
            max_move / speed
        } else {
            left
        };
        // C_acc ~ P^-(1 + 1/n): its value at the piece's middle pressure, to
        // first order, from the linear estimate of the piece's move:
        // C_acc (1 - (1 + 1/n) move/(2 P)) = C_acc - (n + 1) move C_acc/(2 n P).
        let moved = (p_ss - p0) * (rate_0 * dt).min(1.0);
        let c_mid = c_line + c_acc * (1.0 - 0.5 * (n + 1.0) * moved * per_n_p);
        let rate = self.relief_flow_gain / c_mid;
        let mut p = p_ss + (p0 - p_ss) * decay(rate * dt);
        let precharge = if self.accumulator_volume > 0.0 {
            self.precharge_pressure
        } else {
            self.relief_pressure
        };
        for level in [self.relief_pressure, precharge] {
            if (p0 - level) * (p - level) < 0.0 {
                let t = ((p0 - p_ss) / (level - p_ss)).ln() / rate;
                if t < dt {
                    dt = t.max(0.0);
                    p = level;
                }
            }
        }
        *s = [p, self.accumulator_oil_near(p, anchor)];
        dt
    }
}

/// exp(-y) for y >= 0: by eight terms of its Taylor series for y <= 0.02
/// (a 0.1 ms step is y = 0.0064 with the defaults; truncation below 1e-18),
/// else the exponential function, the larger part of an open-valve piece.
fn decay(y: f64) -> f64 {
    if y > 0.02 {
        return (-y).exp();
    }
    let t = -y;
    1.0 + t
        * (1.0
            + t * (0.5
                + t * ((1.0 / 6.0)
                    + t * ((1.0 / 24.0)
                        + t * ((1.0 / 120.0) + t * ((1.0 / 720.0) + t * (1.0 / 5040.0)))))))
}

#[cfg(test)]
mod tests {
    #[test]
    fn decay_is_the_exponential() {
        for y in [0.0f64, 1e-9, 1e-4, 0.0064, 0.0199, 0.02, 0.021, 1.3, 40.0] {
            let want = (-y).exp();
            assert!((super::decay(y) - want).abs() <= 4e-16 * want, "{y}");
        }
    }
}
