//! A first-order lag, T y' = u - y: the smallest model worth exporting.
//! Everything an FMU needs is here: the state, the one declaration of its
//! variables, parameter checks, initialisation and the step.

use fmi2_export::units::{DisplayUnit, Unit};
use fmi2_export::{
    real_out, real_var, DefaultExperiment, Documentation, FmuModel, ModelError, Provenance,
    Variable,
};
use serde::{Deserialize, Serialize};

const ONE: Unit = Unit::new("1", "Dimensionless", [0; 8], &[]);
const SECOND: Unit = Unit::new(
    "s",
    "Time",
    [0, 0, 1, 0, 0, 0, 0, 0],
    &[DisplayUnit::scaled("ms", 1e3)],
);

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FirstOrder {
    pub u: f64,
    pub y: f64,
    pub time_constant: f64,
    pub y_start: f64,
}

impl Default for FirstOrder {
    /// The start values of the declaration.
    fn default() -> Self {
        FirstOrder {
            u: 0.0,
            y: 0.0,
            time_constant: 0.1,
            y_start: 0.0,
        }
    }
}

static VARIABLES: &[Variable<FirstOrder>] = &[
    real_var!(FirstOrder, "u", 0, ONE, u)
        .input(0.0)
        .describe("Input u"),
    real_out!(FirstOrder, "y", 1, ONE, |m: &FirstOrder| m.y)
        .output()
        .describe("Output y, T y' = u - y"),
    real_var!(FirstOrder, "time_constant", 2, SECOND, time_constant)
        .parameter(0.1)
        .positive()
        .display("ms")
        .describe("Time constant T"),
    real_var!(FirstOrder, "y_start", 3, ONE, y_start)
        .parameter(0.0)
        .describe("y at the start time"),
];

impl FmuModel for FirstOrder {
    const NAME: &'static str = "FirstOrder";
    const DESCRIPTION: &'static str = "First-order lag T y' = u - y (fmi2-export example)";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        tolerance: 1e-6,
        step_size: 1e-2,
    };
    // Printed by `cargo run -p fmi2-export --features xml --example first_order_files`
    // when the declaration changes; fmi2-export's tests check it is current.
    const GUID: &'static str = "{e07daed3-dcb1-5ff7-90d3-7aea47e81b27}";
    const PROVENANCE: Provenance = Provenance {
        author: "fmi2-export example",
        version: "1.0",
        license: "MIT OR Apache-2.0",
        generation_tool: concat!("fmi2-export ", env!("CARGO_PKG_VERSION")),
    };

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    fn documentation() -> Documentation {
        Documentation {
            body_html: "<p>T y' = u - y, solved exactly over each communication step with u held: \
                        y(t + h) = u + (y(t) - u) exp(-h / T).</p>",
            references: &[],
        }
    }

    fn validate(&self) -> Result<(), ModelError> {
        // time_constant > 0 is declared (and so enforced by the runtime);
        // a model checks here only rules between parameters.
        Ok(())
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.y = self.y_start;
        Ok(())
    }

    fn do_step(&mut self, _time: f64, step: f64) -> Result<(), ModelError> {
        self.y = self.u + (self.y - self.u) * (-step / self.time_constant).exp();
        Ok(())
    }
}
