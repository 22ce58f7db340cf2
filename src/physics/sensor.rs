//! A measurement chain for any signal (docs/model-reference.md, section
//! Sensors): measured = clip(quantise(gain * lag(delay(signal)) + offset + noise)).
//!
//! The chain runs once per communication step with the signal held over
//! the step: the delay is a whole number of steps, round(delay / h); the
//! first-order lag y' = 2 pi f (d - y) is solved exactly with d held; the
//! noise of communication point k is a pure function of (seed, k).

use std::collections::VecDeque;

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Parameters in the quantity's SI unit; names as in docs/model-reference.md.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    pub gain: f64,
    pub offset: f64,
    /// Corner frequency of the first-order lag [Hz]; 0 = none.
    pub bandwidth: f64,
    /// Transport delay [s]; 0 = none.
    pub delay: f64,
    /// Standard deviation of the Gaussian noise; 0 = none.
    pub noise_std_dev: f64,
    /// Key of the noise generator.
    pub seed: i32,
    /// Quantisation step; 0 = none.
    pub resolution: f64,
    /// The range; the output saturates at its ends.
    pub minimum: f64,
    pub maximum: f64,
}

impl Default for Parameters {
    fn default() -> Self {
        Self::IDEAL
    }
}

/// The default range: no limit in any unit (and finite in any display unit).
pub const NO_LIMIT: f64 = 1e300;

/// Delays longer than this many steps are refused (the delay line's memory).
pub const MAX_DELAY_STEPS: usize = 1_000_000;

impl Parameters {
    /// The ideal sensor: measured = signal.
    pub const IDEAL: Parameters = Parameters {
        gain: 1.0,
        offset: 0.0,
        bandwidth: 0.0,
        delay: 0.0,
        noise_std_dev: 0.0,
        seed: 0,
        resolution: 0.0,
        minimum: -NO_LIMIT,
        maximum: NO_LIMIT,
    };

    /// The whole steps of the delay at step size `h`.
    pub fn delay_steps(&self, h: f64) -> usize {
        (self.delay / h).round() as usize
    }

    /// gain * x + offset + noise, quantised and saturated.
    pub fn output(&self, x: f64, noise: f64, resolution: f64) -> f64 {
        let raw = self.gain * x + self.offset + self.noise_std_dev * noise;
        let q = if resolution > 0.0 {
            (raw / resolution).round() * resolution
        } else {
            raw
        };
        q.clamp(self.minimum, self.maximum)
    }
}

/// The standard normal sample of communication point `step` for `seed`.
///
/// ChaCha8 is a counter-based generator: its output at word position p is
/// a pure function of the key and p, so seeking to 4 k (two 64-bit words
/// per sample) gives sample k whatever came before: a rerun, another
/// thread or instance, a restored state all draw the same numbers. The
/// normal transform is Box–Muller because it takes exactly two uniforms
/// per sample; a rejection method (rand_distr's ziggurat) takes a variable
/// number and would make sample k depend on the earlier ones.
#[derive(Debug, Clone, Default)]
pub struct Noise {
    /// The generator positioned at the sample `next` (a cache: rebuilt
    /// from (seed, step) whenever it is not there, e.g. after a restore).
    cursor: Option<(i32, u64, ChaCha8Rng)>,
}

impl Noise {
    pub fn sample(&mut self, seed: i32, step: u64) -> f64 {
        let positioned = matches!(&self.cursor, Some((s, next, _)) if *s == seed && *next == step);
        if !positioned {
            let mut rng = ChaCha8Rng::seed_from_u64(seed as u32 as u64);
            rng.set_word_pos(4 * step as u128);
            self.cursor = Some((seed, step, rng));
        }
        let (_, next, rng) = self.cursor.as_mut().expect("positioned above");
        *next = step + 1;
        // 53-bit uniforms: u1 in (0, 1] (the logarithm's argument), u2 in [0, 1).
        let unit = |w: u64| (w >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        let u1 = 1.0 - unit(rng.next_u64());
        let u2 = unit(rng.next_u64());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// The chain's state between communication points.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct State {
    /// Communication points passed (0 at initialisation): the noise counter.
    pub step: u64,
    /// The signal at the first communication point (the delay's output until
    /// the delay has passed); None before the first step.
    pub first: Option<f64>,
    /// The last inputs, newest at the back, at most the delay's steps.
    pub history: VecDeque<f64>,
    /// The delay in whole steps, fixed at the first step (None before).
    pub delay_steps: Option<usize>,
    /// The step size the delay was counted in.
    pub step_size: f64,
    /// The lag's output; None before the first step (it starts at the first input).
    pub lag: Option<f64>,
    /// The standard normal sample of this communication point.
    pub noise: f64,
}

impl State {
    /// The delay's output at this communication point for current input `u`.
    pub fn delayed(&self, u: f64) -> f64 {
        match self.delay_steps {
            None | Some(0) => u,
            Some(n) if self.history.len() < n => self.first.unwrap_or(u),
            Some(_) => *self.history.front().expect("n > 0 entries"),
        }
    }

    /// The lag's output (or the delay's without a lag) for current input `u`.
    pub fn filtered(&self, p: &Parameters, u: f64) -> f64 {
        if p.bandwidth > 0.0 {
            self.lag.unwrap_or_else(|| self.delayed(u))
        } else {
            self.delayed(u)
        }
    }

    /// Advance from one communication point over a step of `h` seconds
    /// with input `u` held.
    pub fn advance(&mut self, p: &Parameters, u: f64, h: f64) -> Result<(), String> {
        let n = p.delay_steps(h);
        match self.delay_steps {
            Some(m) if p.delay > 0.0 && self.step_size.to_bits() != h.to_bits() => {
                return Err(format!(
                    "delay = {} s was counted as {m} steps of {} s; a step of {h} s would change it \
                     (the delay needs a constant communication step)",
                    p.delay, self.step_size
                ))
            }
            Some(_) => {}
            None => {
                if n > MAX_DELAY_STEPS {
                    return Err(format!(
                        "delay = {} s is {n} steps of {h} s, more than the {MAX_DELAY_STEPS} the delay line holds",
                        p.delay
                    ));
                }
                self.delay_steps = Some(n);
                self.step_size = h;
                self.first = Some(u);
            }
        }
        let d = self.delayed(u);
        if p.bandwidth > 0.0 {
            let y = self.lag.unwrap_or(d);
            let a = (-std::f64::consts::TAU * p.bandwidth * h).exp();
            self.lag = Some(d + (y - d) * a);
        }
        if n > 0 {
            self.history.push_back(u);
            while self.history.len() > n {
                self.history.pop_front();
            }
        }
        self.step += 1;
        Ok(())
    }
}
