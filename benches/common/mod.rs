//! What both benches drive through the exported C functions: an FMU
//! instantiated and initialised with some parameters, then one
//! `fmi2SetReal` (its inputs) + `fmi2DoStep(0.1 ms)` + `fmi2GetReal` (every
//! real output) per step; and the benchmark cases, the defaults and every
//! effect on, of HydraulicActuator and HydraulicPowerUnit.

use std::ffi::CString;
use std::ptr::null_mut;

use actuator_fmus::fmi2::abi;
use actuator_fmus::fmi2::{Causality, FmuModel, Kind};
use actuator_fmus::fmi_sys::fmi2::*;

pub fn real_vrs<M: FmuModel>(causality: Causality) -> Vec<u32> {
    M::variables()
        .iter()
        .filter(|v| v.causality == causality && matches!(v.kind, Kind::Real { .. }))
        .map(|v| v.value_reference)
        .collect()
}

// The tests' helpers; the benches use their value-reference lookup.
#[path = "../../tests/common/mod.rs"]
mod tests_common;
pub use tests_common::vr;

/// A slow square wave (2.5 Hz) that keeps the models moving but bounded.
pub fn square(t: f64, amplitude: f64) -> f64 {
    if (t * 5.0) as i64 % 2 == 0 {
        amplitude
    } else {
        -amplitude
    }
}

/// A parameter value set in Initialization Mode.
#[derive(Clone, Copy)]
pub enum Start {
    Real(&'static str, f64),
    Integer(&'static str, i32),
    Boolean(&'static str, bool),
}

/// The values of `inputs` at time t.
pub type Schedule = fn(f64) -> [f64; 2];

/// One benchmark case: an FMU's parameters and input signals.
#[derive(Clone, Copy)]
pub struct Case {
    pub name: &'static str,
    pub starts: &'static [Start],
    /// Real inputs set every step (one or two).
    pub inputs: &'static [&'static str],
    pub schedule: Schedule,
}

/// An FMU through its C ABI, initialised, stepped at h = 0.1 ms.
pub struct CAbi<M: FmuModel> {
    comp: fmi2Component,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    pub values: Vec<f64>,
    schedule: Schedule,
    t: f64,
    _strings: [CString; 3],
    _callbacks: Box<fmi2CallbackFunctions>,
    _model: std::marker::PhantomData<M>,
}

pub const H: f64 = 1e-4;

impl<M: FmuModel> CAbi<M> {
    pub fn new(case: &Case) -> Self {
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(actuator_fmus::fmi_sys::fmi2::logger::callback_logger_handler),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: null_mut(),
        });
        let strings = [
            CString::new("bench").unwrap(),
            CString::new(M::GUID).unwrap(),
            CString::new("file:///tmp/").unwrap(),
        ];
        let comp = unsafe {
            abi::instantiate::<M>(
                strings[0].as_ptr(),
                fmi2Type_fmi2CoSimulation,
                strings[1].as_ptr(),
                strings[2].as_ptr(),
                &*callbacks,
                0,
                0,
            )
        };
        assert!(!comp.is_null());
        unsafe {
            assert_eq!(abi::enter_initialization_mode::<M>(comp), fmi2Status_fmi2OK);
            for start in case.starts {
                let status = match *start {
                    Start::Real(n, x) => abi::set_real::<M>(comp, &vr::<M>(n), 1, &x),
                    Start::Integer(n, x) => abi::set_integer::<M>(comp, &vr::<M>(n), 1, &x),
                    Start::Boolean(n, x) => {
                        abi::set_boolean::<M>(comp, &vr::<M>(n), 1, &(x as fmi2Boolean))
                    }
                };
                assert_eq!(status, fmi2Status_fmi2OK, "{}: a start value", case.name);
            }
            assert_eq!(abi::exit_initialization_mode::<M>(comp), fmi2Status_fmi2OK);
        }
        let outputs = real_vrs::<M>(Causality::Output);
        CAbi {
            comp,
            inputs: case.inputs.iter().map(|n| vr::<M>(n)).collect(),
            values: vec![0.0; outputs.len()],
            outputs,
            schedule: case.schedule,
            t: 0.0,
            _strings: strings,
            _callbacks: callbacks,
            _model: std::marker::PhantomData,
        }
    }

    /// fmi2SetReal, fmi2DoStep(0.1 ms), fmi2GetReal; panics on a failed step.
    #[inline]
    pub fn step(&mut self) {
        let u = (self.schedule)(self.t);
        unsafe {
            abi::set_real::<M>(
                self.comp,
                self.inputs.as_ptr(),
                self.inputs.len(),
                u.as_ptr(),
            );
            let status = abi::do_step::<M>(self.comp, self.t, H);
            assert_eq!(status, fmi2Status_fmi2OK, "doStep at t = {}", self.t);
            abi::get_real::<M>(
                self.comp,
                self.outputs.as_ptr(),
                self.outputs.len(),
                self.values.as_mut_ptr(),
            );
        }
        self.t += H;
    }
}

impl<M: FmuModel> Drop for CAbi<M> {
    fn drop(&mut self) {
        unsafe { abi::free_instance::<M>(self.comp) };
    }
}

/// The first input only, as the doStep benches of every FMU set it.
const VALVE: &[&str] = &["valve_command"];
const VALVE_AND_FORCE: &[&str] = &["valve_command", "external_force"];
const DEMAND: &[&str] = &["supply_flow"];

/// HydraulicActuator with every effect of tests/hydraulic_extensions.rs and
/// tests/hydraulic_datasheet.rs on: underlap, leakage, relief valves,
/// 0.5 % air, Coulomb, Stribeck and seal friction as LuGre, a tank
/// pressure, make-up valves, a spool velocity limit, a 2:1-ratio valve,
/// a double rod, start_in_equilibrium.
const HA_EVERY_EFFECT: &[Start] = &[
    Start::Real("valve_underlap", 0.02),
    Start::Real("piston_leakage", 1e-13),
    Start::Real("relief_pressure", 20e6),
    Start::Real("air_fraction", 0.005),
    Start::Real("coulomb_friction", 50.0),
    Start::Real("breakaway_friction", 75.0),
    Start::Real("breakaway_velocity", 1e-3),
    Start::Real("friction_pressure_coefficient", 1e-6),
    Start::Real("tank_pressure", 2e5),
    Start::Real("makeup_flow_gain", 1e-9),
    Start::Real("spool_velocity_limit", 100.0),
    Start::Real("flow_ratio_b", 0.5),
    Start::Real("rod_diameter_a", 0.005),
    Start::Integer("friction_model", 2),
    Start::Boolean("start_in_equilibrium", true),
];

const LPM: f64 = 1.0 / 60_000.0;

pub const HA_DEFAULTS: Case = Case {
    name: "HydraulicActuator, defaults (valve +-0.1 at 2.5 Hz)",
    starts: &[],
    inputs: VALVE,
    schedule: |t| [square(t, 0.1), 0.0],
};

pub const HA_EFFECTS: Case = Case {
    name: "HydraulicActuator, every effect on (valve +-0.1 at 2.5 Hz)",
    starts: HA_EVERY_EFFECT,
    inputs: VALVE,
    schedule: |t| [square(t, 0.1), 0.0],
};

/// Near standstill: a small slow valve command and an oscillating external
/// force, so that the load sticks and slips.
pub const HA_EFFECTS_STANDSTILL: Case = Case {
    name: "HydraulicActuator, every effect on near standstill",
    starts: HA_EVERY_EFFECT,
    inputs: VALVE_AND_FORCE,
    schedule: |t| {
        let w = 2.0 * std::f64::consts::PI;
        [0.01 * (w * 2.0 * t).sin(), 100.0 * (w * 3.0 * t).sin()]
    },
};

/// 12 l/min drawn and pushed back at 2.5 Hz against the 10 l/min pump.
pub const PU_DEFAULTS: Case = Case {
    name: "HydraulicPowerUnit, defaults (+-12 l/min at 2.5 Hz)",
    starts: &[],
    inputs: DEMAND,
    schedule: |t| [square(t, 12.0 * LPM), 0.0],
};

/// Every regime of the power unit in a 1.4 s cycle: 40 l/min for 0.4 s
/// closes the relief valve, empties the accumulator through its
/// precharge and draws the line to the -1 bar floor, where a cavity
/// opens; then none for 1 s: the pump refills the cavity, recharges the
/// accumulator and the relief valve opens again.
pub const PU_EVERY_REGIME: Case = Case {
    name: "HydraulicPowerUnit, relief, precharge and cavity (40 l/min 0.4 s, 0 for 1 s)",
    starts: &[],
    inputs: DEMAND,
    schedule: |t| [if t % 1.4 < 0.4 { 40.0 * LPM } else { 0.0 }, 0.0],
};

/// No accumulator: the line alone, relief time constant 77 us (shorter
/// than a step); drawing 12 l/min cavitates it, pushing back opens the
/// relief valve.
pub const PU_NO_ACCUMULATOR: Case = Case {
    name: "HydraulicPowerUnit, no accumulator (+-12 l/min at 2.5 Hz)",
    starts: &[Start::Real("accumulator_volume", 0.0)],
    inputs: DEMAND,
    schedule: |t| [square(t, 12.0 * LPM), 0.0],
};

pub const HYDRAULIC_ACTUATOR_CASES: [Case; 3] = [HA_DEFAULTS, HA_EFFECTS, HA_EFFECTS_STANDSTILL];
pub const POWER_UNIT_CASES: [Case; 3] = [PU_DEFAULTS, PU_EVERY_REGIME, PU_NO_ACCUMULATOR];
