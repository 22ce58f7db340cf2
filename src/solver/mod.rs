//! ODE integration for the plant models.

mod dopri5;

pub use dopri5::{integrate, SolverError, StepControl, Tolerances};
