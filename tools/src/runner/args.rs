//! Command-line arguments of `actuator-fmus run` (and the simulation
//! options `sweep` shares with it).

use std::path::PathBuf;

use super::inputs::Interpolation;
use super::master::{FirstInputs, Order};

/// How to simulate: time span, step, master order, values and inputs.
#[derive(clap::Args, Debug, Clone)]
pub struct SimArgs {
    /// Stop time [s] (default: the file's DefaultExperiment).
    // Hyphen values: `-1e-4` is a value to refuse with a reason, not an
    // unknown option.
    #[arg(long, allow_hyphen_values = true)]
    pub stop: Option<f64>,
    /// Communication step [s] (default: the file's step, else the smallest
    /// default step of its FMUs). A step that does not divide the run
    /// shortens the last one to end at the stop time, and says so.
    #[arg(long, allow_hyphen_values = true)]
    pub step: Option<f64>,
    /// Master order: jacobi (all FMUs read, then all step) or gauss-seidel
    /// (in the system's component order).
    #[arg(long, value_enum, default_value_t = Order::Jacobi)]
    pub order: Order,
    /// What connected inputs hold in the first step: the initial values of
    /// the outputs they are connected to, set after initialisation
    /// (outputs) or already in Initialization Mode so that the FMUs
    /// initialise with them (propagated, as libcosim), or zero (fmpy's
    /// simulate_ssp).
    #[arg(long, value_enum, default_value_t = FirstInputs::Outputs)]
    pub first_inputs: FirstInputs,
    /// Parameter or unconnected input value, after the file's own:
    /// component.variable=value (enumerations by item name or value; a Real
    /// in its unit or a display unit it declares: "plant.supply_pressure=160 bar").
    #[arg(
        long = "set",
        value_name = "COMPONENT.VARIABLE=VALUE",
        value_delimiter = ','
    )]
    pub set: Vec<String>,
    /// Drive unconnected inputs from a CSV file: a `time` column [s],
    /// strictly increasing and covering the run, then one column per input
    /// named component.variable.
    #[arg(long, value_name = "FILE.csv")]
    pub input: Option<PathBuf>,
    /// How --input values between two rows are taken: linear interpolation
    /// or hold (the last row at or before the time).
    #[arg(long, value_enum, default_value_t = Interpolation::Linear)]
    pub interpolation: Interpolation,
    /// For deliberate model-error studies: a --set or --vary of a plant
    /// parameter leaves the controllers' copies of it alone, and copies
    /// that differ from the plant are not warned about.
    #[arg(long)]
    pub model_error: bool,
}

#[derive(clap::Args)]
pub struct RunArgs {
    /// A system (SYSTEM.ssp) or a single FMU (FMU.fmu).
    pub file: PathBuf,
    #[command(flatten)]
    pub sim: SimArgs,
    /// Variables to record, component.variable (default: every output).
    #[arg(long, value_name = "COMPONENT.VARIABLE,...", value_delimiter = ',')]
    pub record: Vec<String>,
    /// Time between CSV rows [s], a multiple of the step (default: every
    /// step): rows at start + k DT, as every n-th row of the every-step
    /// run, and the stop time.
    #[arg(long, value_name = "DT", allow_hyphen_values = true)]
    pub output_interval: Option<f64>,
    /// CSV file for the recorded variables (default: standard output).
    #[arg(long)]
    pub out: Option<PathBuf>,
}
