//! The actuator models of the FMU set: plant physics, their integrator,
//! controllers and their design, linear analysis, and the FMU model types
//! that bind them to variable declarations. Physics, control and analysis
//! hold no FMI types; only `models` declares FMU variables, through the
//! `fmi2-export` crate (re-exported as [`fmi2`]).
//!
//! * `physics`, `solver`: plant equations and their integrator
//! * `signals`: reference signals (step, ramp, sine, chirp, impulse)
//! * `control`: controllers and their design (seed 000 PID tuning, the
//!   critically damped SEA gains of seed 002) and the analysis of the
//!   designed loops
//! * `analysis`: polynomials, transfer functions with exact delays,
//!   margins, step responses, sampled-data loops, seed 000's linear models
//! * `models`: the FMU model types, and the registry of every FMU
//! * `units`: the SI units the models declare

pub mod analysis;
pub mod control;
pub mod models;
pub mod physics;
pub mod signals;
pub mod solver;
pub mod units;

pub use fmi2_export as fmi2;
pub use fmi2_export::{export_fmu, fmi_sys, real_out, real_var};
