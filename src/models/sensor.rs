//! The sensor FMUs: one generic model, [`Sensor<Q>`], and one registered
//! FMU per measured quantity (AngleSensor, PositionSensor, ForceSensor,
//! TorqueSensor, PressureSensor), so that the units match on every SSP
//! connection. A [`Quantity`] supplies the name, GUID, unit and display
//! unit; AngleSensor adds the Integer parameter counts_per_revolution.
//! The chain itself is `physics::sensor`.

use std::f64::consts::TAU;
use std::marker::PhantomData;
use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::fmi2::{DefaultExperiment, Documentation, FmuModel, ModelError, Provenance, Variable};
use crate::physics::sensor::{Noise, Parameters, State};
use crate::units::*;

/// What one sensor FMU measures.
pub trait Quantity:
    Clone + Default + std::fmt::Debug + Serialize + for<'de> Deserialize<'de> + Send + 'static
{
    const NAME: &'static str;
    const GUID: &'static str;
    const DESCRIPTION: &'static str;
    const UNIT: &'static Unit;
    const DISPLAY_UNIT: Option<&'static str>;
    /// An encoder: the resolution may be given as counts per revolution.
    const COUNTS: bool = false;
    /// The declaration of this quantity's FMU (a static per quantity:
    /// statics in generic functions are shared by all instantiations).
    fn variables() -> &'static [Variable<Sensor<Self>>];
}

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Sensor<Q: Quantity> {
    pub p: Parameters,
    /// AngleSensor: resolution = 2 pi / counts; 0 = resolution as given.
    pub counts_per_revolution: i32,
    /// The measured signal at this communication point.
    pub signal: f64,
    pub s: State,
    /// The generator's position: a cache rebuilt from (seed, step).
    #[serde(skip)]
    noise: Noise,
    #[serde(skip)]
    quantity: PhantomData<Q>,
}

impl<Q: Quantity> Sensor<Q> {
    /// The quantisation step in use.
    pub fn resolution(&self) -> f64 {
        if Q::COUNTS && self.counts_per_revolution > 0 {
            TAU / self.counts_per_revolution as f64
        } else {
            self.p.resolution
        }
    }

    pub fn measured(&self) -> f64 {
        let x = self.s.filtered(&self.p, self.signal);
        self.p.output(x, self.s.noise, self.resolution())
    }

    fn draw_noise(&mut self) {
        self.s.noise = if self.p.noise_std_dev > 0.0 {
            self.noise.sample(self.p.seed, self.s.step)
        } else {
            0.0
        };
    }
}

fn real<Q: Quantity>(
    name: &'static str,
    vr: u32,
    unit: &'static Unit,
    get: fn(&Sensor<Q>) -> f64,
    set: fn(&mut Sensor<Q>, f64),
) -> Variable<Sensor<Q>> {
    Variable::real(name, vr, unit, get, Some(set))
}

/// With the quantity's display unit, if it has one.
fn shown<M>(v: Variable<M>, display: Option<&'static str>) -> Variable<M> {
    match display {
        Some(d) => v.display(d),
        None => v,
    }
}

/// The declaration every sensor shares, in the quantity's unit.
pub fn declare<Q: Quantity>() -> Vec<Variable<Sensor<Q>>> {
    let (unit, du) = (Q::UNIT, Q::DISPLAY_UNIT);
    let ideal = Parameters::IDEAL;
    let mut v = vec![
        shown(real::<Q>("signal", 0, unit, |m| m.signal, |m, x| m.signal = x).input(0.0), du)
            .describe("The true value of the measured quantity (connect the plant's output)"),
        shown(Variable::real("measured", 10, unit, |m: &Sensor<Q>| m.measured(), None).output(), du)
            .feedthrough(&["signal"])
            .describe("clip(quantise(gain * lag(delay(signal)) + offset + noise)): what the sensor reports"),
        real::<Q>("gain", 100, &ONE, |m| m.p.gain, |m, x| m.p.gain = x)
            .parameter(ideal.gain)
            .describe("Scale factor error of the sensor: 1 = exact"),
        shown(real::<Q>("offset", 101, unit, |m| m.p.offset, |m, x| m.p.offset = x).parameter(ideal.offset), du)
            .describe("Offset (bias) added to the scaled signal"),
        real::<Q>("bandwidth", 102, &HERTZ, |m| m.p.bandwidth, |m, x| m.p.bandwidth = x)
            .parameter(ideal.bandwidth)
            .non_negative()
            .describe("Corner frequency f of a first-order lag y' = 2 pi f (x - y), exact over each step, starting at the first input; 0 = none"),
        real::<Q>("delay", 103, &SECOND, |m| m.p.delay, |m, x| m.p.delay = x)
            .parameter(ideal.delay)
            .display("ms")
            .non_negative()
            .describe("Transport delay: the input of round(delay / h) steps earlier (the first input before that); 0 = none"),
        shown(real::<Q>("noise_std_dev", 104, unit, |m| m.p.noise_std_dev, |m, x| m.p.noise_std_dev = x).parameter(ideal.noise_std_dev), du)
            .non_negative()
            .describe("Standard deviation of Gaussian white noise, one sample per communication point, reproducible from seed and the step count; 0 = none"),
        Variable::integer("seed", 105, |m: &Sensor<Q>| m.p.seed, Some(|m: &mut Sensor<Q>, x| m.p.seed = x))
            .parameter_int(ideal.seed)
            .describe("Key of the counter-based noise generator (ChaCha8): the same seed gives the same samples in every run, thread and restored state"),
        shown(real::<Q>("resolution", 106, unit, |m| m.p.resolution, |m, x| m.p.resolution = x).parameter(ideal.resolution), du)
            .non_negative()
            .describe("Quantisation step: the output is rounded to the nearest multiple; 0 = none"),
        shown(real::<Q>("minimum", 107, unit, |m| m.p.minimum, |m, x| m.p.minimum = x).parameter(ideal.minimum), du)
            .describe("Lower end of the range: the output saturates there (default 1e300: no limit)"),
        shown(real::<Q>("maximum", 108, unit, |m| m.p.maximum, |m, x| m.p.maximum = x).parameter(ideal.maximum), du)
            .describe("Upper end of the range: the output saturates there (default 1e300: no limit)"),
    ];
    if Q::COUNTS {
        v.push(
            Variable::integer(
                "counts_per_revolution",
                109,
                |m: &Sensor<Q>| m.counts_per_revolution,
                Some(|m: &mut Sensor<Q>, x| m.counts_per_revolution = x),
            )
            .parameter_int(0)
            .range_int(0, 1 << 30)
            .describe("Encoder counts per revolution: resolution = 2 pi / counts (a 14-bit encoder: 16384); 0 = resolution as given"),
        );
    }
    v
}

impl<Q: Quantity> FmuModel for Sensor<Q> {
    const GUID: &str = Q::GUID;
    const PROVENANCE: Provenance = super::PROVENANCE;
    const NAME: &'static str = Q::NAME;
    const DESCRIPTION: &'static str = Q::DESCRIPTION;
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.3,
        tolerance: 1e-7,
        step_size: 1e-4,
    };

    fn variables() -> &'static [Variable<Self>] {
        Q::variables()
    }

    fn documentation() -> Documentation {
        Documentation {
            body_html: include_str!("sensor.html"),
            references: &[
                "D. J. Bernstein, \"ChaCha, a variant of Salsa20\", SASC workshop, 2008.",
                "G. E. P. Box, M. E. Muller, \"A note on the generation of random normal deviates\", \
                 The Annals of Mathematical Statistics 29(2), 1958.",
            ],
        }
    }

    fn validate(&self) -> Result<(), ModelError> {
        let p = &self.p;
        // Both are finite (the runtime refuses others on set).
        if p.minimum >= p.maximum {
            return Err(ModelError::new(format!(
                "minimum = {} must be below maximum = {}",
                p.minimum, p.maximum
            )));
        }
        if Q::COUNTS && self.counts_per_revolution > 0 && p.resolution > 0.0 {
            return Err(ModelError::new(format!(
                "resolution = {} and counts_per_revolution = {} both set the quantisation step: set one (the other 0)",
                p.resolution, self.counts_per_revolution
            )));
        }
        Ok(())
    }

    fn initialize(&mut self) -> Result<(), ModelError> {
        self.s = State::default();
        self.draw_noise();
        Ok(())
    }

    fn do_step(&mut self, _time: f64, step: f64) -> Result<(), ModelError> {
        let mut next = self.s.clone();
        next.advance(&self.p, self.signal, step)
            .map_err(ModelError::new)?;
        self.s = next;
        self.draw_noise();
        Ok(())
    }
}

macro_rules! quantity {
    ($q:ident, $alias:ident, $name:literal, $guid:ident, $unit:ident, $display:expr, $counts:expr, $what:literal) => {
        #[derive(Debug, Clone, Default, Serialize, Deserialize)]
        pub struct $q;

        impl Quantity for $q {
            const NAME: &'static str = $name;
            const GUID: &'static str = super::guids::$guid;
            const DESCRIPTION: &'static str = concat!(
                "Measurement chain for ",
                $what,
                ": gain, offset, lag, delay, Gaussian noise, quantisation, range"
            );
            const UNIT: &'static Unit = &$unit;
            const DISPLAY_UNIT: Option<&'static str> = $display;
            const COUNTS: bool = $counts;
            fn variables() -> &'static [Variable<Sensor<Self>>] {
                static V: LazyLock<Vec<Variable<Sensor<$q>>>> = LazyLock::new(declare::<$q>);
                &V
            }
        }

        pub type $alias = Sensor<$q>;
    };
}

quantity!(
    Angle,
    AngleSensor,
    "AngleSensor",
    ANGLE_SENSOR,
    RADIAN,
    Some("deg"),
    true,
    "an angle (an encoder)"
);
quantity!(
    Position,
    PositionSensor,
    "PositionSensor",
    POSITION_SENSOR,
    METRE,
    Some("mm"),
    false,
    "a position"
);
quantity!(
    Force,
    ForceSensor,
    "ForceSensor",
    FORCE_SENSOR,
    NEWTON,
    None,
    false,
    "a force (a load cell)"
);
quantity!(
    Torque,
    TorqueSensor,
    "TorqueSensor",
    TORQUE_SENSOR,
    NEWTON_METRE,
    None,
    false,
    "a torque"
);
quantity!(
    Pressure,
    PressureSensor,
    "PressureSensor",
    PRESSURE_SENSOR,
    PASCAL,
    Some("bar"),
    false,
    "a pressure"
);
