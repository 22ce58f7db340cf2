//! Command-line arguments of `actuator-fmus run`.

use std::path::PathBuf;

use super::master::Order;

#[derive(clap::Args)]
pub struct RunArgs {
    /// A system (SYSTEM.ssp) or a single FMU (FMU.fmu).
    pub file: PathBuf,
    /// Stop time [s] (default: the file's DefaultExperiment).
    #[arg(long, allow_negative_numbers = true)]
    pub stop: Option<f64>,
    /// Communication step [s] (default: the file's step, else the smallest
    /// default step of its FMUs).
    #[arg(long, allow_negative_numbers = true)]
    pub step: Option<f64>,
    /// Master order: jacobi (all FMUs read, then all step) or gauss-seidel
    /// (in the system's component order).
    #[arg(long, value_enum, default_value_t = Order::Jacobi)]
    pub order: Order,
    /// Parameter or unconnected input value, after the file's own:
    /// component.variable=value (enumerations by item name or value).
    #[arg(
        long = "set",
        value_name = "COMPONENT.VARIABLE=VALUE",
        value_delimiter = ','
    )]
    pub set: Vec<String>,
    /// Variables to record, component.variable (default: every output).
    #[arg(long, value_name = "COMPONENT.VARIABLE,...", value_delimiter = ',')]
    pub record: Vec<String>,
    /// CSV file for the recorded variables (default: standard output).
    #[arg(long)]
    pub out: Option<PathBuf>,
}
