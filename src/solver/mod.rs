//! ODE integration for the plant models: explicit Dormand–Prince 5(4)
//! ([`integrate`]) and, for equations with a stiff diagonal term, the
//! linearly implicit Rosenbrock-W method ROS34PW2 ([`rosenbrock`]); the
//! exact step of a linear plant with held inputs ([`zoh`]).

mod dopri5;
pub mod rosenbrock;
mod step_size;
pub mod zoh;

pub use dopri5::{integrate, master_rtol, SolverError, StepControl, Tolerances};
