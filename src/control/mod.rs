//! Controller design, free of any FMI types.
//!
//! * [`discrete`]: filtered derivatives and delay lines, exact between samples
//! * [`sea_impedance`]: the cascaded impedance/torque controller of seed 002 Fig. 3
//! * [`sea_gains`]: the SEA model constants and the critically damped
//!   impedance/torque gains of seed 002, S(15)-(18), with the paper's
//!   printed Table I for comparison
//!
//! Loop analysis of the designed controllers (margins, step and impedance)
//! lives in [`crate::analysis`].

pub mod discrete;
pub mod sea_gains;
pub mod sea_impedance;

pub use sea_gains::{
    critically_damped_gains, paper_row, GainError, Gains, PrintedRow, SeaModel, PAPER_TABLE1,
};
