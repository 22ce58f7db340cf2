//! ElectricActuator's effects beyond seed 000 (docs/model-reference.md,
//! ElectricActuator: added effects): each against a calculation written out
//! here from the documented equations (the catalogue's torsion curve, the
//! Dahl loop's closed form, first-order current responses, the two-node
//! thermal solution, torque balances, an energy balance), none reading the
//! model's own functions; and the defaults against trajectories recorded
//! from the model before the effects existed.

mod common;

use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, FmuModel, Instance};
use actuator_fmus::models::ElectricActuator;
use common::{close, solve, vr, Sim};
use std::f64::consts::PI;

type E = ElectricActuator;
type Ele = Sim<E>;

// The documented defaults, restated so the tests do not read them from the model.
const N: f64 = 100.0;
const K1: f64 = 2.7e4;
const J_M: f64 = 4.0e-5;
const B_M: f64 = 1.0e-4;
const K_I: f64 = 0.1;
const K_W: f64 = 0.1;
const R: f64 = 1.0;
const V_MAX: f64 = 48.0;
const J_L: f64 = 1.0;
const B_L: f64 = 1.0;
// The datasheet's winding-housing resistance, not pi.
#[allow(clippy::approx_constant)]
const R_TH1: f64 = 3.14;
const R_TH2: f64 = 32.7;
const TAU_W: f64 = 98.0;
const TAU_H: f64 = 4680.0;
const T_AMB: f64 = 298.15;
const ARCMIN: f64 = PI / (180.0 * 60.0);

/// Instantiate with Real parameters and the Integer drive_mode (1 voltage,
/// 2 current), then initialise.
fn start(reals: &[(&str, f64)], mode: i32) -> Result<Ele, String> {
    let mut inst = Instance::<E>::in_process("test");
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set(BaseType::Integer, &[vr::<E>("drive_mode")], |_| {
        Value::Integer(mode)
    })
    .map_err(|e| e.message)?;
    for (name, value) in reals {
        inst.set(BaseType::Real, &[vr::<E>(name)], |_| Value::Real(*value))
            .map_err(|e| e.message)?;
    }
    inst.exit_initialization_mode().map_err(|e| e.message)?;
    Ok(Sim { inst, time: 0.0 })
}

fn sim(reals: &[(&str, f64)], mode: i32) -> Ele {
    start(reals, mode).expect("initialisation")
}

// ---------------------------------------------------------------------------
// Defaults: the trajectories of the model before the effects existed.

const OUT: [&str; 6] = [
    "torque",
    "angle",
    "angular_velocity",
    "motor_angle",
    "motor_velocity",
    "current",
];

/// Rows of tests/data/electric_defaults_before_effects.csv: every output of
/// the default model at every 1/100 of each run, recorded in process from
/// the ElectricActuator of commit 03d203a (the last one before the
/// effects), in four scenarios.
fn recorded() -> Vec<(String, usize, [f64; 6])> {
    common::recorded_rows(include_str!("data/electric_defaults_before_effects.csv"))
}

/// The recorded scenarios' inputs (voltage, external torque) at time t.
fn scenario_inputs(scenario: &str, t: f64) -> (f64, f64) {
    match scenario {
        "sat" => (
            if t < 0.1 { 100.0 } else { -60.0 },
            if t < 0.15 { 50.0 } else { -50.0 },
        ),
        "params" => (
            if t < 0.05 {
                10.0
            } else if t < 0.2 {
                -8.0
            } else {
                3.0
            },
            5.0,
        ),
        _ => (
            if t < 0.05 {
                20.0
            } else if t < 0.1 {
                -20.0
            } else {
                5.0
            },
            -30.0,
        ),
    }
}

#[test]
fn defaults_reproduce_the_trajectories_recorded_before_the_effects_existed() {
    let rows = recorded();
    let mut worst = 0.0f64;
    for scenario in ["v_1e-4", "v_1e-3", "sat", "params"] {
        let want: Vec<_> = rows.iter().filter(|r| r.0 == scenario).collect();
        assert_eq!(want.len(), 100, "{scenario}");
        let (params, h, steps): (&[(&str, f64)], f64, usize) = match scenario {
            "v_1e-4" => (&[], 1e-4, 3000),
            "v_1e-3" => (&[], 1e-3, 300),
            "sat" => (&[], 1e-4, 3000),
            _ => (
                &[
                    ("gear_ratio", 50.0),
                    ("transmission_stiffness", 1e4),
                    ("resistance", 2.0),
                    ("load_inertia", 0.5),
                    ("back_emf_constant", 0.05),
                    ("motor_damping", 3e-4),
                    ("load_damping", 4.0),
                ],
                1e-4,
                3000,
            ),
        };
        let mut s = Ele::new(params);
        let mut got = Vec::new();
        for i in 0..steps {
            let t = i as f64 * h;
            let (v, t_ext) = scenario_inputs(scenario, t);
            s.set("voltage", v);
            s.set("external_torque", t_ext);
            s.inst.do_step(t, h).unwrap();
            got.push(OUT.map(|o| s.get(o)));
        }
        for k in 0..6 {
            let range = want
                .iter()
                .map(|r| r.2[k].abs())
                .fold(0.0, f64::max)
                .max(1e-12);
            for (_, step, y) in &want {
                worst = worst.max((got[step - 1][k] - y[k]).abs() / range);
            }
        }
    }
    println!("largest difference from the recorded trajectories: {worst:e} of each signal's range");
    assert!(worst <= 1e-12, "defaults changed: {worst:e} of range");
}

// ---------------------------------------------------------------------------
// Harmonic-drive stiffness: the catalogue's three regions.

/// The catalogue's torsion at torque T >= 0 (T1, T2, K1, K2, K3).
fn catalogue_torsion(t: f64, t1: f64, t2: f64, k2: f64, k3: f64) -> f64 {
    if t <= t1 {
        t / K1
    } else if t <= t2 {
        t1 / K1 + (t - t1) / k2
    } else {
        t1 / K1 + (t2 - t1) / k2 + (t - t2) / k3
    }
}

/// The motor held by a huge rotor inertia, the load well damped.
fn held_motor() -> Vec<(&'static str, f64)> {
    vec![("motor_inertia", 1e9), ("load_damping", 300.0)]
}

#[test]
fn static_torsion_follows_the_three_stiffness_regions() {
    let (t1, t2, k2, k3) = (20.0, 60.0, 3.7e4, 4.7e4);
    for torque in [12.0, 35.0, 95.0, -35.0] {
        let mut p = held_motor();
        p.extend([
            ("torque_t1", t1),
            ("torque_t2", t2),
            ("stiffness_k2", k2),
            ("stiffness_k3", k3),
        ]);
        let mut s = sim(&p, 1);
        // The load pushed back by -torque: at rest the gear transmits torque.
        s.set("external_torque", -torque);
        s.run_until(0.6, 1e-3, |_| {});
        let want = catalogue_torsion(torque.abs(), t1, t2, k2, k3).copysign(torque);
        close(
            s.get("torsion"),
            want,
            1e-6,
            &format!("torsion at {torque} N.m"),
        );
        close(s.get("torque"), torque, 1e-6, "transmitted torque");
        // The torsion is the angle difference the outputs show.
        let twist = s.get("motor_angle") / N - s.get("angle");
        close(twist, want, 1e-6, "motor_angle / N - angle");
    }
}

// ---------------------------------------------------------------------------
// Hysteresis (Dahl element).

/// One slow sinusoidal torque cycle of amplitude `amplitude` on the load
/// with the motor held: the (torsion, torque) samples of the second cycle.
fn hysteresis_cycle(theta_h: f64, amplitude: f64) -> Vec<(f64, f64)> {
    let mut p = held_motor();
    p.push(("hysteresis_loss", theta_h));
    let mut s = sim(&p, 1);
    let (period, h): (f64, f64) = (2.0, 2e-4);
    let mut loop_points = Vec::new();
    let steps = (2.0 * period / h).round() as usize;
    for k in 0..steps {
        let t = k as f64 * h;
        s.set(
            "external_torque",
            -amplitude * (2.0 * PI * t / period).sin(),
        );
        s.step(h);
        if k as f64 * h >= period {
            loop_points.push((s.get("torsion"), s.get("torque")));
        }
    }
    loop_points
}

#[test]
fn a_slow_torque_cycle_leaves_a_loop_as_wide_as_the_hysteresis_loss() {
    let theta_h = 2.0 * ARCMIN;
    let t_h = K1 * theta_h / 2.0;
    let amplitude = 60.0;
    let pts = hysteresis_cycle(theta_h, amplitude);
    // Torsion where the transmitted torque crosses zero, rising and falling.
    let mut crossings = Vec::new();
    for w in pts.windows(2) {
        let ((p0, t0), (p1, t1)) = (w[0], w[1]);
        if t0 == 0.0 || (t0 < 0.0) != (t1 < 0.0) {
            crossings.push(p0 + (p1 - p0) * (0.0 - t0) / (t1 - t0));
        }
    }
    assert!(crossings.len() >= 2, "{crossings:?}");
    let width = crossings.iter().cloned().fold(f64::MIN, f64::max)
        - crossings.iter().cloned().fold(f64::MAX, f64::min);
    println!(
        "loop width at zero torque {:.4} arcmin (theta_h 2 arcmin)",
        width / ARCMIN
    );
    close(width, theta_h, 0.02, "loop width at zero torque");

    // Energy per cycle: the loop's area (shoelace) against the Dahl loop's
    // closed form with torsion amplitude A and k = K1 / T_h:
    // the branches T_d = +-T_h (1 - 2 exp(-k (A -+ phi))) enclose
    // 4 T_h A - 4 T_h^2 / K1 (1 - exp(-2 k A)).
    let area: f64 = pts
        .windows(2)
        .map(|w| 0.5 * (w[1].1 + w[0].1) * (w[1].0 - w[0].0))
        .sum::<f64>()
        .abs();
    let a = pts.iter().map(|p| p.0.abs()).fold(0.0, f64::max);
    let k = K1 / t_h;
    let want = 4.0 * t_h * a - 4.0 * t_h * t_h / K1 * (1.0 - (-2.0 * k * a).exp());
    println!("energy per cycle {area:.5e} J, Dahl closed form {want:.5e} J");
    close(area, want, 0.01, "energy dissipated per cycle");
}

// ---------------------------------------------------------------------------
// Amplifier: current loop, inductance, limits.

/// The time at which samples (t, y) first reach `level`, interpolated.
fn time_to(samples: &[(f64, f64)], level: f64) -> f64 {
    let w = samples
        .windows(2)
        .find(|w| w[1].1 >= level)
        .expect("level reached");
    w[0].0 + (w[1].0 - w[0].0) * (level - w[0].1) / (w[1].1 - w[0].1)
}

#[test]
fn current_loop_step_is_first_order_with_the_loop_bandwidth() {
    // K_p I_ref = 25 V: the loop stays below the 48 V supply.
    let (l, f_c, i_ref) = (1e-3, 2000.0, 2.0);
    let mut p = held_motor();
    p.extend([("winding_inductance", l), ("current_loop_bandwidth", f_c)]);
    let mut s = sim(&p, 2);
    s.set("current_reference", i_ref);
    let mut samples = vec![(0.0, 0.0)];
    let h = 2e-6;
    s.run_until(1e-3, h, |s| samples.push((s.time, s.get("current"))));
    let tau = time_to(&samples, i_ref * (1.0 - (-1.0f64).exp()));
    close(
        tau,
        1.0 / (2.0 * PI * f_c),
        0.01,
        "current-loop time constant",
    );
    // First order all along: I = I_ref (1 - exp(-t / tau)).
    for &(t, i) in &samples {
        let want = i_ref * (1.0 - (-2.0 * PI * f_c * t).exp());
        assert!((i - want).abs() < 0.01 * i_ref, "t {t}: {i} vs {want}");
    }
}

#[test]
fn inductance_in_voltage_mode_gives_the_winding_time_constant() {
    let (l, r, v) = (2e-3, 1.0, 3.0);
    let mut p = held_motor();
    p.push(("winding_inductance", l));
    let mut s = sim(&p, 1);
    s.set("voltage", v);
    let mut samples = vec![(0.0, 0.0)];
    s.run_until(10e-3, 5e-6, |s| samples.push((s.time, s.get("current"))));
    let tau = time_to(&samples, v / r * (1.0 - (-1.0f64).exp()));
    println!("winding time constant {tau:e} s, L/R = {:e} s", l / r);
    close(tau, l / r, 1e-3, "L/R");
}

#[test]
fn current_and_voltage_limits_hold_and_the_corner_is_where_the_formula_puts_it() {
    let i_max = 12.0;
    // Current mode through the PI loop, a large reference, the load free:
    // the current stays at I_max until the back-emf takes the voltage.
    let mut s = sim(
        &[
            ("winding_inductance", 0.5e-3),
            ("current_limit", i_max),
            ("load_damping", 0.0),
        ],
        2,
    );
    s.set("current_reference", 40.0);
    let (mut i_peak, mut v_peak) = (0.0f64, 0.0f64);
    s.run_until(2.0, 1e-4, |s| {
        i_peak = i_peak.max(s.get("current").abs());
        v_peak = v_peak.max(s.get("applied_voltage").abs());
    });
    assert!(i_peak <= i_max * (1.0 + 1e-9), "current {i_peak} > {i_max}");
    assert!(
        v_peak <= V_MAX * (1.0 + 1e-12),
        "voltage {v_peak} > {V_MAX}"
    );

    // Torque-speed envelope (voltage mode, algebraic current): below the
    // corner speed w_c = (V_max - R I_max) / K_w the current is held at
    // I_max, above it the voltage limit sets it, I = (V_max - K_w w) / R.
    let w_corner = (V_MAX - R * i_max) / K_W;
    // (-118 N.m: held only by B_m, so slow to settle: 1.4 s time constant.)
    let mut below = 0;
    for (t_load, t_end) in [(-118.0, 25.0), (-100.0, 3.0), (-20.0, 3.0)] {
        let mut s = sim(&[("current_limit", i_max), ("load_damping", 0.0)], 1);
        s.set("voltage", 100.0);
        s.set("external_torque", t_load);
        s.run_until(t_end, 1e-3, |_| {});
        let (w, i) = (s.get("motor_velocity"), s.get("current"));
        // Torque balance at the motor: K_i I = B_m w + |T_load| / N.
        let want_i = (B_M * w - t_load / N) / K_I;
        close(i, want_i, 1e-5, "torque balance");
        below += usize::from(w < w_corner);
        if w < w_corner {
            close(i, i_max, 1e-9, "current held at the limit below the corner");
        } else {
            close(
                i,
                (V_MAX - K_W * w) / R,
                1e-9,
                "voltage-limited above the corner",
            );
            assert!(i < i_max);
        }
        println!("load {t_load} N.m: w_m {w:.1} rad/s (corner {w_corner:.1}), I {i:.3} A");
    }
    assert_eq!(below, 1, "one speed below the corner, two above");
}

// ---------------------------------------------------------------------------
// Heating.

/// The two-node thermal response to a constant loss P from ambient:
/// x' = A x + b P with x = (T_w - T_amb, T_h - T_amb), solved by the
/// eigenvalues of A (closed form for a 2x2 matrix).
fn thermal_rise(p: f64, tau_w: f64, tau_h: f64, t: f64) -> f64 {
    let c_w = tau_w / R_TH1;
    let c_h = tau_h / R_TH2;
    let (a11, a12) = (-1.0 / (R_TH1 * c_w), 1.0 / (R_TH1 * c_w));
    let (a21, a22) = (1.0 / (R_TH1 * c_h), -(1.0 / R_TH1 + 1.0 / R_TH2) / c_h);
    let tr = a11 + a22;
    let det = a11 * a22 - a12 * a21;
    let disc = (tr * tr / 4.0 - det).sqrt();
    let (l1, l2) = (tr / 2.0 + disc, tr / 2.0 - disc);
    // Steady state: T_w - T_amb = P (R_th1 + R_th2); homogeneous part
    // x(t) = x_ss + c1 v1 e^(l1 t) + c2 v2 e^(l2 t), x(0) = 0.
    let x_ss = [p * (R_TH1 + R_TH2), p * R_TH2];
    // Eigenvectors (a12, l - a11).
    let (v1, v2) = ([a12, l1 - a11], [a12, l2 - a11]);
    // Solve c1 v1 + c2 v2 = -x_ss.
    let d = v1[0] * v2[1] - v2[0] * v1[1];
    let c1 = (-x_ss[0] * v2[1] + x_ss[1] * v2[0]) / d;
    let c2 = (-v1[0] * x_ss[1] + v1[1] * x_ss[0]) / d;
    x_ss[0] + c1 * v1[0] * (l1 * t).exp() + c2 * v2[0] * (l2 * t).exp()
}

#[test]
fn constant_current_heats_the_winding_as_the_two_node_model() {
    // Current mode, algebraic current, motor held: I = I_ref exactly.
    let i = 1.5;
    let p_loss = i * i * R;
    // The datasheet defaults, and both time constants ten times shorter
    // (so that the run to the steady state stays short).
    for (tau_w, tau_h, t_end) in [(TAU_W, TAU_H, 2000.0), (TAU_W / 10.0, TAU_H / 10.0, 4000.0)] {
        let mut p = held_motor();
        p.extend([
            ("winding_thermal_time_constant", tau_w),
            ("housing_thermal_time_constant", tau_h),
        ]);
        let mut s = sim(&p, 2);
        s.set("current_reference", i);
        let mut worst = 0.0f64;
        let rise_ss = p_loss * (R_TH1 + R_TH2);
        let rise_end = thermal_rise(p_loss, tau_w, tau_h, t_end);
        s.run_until(t_end, 1.0, |s| {
            let want = thermal_rise(p_loss, tau_w, tau_h, s.time);
            worst = worst.max((s.get("winding_temperature") - T_AMB - want).abs());
        });
        println!("tau_w {tau_w} s, tau_h {tau_h} s: largest error of the winding rise {worst:.3e} K of {rise_end:.3} K at {t_end} s");
        assert!(worst < 0.005 * rise_end, "{worst}");
        close(s.get("copper_loss"), p_loss, 1e-9, "copper loss");
        if tau_h * 8.0 < t_end {
            close(
                s.get("winding_temperature") - T_AMB,
                rise_ss,
                0.005,
                "steady rise",
            );
        }
    }
}

#[test]
fn resistance_rising_with_temperature_reaches_the_coupled_steady_state() {
    let (i, alpha) = (1.5, 3.93e-3);
    let mut p = held_motor();
    // Time constants ten times shorter than the defaults: a short run.
    p.extend([
        ("resistance_temperature_coefficient", alpha),
        ("winding_thermal_time_constant", TAU_W / 10.0),
        ("housing_thermal_time_constant", TAU_H / 10.0),
    ]);
    let mut s = sim(&p, 2);
    s.set("current_reference", i);
    s.run_until(5000.0, 1.0, |_| {});
    // T_w - T_amb = I^2 R (1 + alpha (T_w - 298.15)) (R_th1 + R_th2), T_amb = 298.15 K.
    let r_th = R_TH1 + R_TH2;
    let rise = i * i * R * r_th / (1.0 - alpha * i * i * R * r_th);
    close(
        s.get("winding_temperature") - T_AMB,
        rise,
        0.005,
        "coupled steady rise",
    );
    close(
        s.get("copper_loss"),
        i * i * R * (1.0 + alpha * rise),
        0.005,
        "copper loss at the hot resistance",
    );
}

// ---------------------------------------------------------------------------
// Friction and mesh efficiency.

/// Smooth Stribeck friction at the motor as documented.
fn friction(w: f64, t_nl: f64, t_st: f64, w_brk: f64) -> f64 {
    let (w_st, w_c) = (2f64.sqrt() * w_brk, w_brk / 10.0);
    (2.0 * std::f64::consts::E).sqrt() * (t_st - t_nl) * (-(w / w_st).powi(2)).exp() * w / w_st
        + t_nl * (w / w_c).tanh()
}

#[test]
fn steady_speed_solves_the_torque_balance_with_friction_and_mesh_loss() {
    let (t_nl, t_st, w_brk, eta) = (0.05, 0.08, 1.0, 0.7);
    let p = [
        ("no_load_running_torque", t_nl),
        ("no_load_starting_torque", t_st),
        ("breakaway_velocity", w_brk),
        ("gear_efficiency", eta),
    ];
    // (voltage, external torque): the motor drives a load torque, then the
    // load drives the motor (a torque pushing the load forward harder than
    // the motor turns it).
    for (v, t_ext, driving) in [(24.0, -60.0, true), (6.0, 150.0, false)] {
        let mut s = sim(&p, 1);
        s.set("voltage", v);
        s.set("external_torque", t_ext);
        s.run_until(4.0, 1e-3, |_| {});
        // Steady: T_tr = B_l w_l - T_ext, w_l = w_m / N, and at the motor
        // K_i (V - K_w w) / R = B_m w + T_f(w) + T_tr / N + c |T_tr| / N.
        let balance = |w: f64| {
            let t_tr = B_L * w / N - t_ext;
            let c = if t_tr * w >= 0.0 {
                1.0 / eta - 1.0
            } else {
                1.0 - eta
            };
            K_I * (v - K_W * w) / R
                - B_M * w
                - friction(w, t_nl, t_st, w_brk)
                - t_tr / N
                - c * t_tr.abs() / N * (w / (w_brk / 10.0)).tanh()
        };
        let w = solve(1.0, 470.0, balance);
        let got = s.get("motor_velocity");
        println!("V {v}, T_ext {t_ext}: w_m {got:.4} rad/s, torque balance {w:.4}");
        close(got, w, 0.005, "steady motor speed");
        let t_tr = s.get("torque");
        assert_eq!(t_tr * got >= 0.0, driving);
        // Motor torque: T_tr / (N eta) driving, eta T_tr / N back-driven, plus friction.
        let gear = if driving {
            t_tr / (N * eta)
        } else {
            eta * t_tr / N
        };
        close(
            s.get("motor_torque"),
            gear + friction(got, t_nl, t_st, w_brk) + B_M * got,
            0.005,
            "motor torque",
        );
    }
}

#[test]
fn the_motor_breaks_away_at_the_no_load_starting_torque() {
    let (t_nl, t_st, w_brk) = (0.05, 0.08, 1.0);
    // A slow ramp of motor torque (current mode, algebraic current) on a
    // light undamped load: the rotor creeps up the friction curve and
    // breaks away where the friction peaks.
    let mut s = sim(
        &[
            ("no_load_running_torque", t_nl),
            ("no_load_starting_torque", t_st),
            ("breakaway_velocity", w_brk),
            ("load_inertia", 1e-3),
            ("load_damping", 0.0),
        ],
        2,
    );
    let rate = 0.05; // N.m/s of motor torque
    let mut breakaway = None;
    s.run_until(2.5, 1e-4, |s| {
        let torque = rate * s.time;
        s.set("current_reference", torque / K_I);
        if breakaway.is_none() && s.get("motor_velocity") > w_brk {
            breakaway = Some(s.get("motor_torque"));
        }
    });
    let t_b = breakaway.expect("the motor broke away");
    println!(
        "breakaway at motor torque {:.2} N.cm (no_load_starting_torque {:.2} N.cm)",
        t_b * 100.0,
        t_st * 100.0
    );
    close(t_b, t_st, 0.02, "breakaway torque");
}

// ---------------------------------------------------------------------------
// Energy with every effect on.

#[test]
fn electrical_energy_goes_to_losses_and_stored_energy() {
    let (t1, t2, k2, k3) = (15.0, 40.0, 3.5e4, 4.5e4);
    let theta_h = 1.5 * ARCMIN;
    let (l, alpha) = (0.8e-3, 3.93e-3);
    let p = [
        ("winding_inductance", l),
        ("current_limit", 20.0),
        ("torque_t1", t1),
        ("torque_t2", t2),
        ("stiffness_k2", k2),
        ("stiffness_k3", k3),
        ("hysteresis_loss", theta_h),
        ("no_load_running_torque", 0.03),
        ("no_load_starting_torque", 0.05),
        ("gear_efficiency", 0.8),
        ("resistance_temperature_coefficient", alpha),
        ("ambient_temperature", 318.15),
    ];
    let mut s = sim(&p, 2);
    let spring = |phi: f64| {
        // Energy of the catalogue spring: the integral of its torque.
        let a = phi.abs();
        let (p1, p2) = (t1 / K1, t1 / K1 + (t2 - t1) / k2);
        if a <= p1 {
            0.5 * K1 * a * a
        } else if a <= p2 {
            0.5 * t1 * p1 + t1 * (a - p1) + 0.5 * k2 * (a - p1).powi(2)
        } else {
            0.5 * t1 * p1
                + 0.5 * (t1 + t2) * (p2 - p1)
                + t2 * (a - p2)
                + 0.5 * k3 * (a - p2).powi(2)
        }
    };
    let spring_torque = |phi: f64| {
        let a = phi.abs();
        let (p1, p2) = (t1 / K1, t1 / K1 + (t2 - t1) / k2);
        let t = if a <= p1 {
            K1 * a
        } else if a <= p2 {
            t1 + k2 * (a - p1)
        } else {
            t2 + k3 * (a - p2)
        };
        t.copysign(phi)
    };
    #[derive(Clone, Copy)]
    struct Row {
        p_el: f64,
        copper: f64,
        fr: f64,
        w_m: f64,
        w_l: f64,
        t_ext: f64,
        i: f64,
        phi: f64,
        t_tr: f64,
    }
    let read = |s: &mut Ele, t_ext: f64| Row {
        p_el: s.get("electrical_power"),
        copper: s.get("copper_loss"),
        fr: s.get("friction_torque"),
        w_m: s.get("motor_velocity"),
        w_l: s.get("angular_velocity"),
        t_ext,
        i: s.get("current"),
        phi: s.get("torsion"),
        t_tr: s.get("torque"),
    };
    let h = 2e-5;
    let mut rows = vec![read(&mut s, 0.0)];
    let steps = (0.6 / h) as usize;
    for k in 0..steps {
        let t = k as f64 * h;
        let i_ref = 15.0 * (2.0 * PI * 3.0 * t).sin() + if t > 0.3 { 8.0 } else { 0.0 };
        let t_ext = -20.0 * (2.0 * PI * 2.0 * t).sin();
        s.set("current_reference", i_ref);
        s.set("external_torque", t_ext);
        s.step(h);
        rows.push(read(&mut s, t_ext));
    }
    let trap = |f: &dyn Fn(&Row) -> f64| -> f64 {
        rows.windows(2)
            .map(|w| 0.5 * (f(&w[0]) + f(&w[1])) * h)
            .sum()
    };
    let e_el = trap(&|r| r.p_el);
    let copper = trap(&|r| r.copper);
    let friction = trap(&|r| r.fr * r.w_m);
    let viscous = trap(&|r| B_M * r.w_m * r.w_m + B_L * r.w_l * r.w_l);
    let external = trap(&|r| r.t_ext * r.w_l);
    // Hysteresis: the Dahl torque T_tr - T_k(phi) over the torsion travelled.
    let hysteresis: f64 = rows
        .windows(2)
        .map(|w| {
            let d = |r: &Row| r.t_tr - spring_torque(r.phi);
            0.5 * (d(&w[0]) + d(&w[1])) * (w[1].phi - w[0].phi)
        })
        .sum();
    let last = rows.last().unwrap();
    let stored = 0.5 * J_M * last.w_m.powi(2)
        + 0.5 * J_L * last.w_l.powi(2)
        + spring(last.phi)
        + 0.5 * l * last.i.powi(2);
    let out = copper + friction + viscous + hysteresis + stored;
    println!(
        "energy in {e_el:.4} J + external {external:.4} J; copper {copper:.4}, friction and mesh {friction:.4}, \
         viscous {viscous:.4}, hysteresis {hysteresis:.4}, stored {stored:.4} J"
    );
    assert!(friction > 0.0 && hysteresis > 0.0 && copper > 0.0);
    close(out, e_el + external, 0.01, "energy balance");
}

// ---------------------------------------------------------------------------
// Bad input, refused naming the parameter.

#[test]
fn bad_effect_parameters_are_refused_naming_them() {
    for (reals, name) in [
        (vec![("torque_t1", 20.0), ("torque_t2", 20.0)], "torque_t2"),
        (vec![("stiffness_k2", 0.0)], "stiffness_k2"),
        (vec![("stiffness_k3", -1.0)], "stiffness_k3"),
        (vec![("gear_efficiency", 0.0)], "gear_efficiency"),
        (vec![("gear_efficiency", 1.2)], "gear_efficiency"),
        (
            vec![
                ("no_load_running_torque", 0.05),
                ("no_load_starting_torque", 0.04),
            ],
            "no_load_starting_torque",
        ),
        (vec![("winding_inductance", -1e-3)], "winding_inductance"),
        (
            vec![("thermal_resistance_winding_housing", 0.0)],
            "thermal_resistance_winding_housing",
        ),
        (
            vec![("thermal_resistance_housing_ambient", -2.0)],
            "thermal_resistance_housing_ambient",
        ),
        (
            vec![("winding_thermal_time_constant", 0.0)],
            "winding_thermal_time_constant",
        ),
        (
            vec![("housing_thermal_time_constant", 0.0)],
            "housing_thermal_time_constant",
        ),
    ] {
        let err = start(&reals, 1)
            .err()
            .unwrap_or_else(|| panic!("{reals:?} accepted"));
        assert!(err.contains(name), "{reals:?}: {err}");
    }
    // An unknown drive mode.
    let err = start(&[], 3).err().expect("drive_mode 3 accepted");
    assert!(err.contains("drive_mode"), "{err}");
}

#[test]
fn current_reference_is_ignored_in_voltage_mode() {
    let mut a = sim(&[("winding_inductance", 1e-3)], 1);
    let mut b = sim(&[("winding_inductance", 1e-3)], 1);
    for s in [&mut a, &mut b] {
        s.set("voltage", 10.0);
    }
    b.set("current_reference", 30.0);
    a.run_until(0.05, 1e-4, |_| {});
    b.run_until(0.05, 1e-4, |_| {});
    assert_eq!(a.get("current"), b.get("current"));
    assert!(a.get("current") > 0.0);
}

#[test]
fn crossing_max_winding_temperature_is_signalled_once() {
    // 10 A into the held rotor: 100 W, the winding passes 50 degC within a minute.
    let limit = 323.15;
    let mut p = held_motor();
    p.push(("max_winding_temperature", limit));
    let mut s = sim(&p, 2);
    s.set("current_reference", 10.0);
    // The model itself, stepped as the runtime does, which logs each
    // warning it takes after a step.
    let m = &mut s.inst.sim.model;
    let (mut warnings, mut before) = (Vec::new(), T_AMB);
    for k in 0..6000 {
        m.do_step(k as f64 * 0.01, 0.01).unwrap();
        let t_w = m.temperatures[0];
        if let Some(w) = m.take_warning() {
            assert!(before <= limit && t_w > limit, "warned at {t_w} K");
            warnings.push(w);
        }
        before = t_w;
    }
    assert!(before > limit + 10.0, "{before}");
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("max_winding_temperature"),
        "{}",
        warnings[0]
    );
}
