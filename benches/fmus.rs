//! Cost of every FMU: doStep at 0.1 ms and 1 ms communication steps from a
//! native caller through the runtime (inputs varying every step), one
//! set/doStep(0.1 ms)/get round trip through the C ABI, and a whole 0.3 s E2
//! closed loop (HydraulicForceController + HydraulicActuator, 3000 steps of
//! 0.1 ms, Jacobi, in process); HydraulicActuator with every effect on, and
//! its integrators (Dormand–Prince, ROS34PW2, the ode_solvers crate's
//! Dopri5) on the same equations near standstill, where friction makes them
//! stiff; ElectricActuator with every effect of its drive on. See
//! docs/performance.md for the figures.

mod common;

use std::ffi::CString;
use std::ptr::null_mut;
use std::time::Duration;

use actuator_fmus::fmi2::abi;
use actuator_fmus::fmi2::instance::Simulation;
use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, Causality, FmuModel, Instance, Kind};
use actuator_fmus::fmi_sys::fmi2::*;
use actuator_fmus::models::hydraulic_actuator::TOLERANCES;
use actuator_fmus::models::{
    for_each_fmu, ElectricActuator, FmuVisitor, HydraulicActuator, HydraulicForceController,
    HydraulicPowerUnit,
};
use actuator_fmus::physics::hydraulic::Inputs;
use actuator_fmus::solver::{self, rosenbrock, StepControl};
use common::{real_vrs, square, vr, CAbi, Case, HYDRAULIC_ACTUATOR_CASES, POWER_UNIT_CASES};
use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};
use ode_solvers::{OutputType, SVector, System};

fn bench_do_step<M: FmuModel>(c: &mut Criterion, amplitude: f64) {
    let inputs = real_vrs::<M>(Causality::Input);
    for h in [1e-4, 1e-3] {
        c.bench_function(&format!("{} doStep {} ms", M::NAME, h * 1e3), |b| {
            let mut inst = Instance::<M>::in_process("bench");
            // A sampled controller steps only at the period it is designed for.
            if let Some(p) = M::variables().iter().find(|v| v.name == "sample_period") {
                inst.set(BaseType::Real, &[p.value_reference], |_| Value::Real(h))
                    .unwrap();
            }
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
type El = ElectricActuator;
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
        "HydraulicCylinder" => 0.1,          // valve command, rod held mid stroke
        "ElectricActuator" => 5.0,           // V
        "SeaPlant" => 0.5,                   // A
        "SeaImpedanceController" => 0.1,     // rad
        "HydraulicForceController" => 100.0, // N
        "ElectricTorqueController" => 1.0,   // N.m
        "LoadMass" => 100.0,                 // N
        // m3/s: 12 l/min against the pump's 10, the accumulator discharges and recharges
        "HydraulicPowerUnit" => 2e-4,
        _ => 1.0,
    }
}

/// Every effect on (as tests/hydraulic_extensions.rs): underlap, leakage,
/// relief valves, 0.5 % air, Coulomb, Stribeck and seal friction, a tank
/// pressure, and start_in_equilibrium.
const EVERY_EFFECT: [(&str, f64); 9] = [
    ("valve_underlap", 0.02),
    ("piston_leakage", 1e-13),
    ("relief_pressure", 20e6),
    ("air_fraction", 0.005),
    ("coulomb_friction", 50.0),
    ("breakaway_friction", 75.0),
    ("breakaway_velocity", 1e-3),
    ("friction_pressure_coefficient", 1e-6),
    ("tank_pressure", 2e5),
];

/// The light-load variant: 1 kg, F_C 100 N, F_brk 150 N, v_brk 0.1 mm/s
/// (the friction damper F_C/v_Coul is 1e7 N.s/m on 1 kg).
const LIGHT_LOAD: [(&str, f64); 4] = [
    ("load_mass", 1.0),
    ("coulomb_friction", 100.0),
    ("breakaway_friction", 150.0),
    ("breakaway_velocity", 1e-4),
];

/// Near standstill: a small slow valve command and an oscillating
/// external force, so that the load sticks and slips.
fn stick_slip(t: f64) -> (f64, f64) {
    let w = 2.0 * std::f64::consts::PI;
    (0.01 * (w * 2.0 * t).sin(), 100.0 * (w * 3.0 * t).sin())
}

fn every_effect(light: bool) -> Vec<(&'static str, f64)> {
    let mut reals = EVERY_EFFECT.to_vec();
    if light {
        reals.extend(LIGHT_LOAD);
    }
    reals
}

/// HydraulicActuator with `reals` and start_in_equilibrium, initialised, in process.
fn hydraulic_instance(reals: &[(&str, f64)]) -> Box<Instance<Pl>> {
    let mut inst = Instance::<Pl>::in_process("bench");
    inst.enter_initialization_mode().unwrap();
    for (name, x) in reals {
        inst.set(BaseType::Real, &[vr::<Pl>(name)], |_| Value::Real(*x))
            .unwrap();
    }
    inst.set(
        BaseType::Boolean,
        &[vr::<Pl>("start_in_equilibrium")],
        |_| Value::Boolean(true),
    )
    .unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

fn bench_every_effect(c: &mut Criterion) {
    let valve = vr::<Pl>("valve_command");
    let force = vr::<Pl>("external_force");
    for h in [1e-4, 1e-3] {
        c.bench_function(
            &format!("HydraulicActuator every effect doStep {} ms", h * 1e3),
            |b| {
                let mut inst = hydraulic_instance(&EVERY_EFFECT);
                let mut t = 0.0;
                b.iter(|| {
                    let u = square(t, 0.1);
                    inst.set(BaseType::Real, &[valve], |_| Value::Real(u))
                        .unwrap();
                    inst.do_step(t, h).unwrap();
                    t += h;
                });
            },
        );
    }
    for (name, light) in [("", false), (", 1 kg load", true)] {
        c.bench_function(
            &format!("HydraulicActuator every effect near standstill{name} doStep 0.1 ms"),
            |b| {
                let mut inst = hydraulic_instance(&every_effect(light));
                let (mut t, h) = (0.0, 1e-4);
                b.iter(|| {
                    let (u, f) = stick_slip(t);
                    inst.set(BaseType::Real, &[valve, force], |i| Value::Real([u, f][i]))
                        .unwrap();
                    inst.do_step(t, h).unwrap();
                    t += h;
                });
            },
        );
    }
}

/// ElectricActuator with every effect of its drive on: 0.5 mH winding in
/// current mode (2 kHz loop), 20 A limit, the three stiffness regions,
/// 1 arcmin hysteresis, 5 / 8 N.cm no-load running / starting torque,
/// 80 % mesh efficiency, copper's temperature coefficient.
const ELECTRIC_EVERY_EFFECT: [(&str, f64); 10] = [
    ("winding_inductance", 0.5e-3),
    ("current_limit", 20.0),
    ("torque_t1", 15.0),
    ("torque_t2", 40.0),
    ("stiffness_k2", 3.5e4),
    ("stiffness_k3", 4.5e4),
    ("hysteresis_loss", 2.9089e-4),
    ("no_load_running_torque", 0.05),
    ("no_load_starting_torque", 0.08),
    ("gear_efficiency", 0.8),
];

fn electric_instance(every_effect: bool) -> Box<Instance<El>> {
    let mut inst = Instance::<El>::in_process("bench");
    inst.enter_initialization_mode().unwrap();
    if every_effect {
        for (name, x) in ELECTRIC_EVERY_EFFECT
            .iter()
            .chain(&[("resistance_temperature_coefficient", 3.93e-3)])
        {
            inst.set(BaseType::Real, &[vr::<El>(name)], |_| Value::Real(*x))
                .unwrap();
        }
        inst.set(BaseType::Integer, &[vr::<El>("drive_mode")], |_| {
            Value::Integer(2)
        })
        .unwrap();
    }
    inst.exit_initialization_mode().unwrap();
    inst
}

/// ElectricActuator with every effect on, a +-5 A square wave on
/// current_reference (its defaults' bench drives +-5 V on voltage).
fn bench_electric_every_effect(c: &mut Criterion) {
    let reference = vr::<El>("current_reference");
    for h in [1e-4, 1e-3] {
        c.bench_function(
            &format!("ElectricActuator every effect doStep {} ms", h * 1e3),
            |b| {
                let mut inst = electric_instance(true);
                let mut t = 0.0;
                b.iter(|| {
                    let u = square(t, 5.0);
                    inst.set(BaseType::Real, &[reference], |_| Value::Real(u))
                        .unwrap();
                    inst.do_step(t, h).unwrap();
                    t += h;
                });
            },
        );
    }
}

/// The hydraulic equations for ode_solvers, in states scaled by the
/// absolute tolerances (y = z atol) so that its scalar atol = 1 and rtol
/// give the same error norm as TOLERANCES.
struct Scaled {
    m: HydraulicActuator,
}

impl System<f64, SVector<f64, 6>> for Scaled {
    fn system(&self, _t: f64, z: &SVector<f64, 6>, dz: &mut SVector<f64, 6>) {
        let atol = TOLERANCES.atol;
        let s: [f64; 6] = std::array::from_fn(|i| z[i] * atol[i]);
        let d = self.m.p.derivatives(&self.m.e, &self.m.u, &s);
        for i in 0..6 {
            dz[i] = d[i] / atol[i];
        }
    }
}

/// An integrator advancing the model over a communication step.
#[derive(Clone, Copy)]
enum Method {
    DormandPrince,
    Rosenbrock,
    OdeSolvers,
}

fn advance(m: &mut HydraulicActuator, ctl: &mut StepControl, method: Method, t: f64, h: f64) {
    let (p, e, u) = (m.p, m.e, m.u);
    match method {
        Method::DormandPrince => solver::integrate(
            |_, s| p.derivatives(&e, &u, s),
            |s| p.project(&e, s),
            t,
            t + h,
            &mut m.s,
            ctl,
            &TOLERANCES,
        )
        .unwrap(),
        Method::Rosenbrock => rosenbrock::integrate(
            |s| p.derivatives(&e, &u, s),
            |s| p.stiff_diagonal(&e, s),
            |s| p.project(&e, s),
            t,
            t + h,
            &mut m.s,
            ctl,
            &TOLERANCES,
        )
        .unwrap(),
        Method::OdeSolvers => {
            // No projection: the commands keep the spool inside its travel,
            // and the cavitation floor (pure oil) is held by the equations'
            // zero derivative there. As a user calls it per communication
            // step: a new stepper each call, its first step chosen by the crate.
            let atol = TOLERANCES.atol;
            let z = SVector::<f64, 6>::from_fn(|i, _| m.s[i] / atol[i]);
            let mut stepper = ode_solvers::Dopri5::from_param(
                Scaled { m: m.clone() },
                t,
                t + h,
                h,
                z,
                TOLERANCES.rtol,
                1.0,
                0.9,
                0.04,
                0.2,
                10.0,
                TOLERANCES.max_step,
                0.0,
                u32::MAX,
                u32::MAX,
                OutputType::Sparse,
            );
            stepper.integrate().unwrap();
            let z = stepper.y_out().last().unwrap();
            for i in 0..6 {
                m.s[i] = z[i] * atol[i];
            }
        }
    }
}

/// (valve command, external force) at time t.
type Schedule = fn(f64) -> (f64, f64);
/// Parameter values by name.
type Parameters = Vec<(&'static str, f64)>;

/// The integrators on the same equations: one iteration is a whole 0.5 s
/// run (5000 communication steps of 0.1 ms from the start), so that every
/// phase of it (sticking and slipping near standstill) is in each sample;
/// docs/performance.md divides by 5000. The defaults with the 2.5 Hz square
/// wave of the doStep benches, and every effect on near standstill.
fn bench_integrators(c: &mut Criterion) {
    let square_wave: Schedule = |t| (square(t, 0.1), 0.0);
    let cases: [(&str, Parameters, bool, Schedule); 3] = [
        ("defaults, square-wave valve", vec![], false, square_wave),
        (
            "every effect near standstill",
            every_effect(false),
            true,
            stick_slip,
        ),
        (
            "every effect near standstill, 1 kg load",
            every_effect(true),
            true,
            stick_slip,
        ),
    ];
    for (name, reals, equilibrium, inputs) in cases {
        let start = {
            let mut m = Simulation::<Pl>::with_start_values().model;
            for (n, x) in reals {
                let v = Pl::variables().iter().find(|v| v.name == n).unwrap();
                let Kind::Real { set: Some(set), .. } = v.kind else {
                    panic!("{n}")
                };
                set(&mut m, x);
            }
            m.e.start_in_equilibrium = equilibrium;
            m.initialize().unwrap();
            m
        };
        for (label, method) in [
            ("Dormand-Prince (ours)", Method::DormandPrince),
            ("ROS34PW2 (ours)", Method::Rosenbrock),
            ("ode_solvers Dopri5", Method::OdeSolvers),
        ] {
            c.bench_function(
                &format!("HydraulicActuator {name}, 0.5 s in 0.1 ms steps: {label}"),
                |b| {
                    b.iter(|| {
                        let mut m = start.clone();
                        let mut ctl = StepControl::default();
                        let h = 1e-4;
                        for k in 0..5000 {
                            let t = k as f64 * h;
                            let (u, f) = inputs(t);
                            m.u = Inputs {
                                valve_command: u,
                                external_force: f,
                            };
                            advance(&mut m, &mut ctl, method, t, h);
                        }
                        black_box(m.s)
                    });
                },
            );
        }
    }
}

/// The C-ABI round trip of each case of benches/common/mod.rs with its
/// effects on (the defaults are the round trips above), for the ratios to
/// the defaults (`cargo bench --bench step_ratio` measures them in one run).
fn bench_cases(c: &mut Criterion) {
    fn one<M: FmuModel>(c: &mut Criterion, case: &Case) {
        let mut fmu = CAbi::<M>::new(case);
        c.bench_function(
            &format!("{} set/doStep(0.1 ms)/get via C ABI", case.name),
            |b| {
                b.iter(|| {
                    fmu.step();
                    black_box(&fmu.values);
                })
            },
        );
    }
    for case in &HYDRAULIC_ACTUATOR_CASES[1..] {
        one::<HydraulicActuator>(c, case);
    }
    for case in &POWER_UNIT_CASES[1..] {
        one::<HydraulicPowerUnit>(c, case);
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
    bench_every_effect(c);
    bench_electric_every_effect(c);
    bench_cases(c);
    bench_integrators(c);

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
