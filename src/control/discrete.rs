//! Discrete-time building blocks of the controllers, exact for inputs that
//! vary linearly between samples, so they behave the same at any
//! communication step size (down to the resolution the step allows).

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

/// Filtered derivative y = a s / (s + a) x with a = 2 pi f: the first-order
/// low-pass Q of seed 002 eq. (11) applied to the derivative of x.
///
/// State z = a/(s+a) x, so y = a (x - z). Between samples x is taken to be
/// linear (first-order hold), for which the update below is exact.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct FilteredDerivative {
    /// Corner frequency a [rad/s].
    pub corner: f64,
    last: Option<(f64, f64, f64)>, // (t, x, z) of the last sample
}

impl FilteredDerivative {
    pub fn new(corner_hz: f64) -> Self {
        FilteredDerivative {
            corner: 2.0 * std::f64::consts::PI * corner_hz,
            last: None,
        }
    }

    /// Output for a sample x at time t, without committing it.
    pub fn peek(&self, t: f64, x: f64) -> f64 {
        self.a_times_x_minus_z(t, x).0
    }

    /// Take sample x at time t (later than the last one) and return y(t).
    pub fn update(&mut self, t: f64, x: f64) -> f64 {
        let (y, z) = self.a_times_x_minus_z(t, x);
        self.last = Some((t, x, z));
        y
    }

    fn a_times_x_minus_z(&self, t: f64, x: f64) -> (f64, f64) {
        let a = self.corner;
        let z = match self.last {
            // At rest before the first sample: no derivative kick at start.
            None => x,
            Some((t0, x0, z0)) => {
                let h = t - t0;
                if h <= 0.0 {
                    z0
                } else {
                    let phi = (-a * h).exp();
                    // Exact solution of z' = a (x - z) for x linear from x0 to x.
                    let ramp = 1.0 - (1.0 - phi) / (a * h);
                    phi * z0 + (1.0 - phi) * x0 + (x - x0) * ramp
                }
            }
        };
        (a * (x - z), z)
    }
}

/// A signal's recent history, read back at a delay that need not be a
/// multiple of the sampling step (linear interpolation between samples).
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct DelayLine {
    /// Longest delay that will be asked for [s]; older samples are dropped.
    pub max_delay: f64,
    samples: VecDeque<(f64, f64)>,
}

impl DelayLine {
    pub fn new(max_delay: f64) -> Self {
        DelayLine {
            max_delay,
            samples: VecDeque::new(),
        }
    }

    /// Append the sample x at time t (not earlier than the last one).
    pub fn push(&mut self, t: f64, x: f64) {
        if let Some(last) = self.samples.back_mut() {
            if last.0 >= t {
                *last = (t, x);
                return;
            }
        }
        self.samples.push_back((t, x));
        // Keep one sample at or before t - max_delay for interpolation.
        while self.samples.len() > 2 && self.samples[1].0 <= t - self.max_delay {
            self.samples.pop_front();
        }
    }

    /// x(t) read from the history; before the first sample the signal is
    /// taken to have been constant at its first value.
    pub fn at(&self, t: f64) -> f64 {
        let Some(&(t_first, x_first)) = self.samples.front() else {
            return 0.0;
        };
        if t <= t_first {
            return x_first;
        }
        let &(t_last, x_last) = self.samples.back().expect("non-empty");
        if t >= t_last {
            return x_last;
        }
        // First sample later than t; its predecessor is at or before t.
        let i = self.samples.partition_point(|&(ts, _)| ts <= t);
        let (t0, x0) = self.samples[i - 1];
        let (t1, x1) = self.samples[i];
        x0 + (x1 - x0) * (t - t0) / (t1 - t0)
    }

    pub fn len(&self) -> usize {
        self.samples.len()
    }

    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_of_a_ramp_is_its_slope_after_the_transient() {
        // y = a s/(s+a) applied to r t: y(t) = r (1 - e^{-a t}), exactly, at any step.
        let (f, r) = (50.0, 3.0);
        let a = 2.0 * std::f64::consts::PI * f;
        for h in [1e-5, 1e-4, 1e-3, 7e-3] {
            let mut d = FilteredDerivative::new(f);
            d.update(0.0, 0.0);
            let mut t = 0.0;
            while t < 0.05 {
                t += h;
                let y = d.update(t, r * t);
                assert!(
                    (y - r * (1.0 - (-a * t).exp())).abs() < 1e-9,
                    "h = {h}, t = {t}"
                );
            }
        }
    }

    #[test]
    fn step_response_decays_like_the_filter() {
        // For a step sampled at t = h, the FOH sees a ramp over one step; after
        // it the output decays as e^{-a (t - h)} from a (1 - (1 - e^{-ah})/(ah)).
        let f = 100.0;
        let a = 2.0 * std::f64::consts::PI * f;
        let h = 1e-4;
        let mut d = FilteredDerivative::new(f);
        d.update(0.0, 0.0);
        let peak = d.update(h, 1.0);
        let z1 = 1.0 - (1.0 - (-a * h).exp()) / (a * h);
        assert!((peak - a * (1.0 - z1)).abs() < 1e-9);
        let y = d.update(h + 0.01, 1.0);
        assert!((y - a * (1.0 - z1) * (-a * 0.01f64).exp()).abs() < 1e-9);
    }

    #[test]
    fn delay_line_interpolates_between_samples() {
        let mut line = DelayLine::new(0.01);
        for k in 0..100 {
            let t = k as f64 * 1e-3;
            line.push(t, (t * 50.0).sin());
        }
        let t_now = 0.099;
        // A 0.5 ms delay sits between two 1 ms samples.
        let want = {
            let (t0, t1) = (0.098, 0.099);
            let (x0, x1) = ((t0 * 50.0f64).sin(), (t1 * 50.0f64).sin());
            x0 + (x1 - x0) * 0.5
        };
        assert!((line.at(t_now - 0.5e-3) - want).abs() < 1e-12);
        // History is bounded by the longest delay.
        assert!(line.len() <= 12, "{}", line.len());
        // Before the first sample: constant at the first value.
        let mut fresh = DelayLine::new(1.0);
        fresh.push(0.0, 2.5);
        assert_eq!(fresh.at(-0.3), 2.5);
    }
}
