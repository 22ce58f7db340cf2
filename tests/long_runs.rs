//! Long runs, to show that the FMUs stay finite and stable over many steps
//! at their limits: 10^6 communication steps of each closed loop, driven
//! in-process through the FMI runtime with the outputs wired to the inputs by
//! hand (Jacobi order, as `scripts/experiments/cosim.py`).
//! The references keep the loops at their limits for long stretches: force
//! and torque references far beyond what the plant can deliver (end stops,
//! valve saturation, voltage saturation), square waves with long holds, and
//! disturbances. Every output must stay finite and inside physical bounds.
//!
//! Run time (release build, one core): about 1-3 s per loop; in a debug
//! build the step count is cut to 10^5 so `cargo test` stays quick.

use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, Causality, FmuModel, Instance};
use actuator_fmus::models::{
    ElectricActuator, ElectricTorqueController, HydraulicActuator, HydraulicForceController,
    SeaImpedanceController, SeaPlant,
};

const H: f64 = 1e-4;
/// 10^6 steps in release builds (CI), 10^5 in debug builds.
const STEPS: usize = if cfg!(debug_assertions) {
    100_000
} else {
    1_000_000
};

fn vr<M: FmuModel>(name: &str) -> u32 {
    M::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{} has no variable {name}", M::NAME))
        .value_reference
}

fn outputs<M: FmuModel>() -> Vec<(&'static str, u32)> {
    M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| (v.name, v.value_reference))
        .collect()
}

fn new<M: FmuModel>(params: &[(&str, f64)]) -> Box<Instance<M>> {
    let mut inst = Instance::<M>::in_process(M::NAME);
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    for &(name, x) in params {
        inst.set(BaseType::Real, &[vr::<M>(name)], |_| Value::Real(x))
            .unwrap();
    }
    inst.exit_initialization_mode().unwrap();
    inst
}

fn get_all<M: FmuModel>(inst: &mut Instance<M>, vrs: &[u32], out: &mut Vec<f64>) {
    out.clear();
    inst.get(BaseType::Real, vrs, |_, v| {
        if let Value::Real(x) = v {
            out.push(x)
        }
    })
    .unwrap();
}

fn set_all<M: FmuModel>(inst: &mut Instance<M>, vrs: &[u32], values: &[f64]) {
    inst.set(BaseType::Real, vrs, |i| Value::Real(values[i]))
        .unwrap();
}

/// Extremes seen over a run, per output.
struct Extremes {
    names: Vec<String>,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Extremes {
    fn new(names: Vec<String>) -> Self {
        let n = names.len();
        Extremes {
            names,
            lo: vec![f64::INFINITY; n],
            hi: vec![f64::NEG_INFINITY; n],
        }
    }

    fn record(&mut self, offset: usize, values: &[f64], k: usize) {
        for (i, &x) in values.iter().enumerate() {
            let j = offset + i;
            assert!(x.is_finite(), "step {k}: {} = {x}", self.names[j]);
            self.lo[j] = self.lo[j].min(x);
            self.hi[j] = self.hi[j].max(x);
        }
    }

    fn range(&self, name: &str) -> (f64, f64) {
        let j = self.names.iter().position(|n| n == name).unwrap();
        (self.lo[j], self.hi[j])
    }

    fn print(&self, title: &str) {
        println!("{title}:");
        for (j, n) in self.names.iter().enumerate() {
            println!("  {n:32} [{:.6e}, {:.6e}]", self.lo[j], self.hi[j]);
        }
    }
}

/// A controller C and a plant P stepped in Jacobi order: both read the
/// other's outputs at the communication point, then both step.
/// `wires` are (controller output, plant input) and (plant output,
/// controller input) name pairs; `drive(t)` gives the controller's
/// reference and the plant's disturbance input at time t.
fn run_loop<C: FmuModel, P: FmuModel>(
    ctrl_params: &[(&str, f64)],
    plant_params: &[(&str, f64)],
    c_to_p: &[(&str, &str)],
    p_to_c: &[(&str, &str)],
    reference: &str,
    disturbance: &str,
    drive: impl Fn(f64) -> (f64, f64),
) -> Extremes {
    let start = std::time::Instant::now();
    let mut c = new::<C>(ctrl_params);
    let mut p = new::<P>(plant_params);
    let c_out: Vec<u32> = c_to_p.iter().map(|(o, _)| vr::<C>(o)).collect();
    let p_in: Vec<u32> = c_to_p.iter().map(|(_, i)| vr::<P>(i)).collect();
    let p_out: Vec<u32> = p_to_c.iter().map(|(o, _)| vr::<P>(o)).collect();
    let c_in: Vec<u32> = p_to_c.iter().map(|(_, i)| vr::<C>(i)).collect();
    let (c_all, p_all) = (outputs::<C>(), outputs::<P>());
    let c_all_vr: Vec<u32> = c_all.iter().map(|o| o.1).collect();
    let p_all_vr: Vec<u32> = p_all.iter().map(|o| o.1).collect();
    let names = c_all
        .iter()
        .map(|o| format!("{}.{}", C::NAME, o.0))
        .chain(p_all.iter().map(|o| format!("{}.{}", P::NAME, o.0)))
        .collect();
    let mut ext = Extremes::new(names);
    let (r_vr, d_vr) = (vr::<C>(reference), vr::<P>(disturbance));
    let (mut a, mut b) = (Vec::new(), Vec::new());
    let mut all = Vec::new();
    for k in 0..STEPS {
        let t = k as f64 * H;
        get_all(&mut c, &c_out, &mut a);
        get_all(&mut p, &p_out, &mut b);
        set_all(&mut p, &p_in, &a);
        set_all(&mut c, &c_in, &b);
        let (r, d) = drive(t);
        set_all(&mut c, &[r_vr], &[r]);
        set_all(&mut p, &[d_vr], &[d]);
        c.do_step(t, H)
            .unwrap_or_else(|e| panic!("{} step {k}: {}", C::NAME, e.message));
        p.do_step(t, H)
            .unwrap_or_else(|e| panic!("{} step {k}: {}", P::NAME, e.message));
        get_all(&mut c, &c_all_vr, &mut all);
        ext.record(0, &all, k);
        get_all(&mut p, &p_all_vr, &mut all);
        ext.record(c_all.len(), &all, k);
    }
    println!(
        "{} + {}: {STEPS} steps in {:.2} s",
        C::NAME,
        P::NAME,
        start.elapsed().as_secs_f64()
    );
    ext
}

/// +1 / -1 square wave of period `period`, with holds of half a period.
fn square(t: f64, period: f64) -> f64 {
    if (t / period).fract() < 0.5 {
        1.0
    } else {
        -1.0
    }
}

/// A drive in four phases: a fast square wave (0.2 s), long holds far
/// beyond the limit (5 s at +, 5 s at -), a slow square wave (4 s), repeated.
fn limit_pattern(t: f64) -> f64 {
    let phase = t % 30.0;
    if phase < 10.0 {
        square(phase, 0.2)
    } else if phase < 15.0 {
        1.0
    } else if phase < 20.0 {
        -1.0
    } else {
        square(phase, 4.0)
    }
}

#[test]
fn hydraulic_force_loop_in_end_stops_and_valve_saturation_for_a_million_steps() {
    let stroke = 0.08;
    let supply = 16e6;
    // Max cylinder force about A_a p_s = 3.2 kN: ask for 20 kN either way,
    // so the valve saturates and the free load mass runs into both end stops.
    let ext = run_loop::<HydraulicForceController, HydraulicActuator>(
        &[],
        &[],
        &[("valve_command", "valve_command")],
        &[
            ("force", "force_measured"),
            ("position", "position_measured"),
            ("velocity", "velocity_measured"),
            ("pressure_a", "pressure_a_measured"),
            ("pressure_b", "pressure_b_measured"),
        ],
        "force_reference",
        "external_force",
        |t| (20e3 * limit_pattern(t), 500.0 * square(t, 7.3)),
    );
    ext.print("hydraulic loop");
    let (x_lo, x_hi) = ext.range("HydraulicActuator.position");
    assert!(
        x_lo >= -0.5e-3 && x_hi <= stroke + 0.5e-3,
        "piston left the stroke: [{x_lo}, {x_hi}]"
    );
    // It must actually have hit both end stops.
    assert!(x_lo < 1e-3 && x_hi > stroke - 1e-3, "[{x_lo}, {x_hi}]");
    // The model has no relief valve: chamber B (the annulus) is pressurised
    // beyond supply when the valve reverses on the moving load (inertia and
    // the area ratio A_a/A_b = 1.64); about 1.95 p_s is seen. The bound is
    // the cavitation floor (-1 bar) below and 2.5 p_s above.
    for p in ["pressure_a", "pressure_b"] {
        let (lo, hi) = ext.range(&format!("HydraulicActuator.{p}"));
        assert!(
            lo >= -1e5 && hi <= 2.5 * supply,
            "{p} outside [-1 bar, 2.5 supply]: [{lo}, {hi}]"
        );
    }
    let (u_lo, u_hi) = ext.range("HydraulicForceController.valve_command");
    assert!(
        u_lo >= -1.0 && u_hi <= 1.0,
        "valve_command [{u_lo}, {u_hi}]"
    );
    assert!(u_lo == -1.0 && u_hi == 1.0, "valve saturated both ways");
    let (s_lo, s_hi) = ext.range("HydraulicActuator.spool_position");
    assert!(s_lo >= -1.0 && s_hi <= 1.0, "spool [{s_lo}, {s_hi}]");
}

#[test]
fn electric_torque_loop_in_voltage_saturation_for_a_million_steps() {
    let voltage_limit = 48.0;
    // Stall torque is about 100 * 0.1 * 48 / 1 = 480 N m at the default
    // parameters; ask for 5000 N m either way so the voltage saturates,
    // with a load torque that sometimes helps and sometimes opposes.
    let ext = run_loop::<ElectricTorqueController, ElectricActuator>(
        &[],
        &[],
        &[("voltage", "voltage")],
        &[
            ("torque", "torque_measured"),
            ("angular_velocity", "velocity_measured"),
        ],
        "torque_reference",
        "external_torque",
        |t| (5000.0 * limit_pattern(t), 50.0 * square(t, 7.3)),
    );
    ext.print("electric loop");
    // `voltage` is saturated; `compensation_voltage` is the unsaturated
    // feedforward term of H(11) (it reaches about 52 V here): only finite.
    let (lo, hi) = ext.range("ElectricTorqueController.voltage");
    assert!(
        lo >= -voltage_limit && hi <= voltage_limit,
        "voltage outside +-{voltage_limit} V: [{lo}, {hi}]"
    );
    assert!(
        lo == -voltage_limit && hi == voltage_limit,
        "saturated both ways"
    );
    // Back-EMF bounds the motor speed: |w_m| <= (U + R |tau_ext| / (N k_t)) / k_b,
    // and the current by |i| <= (U + k_b |w_m|) / R.
    let (w_lo, w_hi) = ext.range("ElectricActuator.motor_velocity");
    let w_max = (voltage_limit + 1.0 * 50.0 / (100.0 * 0.1)) / 0.1;
    assert!(
        w_lo.abs() <= 1.05 * w_max && w_hi.abs() <= 1.05 * w_max,
        "motor velocity [{w_lo}, {w_hi}], bound {w_max}"
    );
    let (i_lo, i_hi) = ext.range("ElectricActuator.current");
    let i_max = (voltage_limit + 0.1 * 1.05 * w_max) / 1.0;
    assert!(
        i_lo.abs() <= i_max && i_hi.abs() <= i_max,
        "current [{i_lo}, {i_hi}], bound {i_max}"
    );
}

#[test]
fn sea_impedance_loop_with_large_steps_and_disturbances_for_a_million_steps() {
    // The SEA models have no saturation, so the loop is linear: large
    // square-wave angle references (1 rad) with long holds and external
    // torque steps; the joint must follow within a bounded excursion.
    let amplitude = 1.0;
    let ext = run_loop::<SeaImpedanceController, SeaPlant>(
        &[],
        &[],
        &[("motor_current", "motor_current")],
        &[
            ("joint_angle", "joint_angle_measured"),
            ("spring_torque", "spring_torque_measured"),
        ],
        "joint_angle_reference",
        "external_torque",
        |t| (amplitude * limit_pattern(t), 5.0 * square(t, 7.3)),
    );
    ext.print("SEA loop");
    let (q_lo, q_hi) = ext.range("SeaPlant.joint_angle");
    assert!(
        q_lo >= -3.0 * amplitude && q_hi <= 3.0 * amplitude,
        "joint angle [{q_lo}, {q_hi}]"
    );
    assert!(
        q_lo < -0.5 * amplitude && q_hi > 0.5 * amplitude,
        "it moved"
    );
}
