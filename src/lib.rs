//! FMI 2.0 Co-Simulation FMUs for force, torque and impedance control of
//! robot actuators, reproducing seed papers 000 (load motion compensation)
//! and 002 (SEA impedance control).
//!
//! * `fmi2`: the export runtime (state machine, checks, C ABI, FMU state)
//! * `model_description`: modelDescription.xml from a model's declaration
//! * `packaging`: .fmu archives with generated documentation
//! * `physics`, `solver`: plant equations and their integrator
//! * `models`: FMU model types binding physics to a declaration
//! * `analysis`: polynomials, transfer functions with exact delays, margins,
//!   step responses, and the SEA loop analysis of seed 002
//! * `control`: controller design (critically damped SEA gains, seed 002)
//! * `signals`: reference signals (step, ramp, sine, chirp, impulse)

pub mod analysis;
pub mod control;
pub mod fmi2;
pub mod model_description;
pub mod models;
pub mod packaging;
pub mod physics;
pub mod signals;
pub mod solver;
pub mod units;

pub use fmi_sys;
