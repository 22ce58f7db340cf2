//! Export a Rust model as an FMI 2.0 Co-Simulation FMU.
//!
//! A model implements [`FmuModel`]: it declares each variable once
//! ([`Variable`]: name, value reference, causality, variability, unit,
//! start, constraint, description) and provides `validate`, `initialize`
//! and `do_step`. [`export_fmu!`] then exports the complete FMI 2.0 CS
//! function set for it from a `cdylib`; the runtime owns the state machine
//! ([`states`]), every argument check, logging, and FMU state
//! save/restore/serialisation. With the `xml` feature,
//! [`model_description`] writes the model's modelDescription.xml and
//! [`documentation`] its documentation/index.html from the same
//! declaration.
//!
//! The crate knows nothing about any particular model; `examples/` holds a
//! minimal one (see README.md).

pub mod abi;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod model;
pub mod states;
pub mod units;
pub mod variables;

#[cfg(feature = "xml")]
pub mod documentation;
#[cfg(feature = "xml")]
pub mod model_description;

pub use instance::{CallError, Instance, Phase};
pub use model::{DefaultExperiment, Documentation, FmuModel, ModelError, Provenance};
pub use variables::{format_real, BaseType, Causality, Enumeration, Kind, Variability, Variable};

pub use fmi_sys;
