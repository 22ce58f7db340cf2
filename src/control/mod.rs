//! Controller design, free of any FMI types.
//!
//! * [`discrete`]: filtered derivatives and delay lines, exact between samples
//! * [`pid`]: the discrete PID of the seed 000 force/torque controllers
//!   (sample at step start, hold over the step, clamping anti-windup)
//! * [`pid_tuning`]: seed 000's tuning rule, the fastest non-oscillatory
//!   sampled loop with at least 60 deg phase margin
//! * [`sea_impedance`]: the cascaded impedance/torque controller of seed 002 Fig. 3
//! * [`sea_gains`]: the SEA model constants and the critically damped
//!   impedance/torque gains of seed 002, S(15)-(18), with the paper's
//!   printed Table I for comparison
//!
//! Loop analysis of the designed controllers (margins, step and impedance)
//! lives in [`crate::analysis`].

pub mod discrete;
pub mod load_compensation;
pub mod pid;
pub mod pid_tuning;
pub mod sea_gains;
pub mod sea_impedance;
pub mod tuned_pid;

pub use sea_gains::{
    critically_damped_gains, paper_row, GainError, Gains, PrintedRow, SeaModel, PAPER_TABLE1,
};
