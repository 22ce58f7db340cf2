//! Controller design, free of any FMI types.
//!
//! * [`discrete`]: filtered derivatives and delay lines, exact between samples
//! * [`pid`]: the discrete PID of the seed 000 force/torque controllers
//!   (sample at step start, hold over the step, clamping anti-windup)
//! * [`pid_tuning`]: seed 000's tuning rule, the fastest non-oscillatory
//!   sampled loop with at least 60 deg phase margin
//! * [`sea_impedance`]: the cascaded impedance/torque controller of seed 002 Fig. 3
//! * [`sea_gains`]: the critically damped impedance/torque gains of
//!   seed 002, S(15)-(18), designed on the plant's own model
//!   ([`crate::physics::sea::Parameters`]), with the paper's printed
//!   Table I for comparison
//! * [`sea_loop`]: the analysis of the designed SEA loop: the loops of
//!   Fig. 3 with filters and exact delays, their margins (Table I), the
//!   closed loop S(14) and the impedance S(19)-(23)
//!
//! Control stands on [`crate::analysis`] (polynomials, transfer functions,
//! margins, sampled loops) and [`crate::physics`], never the other way round.

pub mod discrete;
pub mod load_compensation;
pub mod pid;
pub mod pid_tuning;
pub mod sea_gains;
pub mod sea_impedance;
pub mod sea_loop;
pub mod tuned_pid;

pub use sea_gains::{
    critically_damped_gains, paper_row, GainError, Gains, PrintedRow, PAPER_TABLE1,
};
