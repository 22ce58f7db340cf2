//! ODE integration for the plant models: explicit Dormand–Prince 5(4)
//! ([`integrate`]) and, for equations with a stiff diagonal term, the
//! linearly implicit Rosenbrock-W method ROS34PW2 ([`rosenbrock`]).

mod dopri5;
pub mod rosenbrock;
mod step_size;

pub use dopri5::{integrate, SolverError, StepControl, Tolerances};
