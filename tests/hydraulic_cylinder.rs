//! HydraulicCylinder wired to LoadMass (Gauss–Seidel: the cylinder steps
//! with the mass's position and velocity at t_k, then the mass with the
//! cylinder's force at t_k+1) against HydraulicActuator, the same equations
//! integrated as one system: within 1 % of each signal's range at a 0.1 ms
//! step, and the splitting error shrinking with the step at first order.
//! An end-stop impact (a 1e8 N/m contact, 4 ms period on 50 kg, coupled
//! explicitly) is the exception, checked with its own measured bounds.

mod common;

use actuator_fmus::models::{HydraulicActuator, HydraulicCylinder, LoadMass};
use common::Sim;

const SIGNALS: [&str; 5] = ["force", "position", "velocity", "pressure_a", "pressure_b"];

/// A test case: inputs over time and the parameters shared by both sides.
struct Case {
    name: &'static str,
    stop: f64,
    valve: fn(f64) -> f64,
    external_force: fn(f64) -> f64,
    /// Cylinder parameters (also set on HydraulicActuator).
    cylinder: &'static [(&'static str, f64)],
    /// Largest error / range of each signal at 0.1 ms.
    tolerance: [f64; 5],
    /// Smooth motion: the error is first order in the step.
    first_order: bool,
    /// friction_model = lugre on both sides.
    lugre: bool,
}

const FRICTION: [(&str, f64); 4] = [
    ("coulomb_friction", 40.0),
    ("breakaway_friction", 60.0),
    ("breakaway_velocity", 5e-3),
    ("friction_pressure_coefficient", 2e-6),
];

fn valve_steps(t: f64) -> f64 {
    if t < 0.05 {
        0.3
    } else if t < 0.1 {
        -0.3
    } else {
        0.05
    }
}

const CASES: [Case; 6] = [
    Case {
        // The valve steps of the accuracy tests, against a 200 N load.
        name: "valve steps",
        stop: 0.2,
        valve: valve_steps,
        external_force: |_| 200.0,
        cylinder: &[],
        tolerance: [0.01; 5],
        first_order: true,
        lugre: false,
    },
    Case {
        name: "valve steps, with seal friction",
        stop: 0.2,
        valve: valve_steps,
        external_force: |_| 200.0,
        cylinder: &FRICTION,
        tolerance: [0.01; 5],
        first_order: true,
        lugre: false,
    },
    Case {
        // Full valve opening with friction: the piston hits the end stop at
        // x = L and stays there. During the impact the one-step
        // lag of the coupling is a large part of the contact's period:
        // measured 4.8 % (force), 0.06 % (position), 7.5 % (velocity),
        // 2.3 % and 12 % (pressures) of the ranges at 0.1 ms.
        name: "into the end stop, with friction",
        stop: 0.3,
        valve: |_| 1.0,
        external_force: |_| -100.0,
        cylinder: &FRICTION,
        tolerance: [0.06, 0.001, 0.1, 0.03, 0.15],
        first_order: false,
        lugre: false,
    },
    Case {
        // 3 kN on the closed valve for 0.1 s, then released: chamber A
        // reaches the -1 bar floor and opens a cavity, refilled after. The
        // lagged rod input shifts when A reaches the floor: p_a differs by
        // 1.4 % of its range at 0.1 ms (measured), first order in the step.
        name: "3 kN apply and release, cavity in A",
        stop: 0.2,
        valve: |_| 0.0,
        external_force: |t| if t < 0.1 { 3000.0 } else { 0.0 },
        cylinder: &[],
        tolerance: [0.01, 0.01, 0.01, 0.02, 0.01],
        first_order: true,
        lugre: false,
    },
    Case {
        name: "valve steps, datasheet effects",
        stop: 0.2,
        valve: valve_steps,
        external_force: |_| 200.0,
        cylinder: &DATASHEET,
        tolerance: [0.01; 5],
        first_order: true,
        lugre: false,
    },
    Case {
        // The bristles (1e7 N/m on 50 kg) are a stiff spring across the
        // lagged coupling: force 1.3 % of its range at 0.1 ms (measured).
        name: "valve steps, LuGre friction",
        stop: 0.2,
        valve: valve_steps,
        external_force: |_| 200.0,
        cylinder: &FRICTION,
        tolerance: [0.02, 0.01, 0.02, 0.02, 0.02],
        first_order: true,
        lugre: true,
    },
];

/// The datasheet-native additions, each on.
const DATASHEET: [(&str, f64); 8] = [
    ("flow_ratio_b", 0.7),
    ("rod_diameter_a", 0.004),
    ("spool_velocity_limit", 200.0),
    ("relief_pressure", 12e6),
    ("makeup_flow_gain", 1e-9),
    ("tank_pressure", 2e5),
    ("valve_underlap", 0.01),
    ("piston_leakage", 1e-13),
];

/// Instantiate with `reals` (and friction_model = lugre), initialise.
fn start<M: actuator_fmus::fmi2::FmuModel>(reals: &[(&str, f64)], lugre: bool) -> Sim<M> {
    use actuator_fmus::fmi2::instance::Value;
    use actuator_fmus::fmi2::{BaseType, Instance};
    let mut inst = Instance::<M>::in_process("test");
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    for (name, x) in reals {
        inst.set(BaseType::Real, &[common::vr::<M>(name)], |_| {
            Value::Real(*x)
        })
        .unwrap();
    }
    if lugre {
        inst.set(
            BaseType::Integer,
            &[common::vr::<M>("friction_model")],
            |_| Value::Integer(2),
        )
        .unwrap();
    }
    inst.exit_initialization_mode().unwrap();
    Sim { inst, time: 0.0 }
}

/// Records of the five signals at every communication point.
type Record = Vec<[f64; 5]>;

fn actuator(case: &Case, h: f64) -> Record {
    let mut a = start::<HydraulicActuator>(case.cylinder, case.lugre);
    let n = (case.stop / h).round() as usize;
    (0..n)
        .map(|_| {
            a.set("valve_command", (case.valve)(a.time));
            a.set("external_force", (case.external_force)(a.time));
            a.step(h);
            SIGNALS.map(|s| a.get(s))
        })
        .collect()
}

fn cylinder_on_load(case: &Case, h: f64) -> Record {
    let mut c = start::<HydraulicCylinder>(case.cylinder, case.lugre);
    let mut m = Sim::<LoadMass>::new(&[]);
    let n = (case.stop / h).round() as usize;
    (0..n)
        .map(|_| {
            c.set("valve_command", (case.valve)(c.time));
            c.set("rod_position", m.get("position"));
            c.set("rod_velocity", m.get("velocity"));
            c.step(h);
            m.set("force", c.get("force"));
            m.set("external_force", (case.external_force)(m.time));
            m.step(h);
            [
                c.get("piston_force"),
                m.get("position"),
                m.get("velocity"),
                c.get("pressure_a"),
                c.get("pressure_b"),
            ]
        })
        .collect()
}

/// Largest difference of each signal, as a fraction of its range in `want`.
fn errors(got: &Record, want: &Record) -> [f64; 5] {
    std::array::from_fn(|k| {
        let (lo, hi) = want.iter().fold((f64::MAX, f64::MIN), |(lo, hi), r| {
            (lo.min(r[k]), hi.max(r[k]))
        });
        let worst = got
            .iter()
            .zip(want)
            .map(|(g, w)| (g[k] - w[k]).abs())
            .fold(0.0, f64::max);
        worst / (hi - lo)
    })
}

#[test]
fn cylinder_on_load_mass_reproduces_hydraulic_actuator() {
    for case in &CASES {
        let steps = [2e-4, 1e-4, 5e-5];
        let e: Vec<[f64; 5]> = steps
            .iter()
            .map(|&h| errors(&cylinder_on_load(case, h), &actuator(case, h)))
            .collect();
        for (k, s) in SIGNALS.iter().enumerate() {
            let order = [(e[0][k] / e[1][k]).log2(), (e[1][k] / e[2][k]).log2()];
            println!(
                "{}: {s}: error / range {:.2e} {:.2e} {:.2e} at 0.2, 0.1, 0.05 ms; order {:.2} {:.2}",
                case.name, e[0][k], e[1][k], e[2][k], order[0], order[1]
            );
            assert!(
                e[1][k] <= case.tolerance[k],
                "{}: {s} differs by {:.2e} of its range at 0.1 ms",
                case.name,
                e[1][k]
            );
            if case.first_order {
                assert!(
                    order.iter().all(|&p| p > 0.8),
                    "{}: {s}: observed order {order:?}, expected about 1 (the coupling's one-step lag)",
                    case.name
                );
            } else {
                assert!(
                    e[2][k] < e[0][k],
                    "{}: {s}: the error does not shrink from 0.2 to 0.05 ms: {:?}",
                    case.name,
                    [e[0][k], e[1][k], e[2][k]]
                );
            }
        }
    }
}

#[test]
fn the_stop_damping_default_is_the_actuators_on_its_default_mass() {
    let c = Sim::<HydraulicCylinder>::new(&[]).get("end_stop_damping");
    assert_eq!(c, 2.0 * 0.7 * (1e8_f64 * 50.0).sqrt());
}

#[test]
fn rod_force_is_the_piston_force_less_friction_plus_stop_force() {
    // Friction depends on the rod velocity input at once (declared
    // feedthrough); pressures do not.
    let mut c =
        Sim::<HydraulicCylinder>::new(&[("coulomb_friction", 30.0), ("breakaway_friction", 30.0)]);
    c.set("rod_velocity", 0.05);
    let piston = c.get("piston_force");
    // tanh(v / v_Coul) = tanh(0.05 / 1e-4) = 1; the Stribeck term exp(-(v/v_St)^2) is 0.
    assert!((c.get("friction_force") - 30.0).abs() < 1e-9);
    assert!((c.get("force") - (piston - 30.0)).abs() < 1e-9);
    // Beyond the stroke by 1 mm, at rest: F_stop = -k_s * 1 mm.
    c.set("rod_velocity", 0.0);
    c.set("rod_position", 0.081);
    assert!((c.get("force") - (piston - 1e8 * 1e-3)).abs() < 1e-6);
}
