//! What a model type provides to the FMI 2.0 export runtime. Models hold
//! physics and control only; the runtime owns the state machine, argument
//! checks, logging and FMU state.

use serde::{de::DeserializeOwned, Serialize};

use super::Variable;

/// A failure a model reports; the runtime logs `message` and returns fmi2Error.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError {
    pub message: String,
}

impl ModelError {
    pub fn new(message: impl Into<String>) -> Self {
        ModelError {
            message: message.into(),
        }
    }

    /// A parameter outside its physical range.
    pub fn parameter(name: &str, value: f64, reason: &str) -> Self {
        ModelError::new(format!("parameter {name} = {value} is invalid: {reason}"))
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ModelError {}

/// `<DefaultExperiment>` of the model description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub tolerance: f64,
    pub step_size: f64,
}

/// Who made the model: the model description's author, version, license
/// and generationTool attributes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Provenance {
    pub author: &'static str,
    pub version: &'static str,
    pub license: &'static str,
    pub generation_tool: &'static str,
}

/// Text of the generated documentation/index.html; the variable table is
/// added from the declaration.
pub struct Documentation {
    /// HTML fragment: what the model is, its equations, its solver and error.
    pub body_html: &'static str,
    /// Literature the model follows.
    pub references: &'static [&'static str],
}

/// A model that can be exported as an FMI 2.0 Co-Simulation FMU.
///
/// Contract: getters of outputs are valid after `initialize`; `do_step`
/// either succeeds or leaves the model exactly as it was.
pub trait FmuModel: Clone + Default + Serialize + DeserializeOwned + Send + 'static {
    /// modelIdentifier and modelName.
    const NAME: &'static str;
    const DESCRIPTION: &'static str;
    const DEFAULT_EXPERIMENT: DefaultExperiment;
    /// The GUID of the model description, `{...}`: written by the tool that
    /// generates modelDescription.xml (`model_description::guid`, feature
    /// `xml`), so an FMU binary holds a constant and no XML code.
    const GUID: &'static str;
    const PROVENANCE: Provenance;

    fn variables() -> &'static [Variable<Self>];
    fn documentation() -> Documentation;

    /// Check parameters against their physical ranges and each other.
    fn validate(&self) -> Result<(), ModelError>;
    /// Compute the initial state (and any tuned quantities) from validated
    /// parameters and the current inputs. Called again, on the model it
    /// left, whenever the master sets a value in Initialization Mode after
    /// reading one (FMI 2.0 section 4.2.4), so it must not depend on its
    /// own earlier result.
    fn initialize(&mut self) -> Result<(), ModelError>;
    /// Advance from `time` by `step` seconds with inputs held constant.
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError>;

    /// The relative tolerance a master passed to fmi2SetupExperiment, for
    /// models with an error-controlled integrator.
    fn set_tolerance(&mut self, _relative: f64) {}

    /// The startTime a master passed to fmi2SetupExperiment, for models
    /// whose outputs at initialisation depend on the time (a reference
    /// signal); `initialize` runs after it.
    fn set_start_time(&mut self, _time: f64) {}

    /// A warning the last `do_step` raised (a limit crossed), taken once:
    /// the runtime logs it in the category logStatusWarning.
    fn take_warning(&mut self) -> Option<String> {
        None
    }
}
