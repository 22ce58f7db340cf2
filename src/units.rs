//! SI units used by the FMUs, with their base-unit exponents and the display
//! units engineers expect. One table for every model description.

pub use fmi2_export::units::{DisplayUnit, Unit, NONE};

const fn du(name: &'static str, factor: f64) -> DisplayUnit {
    DisplayUnit::scaled(name, factor)
}

const fn unit(
    name: &'static str,
    quantity: &'static str,
    exponents: [i8; 8],
    display: &'static [DisplayUnit],
) -> Unit {
    Unit::new(name, quantity, exponents, display)
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

//                                              kg  m   s   A  K mol cd rad
pub const ONE: Unit = unit(
    "1",
    "Dimensionless",
    [0, 0, 0, 0, 0, 0, 0, 0],
    &[du("%", 100.0)],
);
pub const SECOND: Unit = unit("s", "Time", [0, 0, 1, 0, 0, 0, 0, 0], &[du("ms", 1e3)]);
pub const HERTZ: Unit = unit("Hz", "Frequency", [0, 0, -1, 0, 0, 0, 0, 0], &[]);
/// A rate of a normalised quantity (a spool's travels per second).
pub const PER_SECOND: Unit = unit("1/s", "Rate", [0, 0, -1, 0, 0, 0, 0, 0], &[]);
pub const METRE: Unit = unit("m", "Position", [0, 1, 0, 0, 0, 0, 0, 0], &[du("mm", 1e3)]);
pub const METRE_PER_SECOND: Unit = unit(
    "m/s",
    "Velocity",
    [0, 1, -1, 0, 0, 0, 0, 0],
    &[du("mm/s", 1e3)],
);
pub const METRE_PER_SECOND_SQUARED: Unit =
    unit("m/s2", "Acceleration", [0, 1, -2, 0, 0, 0, 0, 0], &[]);
pub const NEWTON: Unit = unit("N", "Force", [1, 1, -2, 0, 0, 0, 0, 0], &[du("kN", 1e-3)]);
pub const PASCAL: Unit = unit(
    "Pa",
    "Pressure",
    [1, -1, -2, 0, 0, 0, 0, 0],
    &[du("bar", 1e-5), du("MPa", 1e-6)],
);
pub const NEWTON_PER_METRE: Unit = unit(
    "N/m",
    "TranslationalSpringConstant",
    [1, 0, -2, 0, 0, 0, 0, 0],
    &[du("N/mm", 1e-3)],
);
pub const NEWTON_SECOND_PER_METRE: Unit = unit(
    "N.s/m",
    "TranslationalDampingConstant",
    [1, 0, -1, 0, 0, 0, 0, 0],
    &[],
);
pub const SQUARE_METRE: Unit = unit("m2", "Area", [0, 2, 0, 0, 0, 0, 0, 0], &[du("cm2", 1e4)]);
pub const CUBIC_METRE: Unit = unit(
    "m3",
    "Volume",
    [0, 3, 0, 0, 0, 0, 0, 0],
    &[du("cm3", 1e6), du("l", 1e3)],
);
pub const CUBIC_METRE_PER_SECOND: Unit = unit(
    "m3/s",
    "VolumeFlowRate",
    [0, 3, -1, 0, 0, 0, 0, 0],
    &[du("l/min", 6e4)],
);
pub const KILOGRAM: Unit = unit("kg", "Mass", [1, 0, 0, 0, 0, 0, 0, 0], &[]);
pub const JOULE: Unit = unit("J", "Energy", [1, 2, -2, 0, 0, 0, 0, 0], &[du("kJ", 1e-3)]);
pub const WATT: Unit = unit("W", "Power", [1, 2, -3, 0, 0, 0, 0, 0], &[du("kW", 1e-3)]);
/// Flow per pressure difference: leakage and relief-valve coefficients.
pub const CUBIC_METRE_PER_SECOND_PASCAL: Unit = unit(
    "m3/(s.Pa)",
    "FlowPressureCoefficient",
    [-1, 4, 1, 0, 0, 0, 0, 0],
    &[du("l/(min.bar)", 6e9)],
);
/// Force per pressure: seal friction growing with chamber pressure.
pub const NEWTON_PER_PASCAL: Unit = unit(
    "N/Pa",
    "ForcePressureCoefficient",
    [0, 2, 0, 0, 0, 0, 0, 0],
    &[du("N/bar", 1e5)],
);
pub const RADIAN_PER_SECOND: Unit = unit(
    "rad/s",
    "AngularVelocity",
    [0, 0, -1, 0, 0, 0, 0, 1],
    &[
        du("deg/s", DEG),
        du("rpm", 60.0 / (2.0 * std::f64::consts::PI)),
        // A frequency given as an angular rate (a valve's natural frequency).
        du("Hz", 1.0 / (2.0 * std::f64::consts::PI)),
    ],
);
pub const RADIAN_PER_SECOND_SQUARED: Unit = unit(
    "rad/s2",
    "AngularAcceleration",
    [0, 0, -2, 0, 0, 0, 0, 1],
    &[du("deg/s2", DEG)],
);
// arcmin: harmonic-drive catalogues give torsion and hysteresis in it.
pub const RADIAN: Unit = unit(
    "rad",
    "Angle",
    [0, 0, 0, 0, 0, 0, 0, 1],
    &[du("deg", DEG), du("arcmin", DEG * 60.0)],
);
// N.cm: catalogues give the no-load running and starting torques in it.
pub const NEWTON_METRE: Unit = unit(
    "N.m",
    "Torque",
    [1, 2, -2, 0, 0, 0, 0, 0],
    &[du("N.cm", 100.0)],
);
pub const NEWTON_METRE_PER_RADIAN: Unit = unit(
    "N.m/rad",
    "RotationalSpringConstant",
    [1, 2, -2, 0, 0, 0, 0, -1],
    &[],
);
pub const NEWTON_METRE_SECOND_PER_RADIAN: Unit = unit(
    "N.m.s/rad",
    "RotationalDampingConstant",
    [1, 2, -1, 0, 0, 0, 0, -1],
    &[],
);
pub const KILOGRAM_SQUARE_METRE: Unit =
    unit("kg.m2", "MomentOfInertia", [1, 2, 0, 0, 0, 0, 0, 0], &[]);
pub const VOLT: Unit = unit("V", "Voltage", [1, 2, -3, -1, 0, 0, 0, 0], &[]);
pub const AMPERE: Unit = unit("A", "Current", [0, 0, 0, 1, 0, 0, 0, 0], &[]);
pub const OHM: Unit = unit("Ohm", "Resistance", [1, 2, -3, -2, 0, 0, 0, 0], &[]);
pub const HENRY: Unit = unit(
    "H",
    "Inductance",
    [1, 2, -2, -2, 0, 0, 0, 0],
    &[du("mH", 1e3)],
);
pub const KELVIN: Unit = unit(
    "K",
    "ThermodynamicTemperature",
    [0, 0, 0, 0, 1, 0, 0, 0],
    &[DisplayUnit {
        name: "degC",
        factor: 1.0,
        offset: -273.15,
    }],
);
pub const KELVIN_PER_WATT: Unit = unit("K/W", "ThermalResistance", [-1, -2, 3, 0, 1, 0, 0, 0], &[]);
pub const PER_KELVIN: Unit = unit(
    "1/K",
    "LinearTemperatureCoefficient",
    [0, 0, 0, 0, -1, 0, 0, 0],
    &[],
);
pub const NEWTON_METRE_PER_AMPERE: Unit =
    unit("N.m/A", "TorqueConstant", [1, 2, -2, -1, 0, 0, 0, 0], &[]);
pub const VOLT_SECOND_PER_RADIAN: Unit = unit(
    "V.s/rad",
    "ElectricalTorqueConstant",
    [1, 2, -2, -1, 0, 0, 0, -1],
    &[],
);

// Controller gains of seed 002 Fig. 3 (current per torque, and per torque rate).
pub const AMPERE_PER_NEWTON_METRE: Unit = unit(
    "A/(N.m)",
    "TorqueToCurrentGain",
    [-1, -2, 2, 1, 0, 0, 0, 0],
    &[],
);
pub const AMPERE_SECOND_PER_NEWTON_METRE: Unit = unit(
    "A.s/(N.m)",
    "TorqueRateToCurrentGain",
    [-1, -2, 3, 1, 0, 0, 0, 0],
    &[],
);

// PID gains of the seed 000 controllers (valve command per force, voltage per torque).
pub const PER_NEWTON: Unit = unit("1/N", "ForceToCommandGain", [-1, -1, 2, 0, 0, 0, 0, 0], &[]);
pub const PER_NEWTON_SECOND: Unit = unit(
    "1/(N.s)",
    "ForceIntegralGain",
    [-1, -1, 1, 0, 0, 0, 0, 0],
    &[],
);
pub const SECOND_PER_NEWTON: Unit = unit(
    "s/N",
    "ForceDerivativeGain",
    [-1, -1, 3, 0, 0, 0, 0, 0],
    &[],
);
pub const VOLT_PER_NEWTON_METRE: Unit = unit(
    "V/(N.m)",
    "TorqueToVoltageGain",
    [0, 0, -1, -1, 0, 0, 0, 0],
    &[],
);
pub const VOLT_PER_NEWTON_METRE_SECOND: Unit = unit(
    "V/(N.m.s)",
    "TorqueIntegralGain",
    [0, 0, -2, -1, 0, 0, 0, 0],
    &[],
);
pub const VOLT_SECOND_PER_NEWTON_METRE: Unit = unit(
    "V.s/(N.m)",
    "TorqueDerivativeGain",
    [0, 0, 0, -1, 0, 0, 0, 0],
    &[],
);
