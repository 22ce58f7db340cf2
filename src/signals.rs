//! Reference signals for closed-loop experiments: step, ramp, sine, linear
//! chirp and a rectangular impulse, as closed-form functions of time. Plain
//! Rust; the `ReferenceSignal` FMU samples them at communication points.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

/// Edges closer than this (relative to max(1, |t|)) to a sample time count
/// as at that time. Masters pass times accumulated from `t + h` with
/// rounding errors of order 1e-16 per step; without this a step at 0.05 s
/// sampled at 0.04999999999999999 s would appear one step late, and an
/// impulse whose width is a whole number of steps could gain or lose one.
pub const EDGE_TOLERANCE: f64 = 1e-9;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Shape {
    #[default]
    Step,
    Ramp,
    Sine,
    Chirp,
    Impulse,
}

impl Shape {
    pub const ALL: [Shape; 5] = [
        Shape::Step,
        Shape::Ramp,
        Shape::Sine,
        Shape::Chirp,
        Shape::Impulse,
    ];

    /// The number an FMI Enumeration uses for the shape.
    pub const fn code(self) -> i32 {
        match self {
            Shape::Step => 1,
            Shape::Ramp => 2,
            Shape::Sine => 3,
            Shape::Chirp => 4,
            Shape::Impulse => 5,
        }
    }

    pub fn from_code(code: i32) -> Option<Shape> {
        Shape::ALL.into_iter().find(|s| s.code() == code)
    }
}

/// A reference signal y(t); every shape equals `offset` before `start_time`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Signal {
    pub shape: Shape,
    /// Step height, ramp height, sine or chirp amplitude, impulse area.
    pub amplitude: f64,
    pub offset: f64,
    pub start_time: f64,
    /// Sine frequency; chirp frequency at `start_time` [Hz].
    pub frequency: f64,
    /// Chirp frequency at `start_time + duration` [Hz].
    pub frequency_end: f64,
    /// Ramp rise time; chirp sweep time [s].
    pub duration: f64,
    /// Impulse width [s]; the impulse height is amplitude / pulse_width.
    pub pulse_width: f64,
}

impl Default for Signal {
    fn default() -> Self {
        Signal {
            shape: Shape::Step,
            amplitude: 1.0,
            offset: 0.0,
            start_time: 0.1,
            frequency: 1.0,
            frequency_end: 10.0,
            duration: 1.0,
            pulse_width: 1e-3,
        }
    }
}

/// True when `t` is at or after `edge`, within [`EDGE_TOLERANCE`].
fn reached(t: f64, edge: f64) -> bool {
    t >= edge - EDGE_TOLERANCE * t.abs().max(1.0)
}

impl Signal {
    /// y(t).
    pub fn value(&self, t: f64) -> f64 {
        let tau = t - self.start_time;
        let a = self.amplitude;
        self.offset
            + match self.shape {
                Shape::Step => {
                    if reached(t, self.start_time) {
                        a
                    } else {
                        0.0
                    }
                }
                // Continuous at both corners, so no edge tolerance is needed.
                Shape::Ramp => a * (tau / self.duration).clamp(0.0, 1.0),
                Shape::Sine | Shape::Chirp if tau <= 0.0 => 0.0,
                Shape::Sine => a * (2.0 * PI * self.frequency * tau).sin(),
                Shape::Chirp => a * self.chirp_phase(tau).sin(),
                Shape::Impulse => {
                    let on = reached(t, self.start_time)
                        && !reached(t, self.start_time + self.pulse_width);
                    if on {
                        a / self.pulse_width
                    } else {
                        0.0
                    }
                }
            }
    }

    /// Chirp phase [rad] at `tau` seconds after the start: the integral of
    /// the instantaneous frequency, so the sweep has no phase jump, and it
    /// goes on at `frequency_end` after the sweep.
    fn chirp_phase(&self, tau: f64) -> f64 {
        let (f0, f1, d) = (self.frequency, self.frequency_end, self.duration);
        let cycles = if tau <= d {
            f0 * tau + (f1 - f0) * tau * tau / (2.0 * d)
        } else {
            (f0 + f1) * d / 2.0 + f1 * (tau - d)
        };
        2.0 * PI * cycles
    }

    /// Instantaneous frequency of a sine or chirp [Hz] (0 before the start).
    pub fn instantaneous_frequency(&self, t: f64) -> f64 {
        let tau = t - self.start_time;
        match self.shape {
            _ if tau < 0.0 => 0.0,
            Shape::Sine => self.frequency,
            Shape::Chirp => {
                let x = (tau / self.duration).min(1.0);
                self.frequency + (self.frequency_end - self.frequency) * x
            }
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        for s in Shape::ALL {
            assert_eq!(Shape::from_code(s.code()), Some(s));
        }
        assert_eq!(Shape::from_code(0), None);
        assert_eq!(Shape::from_code(6), None);
    }

    #[test]
    fn step_edge_tolerates_accumulated_time() {
        let s = Signal {
            start_time: 0.05,
            ..Signal::default()
        };
        let t: f64 = (0..500).map(|_| 1e-4).sum();
        assert!(t != 0.05);
        assert_eq!(s.value(t), 1.0);
        assert_eq!(s.value(0.05 - 1e-4), 0.0);
    }

    #[test]
    fn chirp_phase_is_continuous_at_the_end_of_the_sweep() {
        let s = Signal {
            shape: Shape::Chirp,
            start_time: 0.0,
            ..Signal::default()
        };
        let d = s.duration;
        assert!((s.chirp_phase(d + 1e-12) - s.chirp_phase(d)).abs() < 1e-9);
    }
}
