//! Pure-Rust linear analysis for the actuator models, free of any FMI types.
//!
//! * [`poly`]: real polynomials (ascending coefficients), roots, closed-form
//!   real roots of quadratics and cubics
//! * [`tf`]: transfer functions `num/den * e^{-T s}` with exact delays, and
//!   pointwise block-diagram helpers for loops that contain delays
//! * [`freq`]: log grids, Bode data, crossovers, phase and gain margins,
//!   closed-loop bandwidth
//! * [`step`]: exact (zero-order-hold) step responses of rational models,
//!   settling time, rise time, overshoot
//! * [`sampled`]: sampled-data loops at a communication step: exact ZOH
//!   plants evaluated on the unit circle, the one-step controller delay,
//!   margins, closed-loop poles and step responses with a proven horizon
//! * [`hydraulic_linear`]: seed 000's linearised hydraulic force dynamics,
//!   H(5), H(10), H(12)-H(16), with the spool in series
//! * [`electric_linear`]: seed 000's voltage-to-torque dynamics H(7), the
//!   compensated form H(11) and the open-loop poles of Fig. 8
//!
//! The analysis stands on the plant physics only; the analysis of a
//! designed controller's loop lives with its design in the control layer
//! (the SEA loop of seed 002 in `control::sea_loop`).
//!
//! Delays are never replaced by Padé approximants: frequency-domain results
//! evaluate `e^{-j w T}` exactly. Time responses are computed only for
//! delay-free rational models.

pub mod electric_linear;
pub mod freq;
pub mod hydraulic_linear;
pub mod poly;
pub mod sampled;
pub mod spring_mass;
pub mod step;
pub mod tf;

pub use nalgebra::Complex;
