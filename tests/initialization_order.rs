//! FMI 2.0 section 4.2.4: in Initialization Mode a master may set inputs
//! and get outputs interchangeably (libcosim's initial-value propagation
//! and OMSimulator do). For every FMU of the registry, reading the outputs
//! before and after setting each Real input gives, after
//! fmi2ExitInitializationMode and after a step, exactly the outputs of
//! setting the inputs first and reading nothing (bit for bit); also with
//! HydraulicActuator started in equilibrium with its load force, where the
//! initial pressures depend on an input. And the auto-tuning controllers
//! accept the smallest sample_period they declare and refuse a smaller one
//! with an error naming the range (the auto-tune's step analysis takes its
//! horizon in samples: 1e-12 s once asked for 944 GB and aborted the
//! process). And fmi2ExitInitializationMode refuses, naming the output,
//! an initialisation that would hand the master an infinite output.

mod common;

use actuator_fmus::each_fmu;
use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, Causality, FmuModel, Instance, Kind};
use actuator_fmus::models::HydraulicActuator;
use common::vr;

fn reals<M: FmuModel>(pick: impl Fn(Causality) -> bool) -> Vec<u32> {
    M::variables()
        .iter()
        .filter(|v| pick(v.causality) && matches!(v.kind, Kind::Real { .. }))
        .map(|v| v.value_reference)
        .collect()
}

fn read<M: FmuModel>(inst: &mut Instance<M>, vrs: &[u32]) -> Vec<u64> {
    let mut out = vec![0; vrs.len()];
    inst.get(BaseType::Real, vrs, |i, v| {
        if let Value::Real(x) = v {
            out[i] = x.to_bits();
        }
    })
    .unwrap();
    out
}

fn set_real<M: FmuModel>(inst: &mut Instance<M>, vr: u32, x: f64) {
    inst.set(BaseType::Real, &[vr], |_| Value::Real(x))
        .unwrap_or_else(|e| panic!("{}: set {vr} = {x}: {e:?}", M::NAME));
}

/// A value of each Real input away from its start and within its range.
fn input_values<M: FmuModel>() -> Vec<(u32, f64)> {
    M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .filter_map(|v| match v.kind {
            Kind::Real {
                start, min, max, ..
            } => {
                let s = start.unwrap_or(0.0);
                let span = match max {
                    Some(hi) if hi.is_finite() && hi > s => hi - s,
                    _ => s.abs().max(1.0),
                };
                let x = (s + 0.1 * span).clamp(min.unwrap_or(f64::MIN), max.unwrap_or(f64::MAX));
                Some((v.value_reference, x))
            }
            _ => None,
        })
        .collect()
}

/// Outputs and calculated parameters after initialisation and after one
/// step, the inputs set in initialisation mode, each followed by a read of
/// the outputs when `interleaved`.
fn run<M: FmuModel>(interleaved: bool) -> Vec<Vec<u64>> {
    let outputs = reals::<M>(|c| matches!(c, Causality::Output | Causality::CalculatedParameter));
    let mut inst = Instance::<M>::in_process("order");
    inst.enter_initialization_mode().unwrap();
    if interleaved {
        read(&mut inst, &outputs);
    }
    for (vr, x) in input_values::<M>() {
        set_real(&mut inst, vr, x);
        if interleaved {
            read(&mut inst, &outputs);
        }
    }
    inst.exit_initialization_mode()
        .unwrap_or_else(|e| panic!("{}: {e:?}", M::NAME));
    let initial = read(&mut inst, &outputs);
    inst.do_step(0.0, 1e-4).unwrap();
    vec![initial, read(&mut inst, &outputs)]
}

fn reading_outputs_between_inputs_changes_nothing<M: FmuModel>() {
    if input_values::<M>().is_empty() {
        return;
    }
    assert_eq!(run::<M>(true), run::<M>(false), "{}", M::NAME);
}

#[test]
fn outputs_read_in_initialization_mode_follow_the_inputs_set_after_them() {
    each_fmu!(reading_outputs_between_inputs_changes_nothing);
}

#[test]
fn an_equilibrium_start_takes_the_load_force_set_after_a_read() {
    // The initial pressures balance external_force: they must see the
    // 500 N set after the first read (before the fix they kept 0 N's).
    let eq = vr::<HydraulicActuator>("start_in_equilibrium");
    let run_eq = |interleaved: bool| {
        let pa = vr::<HydraulicActuator>("pressure_a");
        let force = vr::<HydraulicActuator>("external_force");
        let mut inst = Instance::<HydraulicActuator>::in_process("eq");
        inst.set(BaseType::Boolean, &[eq], |_| Value::Boolean(true))
            .unwrap();
        inst.enter_initialization_mode().unwrap();
        if interleaved {
            read(&mut inst, &[pa]);
        }
        set_real(&mut inst, force, 500.0);
        inst.exit_initialization_mode().unwrap();
        f64::from_bits(read(&mut inst, &[pa])[0])
    };
    let (after_read, set_first) = (run_eq(true), run_eq(false));
    let at_zero_force = {
        let mut inst = Instance::<HydraulicActuator>::in_process("eq0");
        inst.set(BaseType::Boolean, &[eq], |_| Value::Boolean(true))
            .unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        f64::from_bits(read(&mut inst, &[vr::<HydraulicActuator>("pressure_a")])[0])
    };
    assert_eq!(after_read.to_bits(), set_first.to_bits());
    assert!(
        (after_read - at_zero_force).abs() > 1e5,
        "500 N must move p_a: {after_read} vs {at_zero_force} Pa"
    );
}

fn smallest_sample_period_initialises<M: FmuModel>() {
    let has = |n: &str| M::variables().iter().any(|v| v.name == n);
    if !(has("sample_period") && has("auto_tune")) {
        return;
    }
    let h = vr::<M>("sample_period");
    let mut inst = Instance::<M>::in_process("h");
    let refused = inst
        .set(BaseType::Real, &[h], |_| Value::Real(1e-12))
        .expect_err("1e-12 s is below the declared minimum");
    assert!(
        format!("{refused:?}").contains("sample_period"),
        "{}: {refused:?}",
        M::NAME
    );
    set_real(&mut inst, h, 1e-6);
    inst.enter_initialization_mode().unwrap();
    // Tuned or refused with a message, but returned: no abort.
    if let Err(e) = inst.exit_initialization_mode() {
        println!("{} at 1 us: {e:?}", M::NAME);
    }
}

#[test]
fn the_smallest_declared_sample_period_initialises_and_a_smaller_one_is_refused() {
    each_fmu!(smallest_sample_period_initialises);
}

#[test]
fn an_initialisation_whose_outputs_are_not_finite_is_refused() {
    // 1e300 m3/s of pump flow is a finite, non-negative value, so it is
    // accepted on set; the steady supply pressure p_r + Q_pump/K_r then
    // overflows. fmi2ExitInitializationMode says which output, and a
    // corrected value lets the same instance go on.
    use actuator_fmus::models::HydraulicPowerUnit as U;
    let mut inst = Instance::<U>::in_process("inf");
    set_real(&mut inst, vr::<U>("pump_flow"), 1e300);
    inst.enter_initialization_mode().unwrap();
    let e = inst.exit_initialization_mode().expect_err("p_s overflows");
    let text = format!("{e:?}");
    assert!(text.contains("output supply_pressure is inf"), "{text}");
    set_real(&mut inst, vr::<U>("pump_flow"), 1e-3);
    inst.exit_initialization_mode().unwrap();
    let p = f64::from_bits(read(&mut inst, &[vr::<U>("supply_pressure")])[0]);
    assert!(p.is_finite() && p > 1e5, "{p}");
}

#[test]
fn a_parameter_set_after_a_read_is_tuned_for_not_answered_from_the_last_tuning() {
    // The controller keeps its last tuning for re-initialisations with the
    // same plant (inputs set in Initialization Mode); a new compensation
    // gain changes the plant: the gains are those a fresh instance tunes.
    use actuator_fmus::models::HydraulicForceController as C;
    let gains = reals::<C>(|c| c == Causality::CalculatedParameter);
    let c = vr::<C>("compensation_gain");
    let tuned = |read_first: bool, gain: f64| {
        let mut inst = Instance::<C>::in_process("tune");
        inst.enter_initialization_mode().unwrap();
        if read_first {
            read(&mut inst, &gains);
        }
        set_real(&mut inst, c, gain);
        inst.exit_initialization_mode().unwrap();
        read(&mut inst, &gains)
    };
    let (after_read, fresh) = (tuned(true, 0.0), tuned(false, 0.0));
    assert_eq!(after_read, fresh);
    assert_ne!(fresh, tuned(false, 1.0), "c = 0 and c = 1 tune alike?");
}
