//! The ReferenceSignal FMU: declaration of its variables and one sample of
//! `signals::Signal` per communication point, so a master can drive a closed
//! loop without an input file.

use serde::{Deserialize, Serialize};

use crate::fmi2::{
    DefaultExperiment, Documentation, Enumeration, FmuModel, ModelError, Provenance, Variable,
};
use crate::signals::{Shape, Signal};
use crate::units::*;
use crate::{real_out, real_var};

static SHAPE: Enumeration = Enumeration {
    name: "SignalShape",
    items: &[
        ("step", Shape::Step.code(), "offset + amplitude from start_time on"),
        (
            "ramp",
            Shape::Ramp.code(),
            "rises linearly by amplitude over duration from start_time, then holds",
        ),
        (
            "sine",
            Shape::Sine.code(),
            "offset + amplitude sin(2 pi frequency (t - start_time)) from start_time on",
        ),
        (
            "chirp",
            Shape::Chirp.code(),
            "sine whose frequency sweeps linearly from frequency to frequency_end over duration, then stays at frequency_end",
        ),
        (
            "impulse",
            Shape::Impulse.code(),
            "rectangle of area amplitude and width pulse_width from start_time",
        ),
    ],
};

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ReferenceSignal {
    /// The shape's Enumeration value, as the master sets it.
    pub shape: i32,
    pub p: Signal,
    /// The current communication point.
    pub time: f64,
    pub value: f64,
    pub frequency_now: f64,
}

impl Default for ReferenceSignal {
    fn default() -> Self {
        ReferenceSignal {
            shape: Shape::Step.code(),
            p: Signal::default(),
            time: 0.0,
            value: 0.0,
            frequency_now: 0.0,
        }
    }
}

type R = ReferenceSignal;

static VARIABLES: &[Variable<R>] = &[
    // Outputs
    real_out!(R, "signal", 10, NONE, |m: &R| m.value)
        .output()
        .describe(
            "The signal at the current communication point; no unit: it takes the unit of the input it drives",
        ),
    real_out!(R, "instantaneous_frequency", 11, HERTZ, |m: &R| m.frequency_now)
        .output()
        .describe("Frequency of a sine or chirp at the current communication point (0 for other shapes)"),
    // Parameters
    crate::fmi2::Variable::<R>::integer(
        "shape",
        100,
        |m: &R| m.shape,
        Some(|m: &mut R, v: i32| m.shape = v),
    )
    .parameter_int(Shape::Step.code())
    .enumeration(&SHAPE)
    .describe("Signal shape: step, ramp, sine, chirp or impulse"),
    real_var!(R, "amplitude", 101, NONE, p.amplitude)
        .parameter(1.0)
        .describe("Step or ramp height, sine or chirp amplitude, impulse area (in the driven input's unit; times s for the impulse)"),
    real_var!(R, "offset", 102, NONE, p.offset)
        .parameter(0.0)
        .describe("Value before start_time, added to every shape after it"),
    real_var!(R, "start_time", 103, SECOND, p.start_time)
        .parameter(0.1)
        .describe("When the step, ramp, sine, chirp or impulse begins"),
    real_var!(R, "frequency", 104, HERTZ, p.frequency)
        .parameter(1.0)
        .non_negative()
        .describe("Sine frequency; chirp frequency at start_time"),
    real_var!(R, "frequency_end", 105, HERTZ, p.frequency_end)
        .parameter(10.0)
        .non_negative()
        .describe("Chirp frequency at start_time + duration"),
    real_var!(R, "duration", 106, SECOND, p.duration)
        .parameter(1.0)
        .positive()
        .describe("Ramp rise time; chirp sweep time; must be positive"),
    real_var!(R, "pulse_width", 107, SECOND, p.pulse_width)
        .parameter(1e-3)
        .display("ms")
        .positive()
        .describe("Impulse width; the area is exact when it is a whole number of communication steps"),
];

impl ReferenceSignal {
    fn sample(&mut self) {
        self.value = self.p.value(self.time);
        self.frequency_now = self.p.instantaneous_frequency(self.time);
    }
}

impl FmuModel for ReferenceSignal {
    const GUID: &str = super::guids::REFERENCE_SIGNAL;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = "ReferenceSignal";
    const DESCRIPTION: &'static str =
        "Reference signal for closed-loop experiments: step, ramp, sine, linear chirp or rectangular impulse";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        tolerance: 1e-6,
        step_size: 1e-4,
    };

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    fn documentation() -> Documentation {
        Documentation {
            body_html: include_str!("reference_signal.html"),
            references: &[
                "Modelica Standard Library, Modelica.Blocks.Sources (Step, Ramp, Sine): the conventions followed \
                 for offset, start time and ramp duration.",
                "MODELISAR consortium and Modelica Association, \"Functional Mock-up Interface for Model Exchange and \
                 Co-Simulation\", version 2.0, 2014.",
            ],
        }
    }

    fn validate(&self) -> Result<(), ModelError> {
        // fmi2SetInteger refuses a value that is not an item of the
        // enumeration; fmi2DeSerializeFMUstate checks only Reals against
        // their declarations, so a forged state's shape is caught here.
        // The Real parameters' ranges are declared and enforced on set.
        if Shape::from_code(self.shape).is_none() {
            return Err(ModelError::parameter(
                "shape",
                self.shape as f64,
                "must be 1 (step) to 5 (impulse)",
            ));
        }
        Ok(())
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.p.shape = Shape::from_code(self.shape).unwrap_or_default();
        self.sample();
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError> {
        self.time = time + step;
        self.sample();
        Ok(())
    }

    fn set_start_time(&mut self, time: f64) {
        self.time = time;
    }
}
