//! FMI 2.0 Co-Simulation export runtime.

pub mod abi;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod model;
pub mod variables;

pub use instance::{CallError, Instance, Phase};
pub use model::{DefaultExperiment, Documentation, FmuModel, ModelError};
pub use variables::{BaseType, Causality, Enumeration, Kind, Variability, Variable};
