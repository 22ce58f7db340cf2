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
//! * [`sea_loop`]: the SEA under cascaded impedance + torque control of
//!   seed 002 (Zhao, Paine & Sentis): the loops of Fig. 3, their margins
//!   (Table I), closed loop S(14) and impedance S(19)-(23); the gains come
//!   from [`crate::control`]
//!
//! Delays are never replaced by Padé approximants: frequency-domain results
//! evaluate `e^{-j w T}` exactly. Time responses are computed only for
//! delay-free rational models.

pub mod freq;
pub mod poly;
pub mod sea_loop;
pub mod step;
pub mod tf;

pub use nalgebra::Complex;
