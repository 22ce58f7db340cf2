//! Cost of every FMU: doStep at 0.1 ms and 1 ms communication steps from a
//! native caller through the runtime (inputs varying every step), one
//! set/doStep(0.1 ms)/get round trip through the C ABI, and a whole 0.3 s E2
//! closed loop (HydraulicForceController + HydraulicActuator, 3000 steps of
//! 0.1 ms, Jacobi, in process). See docs/performance.md for the figures.

use std::ffi::CString;
use std::ptr::null_mut;
use std::time::Duration;

use actuator_fmus::fmi2::abi;
use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, Causality, FmuModel, Instance, Kind};
use actuator_fmus::fmi_sys::fmi2::*;
use actuator_fmus::models::{
    for_each_fmu, FmuVisitor, HydraulicActuator, HydraulicForceController,
};
use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};

fn real_vrs<M: FmuModel>(causality: Causality) -> Vec<u32> {
    M::variables()
        .iter()
        .filter(|v| v.causality == causality && matches!(v.kind, Kind::Real { .. }))
        .map(|v| v.value_reference)
        .collect()
}

fn vr<M: FmuModel>(name: &str) -> u32 {
    M::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{} has no variable {name}", M::NAME))
        .value_reference
}

/// A slow square wave (2.5 Hz) that keeps the models moving but bounded.
fn square(t: f64, amplitude: f64) -> f64 {
    if (t * 5.0) as i64 % 2 == 0 {
        amplitude
    } else {
        -amplitude
    }
}

fn bench_do_step<M: FmuModel>(c: &mut Criterion, amplitude: f64) {
    let inputs = real_vrs::<M>(Causality::Input);
    for h in [1e-4, 1e-3] {
        c.bench_function(&format!("{} doStep {} ms", M::NAME, h * 1e3), |b| {
            let mut inst = Instance::<M>::in_process("bench");
            inst.enter_initialization_mode().unwrap();
            inst.exit_initialization_mode().unwrap();
            let mut t = 0.0;
            b.iter(|| {
                // ReferenceSignal has no input: it is stepped as it is.
                if let Some(first) = inputs.first() {
                    let u = square(t, amplitude);
                    inst.set(BaseType::Real, std::slice::from_ref(first), |_| {
                        Value::Real(u)
                    })
                    .unwrap();
                }
                inst.do_step(t, h).unwrap();
                t += h;
            });
        });
    }
}

fn bench_round_trip<M: FmuModel>(c: &mut Criterion, amplitude: f64) {
    let callbacks = fmi2CallbackFunctions {
        logger: Some(actuator_fmus::fmi_sys::fmi2::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let name = CString::new("bench").unwrap();
    let guid = CString::new(M::GUID).unwrap();
    let res = CString::new("file:///tmp/").unwrap();
    let comp = unsafe {
        abi::instantiate::<M>(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            res.as_ptr(),
            &callbacks,
            0,
            0,
        )
    };
    assert!(!comp.is_null());
    unsafe {
        assert_eq!(abi::enter_initialization_mode::<M>(comp), fmi2Status_fmi2OK);
        assert_eq!(abi::exit_initialization_mode::<M>(comp), fmi2Status_fmi2OK);
    }
    let inputs: Vec<u32> = real_vrs::<M>(Causality::Input)
        .into_iter()
        .take(1)
        .collect();
    let outputs = real_vrs::<M>(Causality::Output);
    let mut values = vec![0.0; outputs.len()];
    let mut t = 0.0;
    let h = 1e-4;
    c.bench_function(
        &format!("{} set/doStep(0.1 ms)/get via C ABI", M::NAME),
        |b| {
            b.iter(|| unsafe {
                let u = [square(t, amplitude)];
                if !inputs.is_empty() {
                    abi::set_real::<M>(comp, inputs.as_ptr(), inputs.len(), u.as_ptr());
                }
                abi::do_step::<M>(comp, t, h);
                abi::get_real::<M>(comp, outputs.as_ptr(), outputs.len(), values.as_mut_ptr());
                black_box(&values);
                t += h;
            });
        },
    );
    unsafe { abi::free_instance::<M>(comp) };
}

type Ct = HydraulicForceController;
type Pl = HydraulicActuator;
type Pair = (Box<Instance<Ct>>, Box<Instance<Pl>>);

/// The two E2 instances, initialised (the controller auto-tunes here).
fn e2_init() -> Pair {
    let mut ctrl = Instance::<Ct>::in_process("ctrl");
    let mut plant = Instance::<Pl>::in_process("plant");
    ctrl.enter_initialization_mode().unwrap();
    plant.enter_initialization_mode().unwrap();
    ctrl.exit_initialization_mode().unwrap();
    plant.exit_initialization_mode().unwrap();
    (ctrl, plant)
}

/// One E2 run: a 100 N force step at t = 0, 0.3 s in 3000 Jacobi steps;
/// returns the final force.
fn e2_loop() -> f64 {
    e2_steps(e2_init())
}

/// The 3000 steps of an initialised E2 pair.
fn e2_steps((mut ctrl, mut plant): Pair) -> f64 {
    let sensors = [
        ("force", "force_measured"),
        ("position", "position_measured"),
        ("velocity", "velocity_measured"),
        ("pressure_a", "pressure_a_measured"),
        ("pressure_b", "pressure_b_measured"),
    ];
    let from: Vec<u32> = sensors.iter().map(|(o, _)| vr::<Pl>(o)).collect();
    let to: Vec<u32> = sensors.iter().map(|(_, i)| vr::<Ct>(i)).collect();
    let (cmd_out, cmd_in) = (vr::<Ct>("valve_command"), vr::<Pl>("valve_command"));
    let reference = vr::<Ct>("force_reference");
    ctrl.set(BaseType::Real, &[reference], |_| Value::Real(100.0))
        .unwrap();
    let mut y = [0.0; 5];
    let mut u = 0.0;
    let h = 1e-4;
    for k in 0..3000 {
        plant
            .get(BaseType::Real, &from, |i, v| {
                if let Value::Real(x) = v {
                    y[i] = x
                }
            })
            .unwrap();
        ctrl.get(BaseType::Real, &[cmd_out], |_, v| {
            if let Value::Real(x) = v {
                u = x
            }
        })
        .unwrap();
        ctrl.set(BaseType::Real, &to, |i| Value::Real(y[i]))
            .unwrap();
        plant
            .set(BaseType::Real, &[cmd_in], |_| Value::Real(u))
            .unwrap();
        let t = k as f64 * h;
        ctrl.do_step(t, h).unwrap();
        plant.do_step(t, h).unwrap();
    }
    plant
        .get(BaseType::Real, &from[..1], |_, v| {
            if let Value::Real(x) = v {
                y[0] = x
            }
        })
        .unwrap();
    y[0]
}

/// The square wave's amplitude on each FMU's first input: a typical
/// operating signal. An FMU added to the registry and not named here is
/// still benchmarked, with its first input driven by +-1.
fn amplitude(name: &str) -> f64 {
    match name {
        "HydraulicActuator" => 0.1,          // valve command
        "ElectricActuator" => 5.0,           // V
        "SeaPlant" => 0.5,                   // A
        "SeaImpedanceController" => 0.1,     // rad
        "HydraulicForceController" => 100.0, // N
        "ElectricTorqueController" => 1.0,   // N.m
        _ => 1.0,
    }
}

struct Benches<'a>(&'a mut Criterion);

impl FmuVisitor for Benches<'_> {
    fn visit<M: FmuModel>(&mut self) {
        bench_do_step::<M>(self.0, amplitude(M::NAME));
        bench_round_trip::<M>(self.0, amplitude(M::NAME));
    }
}

fn all(c: &mut Criterion) {
    for_each_fmu(&mut Benches(c));

    let f = e2_loop();
    assert!(
        (f - 100.0).abs() < 10.0,
        "E2 loop ends at {f} N, not near 100 N"
    );
    c.bench_function("E2 closed loop 0.3 s (3000 steps, in process)", |b| {
        b.iter(|| black_box(e2_loop()))
    });
    c.bench_function("E2 initialisation (controller auto-tune)", |b| {
        b.iter(|| black_box(e2_init()))
    });
    c.bench_function("E2 closed loop 0.3 s, steps only", |b| {
        b.iter_batched(e2_init, |p| black_box(e2_steps(p)), BatchSize::LargeInput)
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30);
    targets = all
}
criterion_main!(benches);
