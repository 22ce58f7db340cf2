//! ElectricActuator physics against independent calculations: closed forms
//! written out here from docs/model-reference.md and seed 000 H(7), H(17), not the model's code.

mod common;

use actuator_fmus::models::ElectricActuator;
use common::{close, Sim};
use nalgebra::{Complex, DMatrix, DVector, Matrix3, Matrix4};

type Ele = Sim<ElectricActuator>;

// The documented defaults (docs/model-reference.md), restated so the tests do not read them from the model.
const N: f64 = 100.0;
const K_TE: f64 = 2.7e4;
const J_M: f64 = 4.0e-5;
const B_M: f64 = 1.0e-4;
const K_I: f64 = 0.1;
const K_W: f64 = 0.1;
const R: f64 = 1.0;
const V_MAX: f64 = 48.0;
const J_L: f64 = 1.0;
const B_L: f64 = 1.0;

/// Free load at constant voltage, steady state: w_m = N w_l, T_l = B_l w_l,
/// and the motor torque balance K_i (V - K_w w_m) / R = B_m w_m + T_l / N
/// give w_m = (K_i V / R) / (K_i K_w / R + B_m + B_l / N^2).
fn free_running_motor_speed(v: f64, r: f64, b_l: f64) -> f64 {
    (K_I * v / r) / (K_I * K_W / r + B_M + b_l / (N * N))
}

#[test]
fn held_load_carries_the_stall_torque() {
    // Motor stalled (w_m = 0): I = V / R, and the motor torque K_i I reaches
    // the load multiplied by N, so T_l = N K_i V / R.
    let v = 12.0;
    let stall = N * K_I * v / R;
    // (1) The load held by an external torque that balances the stall torque;
    // if the model's gain were wrong the load would drift instead.
    let mut sim = Ele::new(&[]);
    sim.set("voltage", v);
    sim.set("external_torque", -stall);
    sim.run_until(0.5, 1e-3, |_| {});
    close(sim.get("torque"), stall, 1e-7, "held: torque");
    close(sim.get("current"), v / R, 1e-7, "held: current");
    assert!(sim.get("angular_velocity").abs() < 1e-9);
    assert!(sim.get("motor_velocity").abs() < 1e-7);
    // The transmission is wound up by T_l / K_te.
    let twist = sim.get("motor_angle") / N - sim.get("angle");
    close(twist, stall / K_TE, 1e-6, "held: twist");

    // (2) The load blocked by a huge inertia: nothing balances it by construction.
    let mut sim = Ele::new(&[("load_inertia", 1e9)]);
    sim.set("voltage", v);
    sim.run_until(0.5, 1e-3, |_| {});
    close(sim.get("torque"), stall, 1e-6, "blocked: torque");
    close(sim.get("current"), v / R, 1e-6, "blocked: current");

    // The calculated parameter states the stall torque at the supply limit.
    close(
        sim.get("stall_torque"),
        N * K_I * V_MAX / R,
        1e-12,
        "stall_torque",
    );
}

#[test]
fn free_load_runs_at_the_torque_balance_speed() {
    // Defaults, and a set with other R and B_l so that no term hides another.
    for (v, r, b_l) in [(12.0, R, B_L), (-30.0, 2.0, 5.0)] {
        let w_m = free_running_motor_speed(v, r, b_l);
        let mut sim = Ele::new(&[("resistance", r), ("load_damping", b_l)]);
        sim.set("voltage", v);
        sim.run_until(0.5, 1e-3, |_| {});
        close(sim.get("motor_velocity"), w_m, 1e-7, "motor velocity");
        close(sim.get("angular_velocity"), w_m / N, 1e-7, "load velocity");
        close(sim.get("torque"), b_l * w_m / N, 1e-7, "torque");
        close(sim.get("current"), (v - K_W * w_m) / r, 1e-7, "current");
    }
}

#[test]
fn torque_stays_accurate_after_many_motor_turns() {
    // 20 s at full voltage: the rotor turns about 9400 rad, yet the torque
    // must still equal B_l w_l, and the angles advance at the no-load speed.
    let w_m = free_running_motor_speed(V_MAX, R, B_L);
    let mut sim = Ele::new(&[]);
    sim.set("voltage", V_MAX);
    sim.run_until(19.0, 1e-2, |_| {});
    let (theta_m, theta_l) = (sim.get("motor_angle"), sim.get("angle"));
    sim.run_until(20.0, 1e-2, |_| {});
    close(sim.get("torque"), B_L * w_m / N, 1e-7, "torque");
    close(
        sim.get("motor_angle") - theta_m,
        w_m,
        1e-7,
        "motor turn in 1 s",
    );
    close(
        sim.get("angle") - theta_l,
        w_m / N,
        1e-7,
        "load turn in 1 s",
    );
    assert!(sim.get("motor_angle") > 9000.0);
}

/// Monic polynomial s^n + c[n-1] s^(n-1) + ... + c[0]: roots as the
/// eigenvalues of its companion matrix (n = 3 here).
fn cubic_roots(d: [f64; 4]) -> [Complex<f64>; 3] {
    let [d3, d2, d1, d0] = d;
    let m = Matrix3::new(-d2 / d3, -d1 / d3, -d0 / d3, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    let e = m.complex_eigenvalues();
    [e[0], e[1], e[2]]
}

/// Denominator of H(7), Psi N^2 (R (J_m s + B_m) + K_i K_w) + R K_te (J_l s + B_l)
/// with Psi = J_l s^2 + B_l s + K_te, expanded: [s^3, s^2, s, 1] coefficients.
fn h7_denominator(b_m: f64, k_w: f64, b_l: f64) -> [f64; 4] {
    let a = R * J_M * N * N;
    let b = (R * b_m + K_I * k_w) * N * N;
    [
        J_L * a,
        J_L * b + b_l * a,
        b_l * b + K_TE * a + R * K_TE * J_L,
        K_TE * b + R * K_TE * b_l,
    ]
}

/// Poles of a sampled signal by Prony's method: fit the linear recurrence
/// y[k+4] = sum a_j y[k+j] by least squares; its characteristic roots are
/// exp(p dt). Order 4 = three poles plus the constant (root 1) of a step.
fn prony_poles(y: &[f64], dt: f64) -> Vec<Complex<f64>> {
    let rows = y.len() - 4;
    let a = DMatrix::from_fn(rows, 4, |i, j| y[i + j]);
    let b = DVector::from_fn(rows, |i, _| y[i + 4]);
    let c = a.svd(true, true).solve(&b, 1e-14).unwrap();
    let companion = Matrix4::new(
        c[3], c[2], c[1], c[0], 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0,
    );
    companion
        .complex_eigenvalues()
        .iter()
        .map(|z| z.ln() / dt)
        .collect()
}

#[test]
fn undamped_transmission_rings_at_the_two_inertia_frequency() {
    // No damping, no back-emf: J_m N^2 and J_l on a spring K_te. A voltage
    // step gives T_l(t) = T_ss (1 - cos(w_n t)), with
    // w_n = sqrt(K_te (J_m N^2 + J_l) / (J_m N^2 J_l)) and
    // T_ss = N K_i (V / R) J_l / (J_l + J_m N^2).
    let jr = J_M * N * N;
    let w_n = (K_TE * (jr + J_L) / (jr * J_L)).sqrt();
    // Cross-check: H(7)'s undamped denominator has the roots 0 and +-j w_n.
    let poles = cubic_roots(h7_denominator(0.0, 0.0, 0.0));
    let w_h7 = poles.iter().map(|p| p.im.abs()).fold(0.0, f64::max);
    close(w_h7, w_n, 1e-9, "H(7) undamped pole");

    let v = 1.0;
    let t_ss = N * K_I * v / R * J_L / (J_L + jr);
    let mut sim = Ele::new(&[
        ("motor_damping", 0.0),
        ("back_emf_constant", 0.0),
        ("load_damping", 0.0),
    ]);
    sim.set("voltage", v);
    let h = 1e-5;
    let mut crossings = Vec::new();
    let mut prev = -t_ss;
    let mut worst: f64 = 0.0;
    sim.run_until(0.2, h, |s| {
        let d = s.get("torque") - t_ss;
        if prev.signum() != d.signum() {
            // Linear interpolation of the zero crossing within the step.
            crossings.push(s.time - h * d / (d - prev));
        }
        prev = d;
        worst = worst.max((d + t_ss * (s.time * w_n).cos()).abs());
    });
    assert!(worst < 1e-7 * t_ss, "waveform error {worst} of {t_ss}");
    // Half a period between crossings of the mean.
    let half = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let w_measured = std::f64::consts::PI / half;
    println!(
        "undamped: w = {w_measured} rad/s from {} crossings, closed form {w_n}",
        crossings.len()
    );
    close(w_measured, w_n, 1e-2, "oscillation frequency");
    close(
        sim.get("resonance_frequency"),
        w_n,
        1e-12,
        "resonance_frequency",
    );
}

#[test]
fn voltage_step_response_has_the_poles_and_waveform_of_h7() {
    // Default damping. Poles of H(7)'s denominator; the torque response to a
    // step V is the inverse Laplace transform of V H(s) / s by residues:
    // T_l(t) = V (H(0) + sum_k num(p_k) / (p_k den'(p_k)) exp(p_k t)).
    let den = h7_denominator(B_M, K_W, B_L);
    let poles = cubic_roots(den);
    let num = |s: Complex<f64>| (s * J_L + B_L) * (K_I * K_TE * N);
    let den_at = |s: Complex<f64>| ((s * den[0] + den[1]) * s + den[2]) * s + den[3];
    let dden = |s: Complex<f64>| (s * (3.0 * den[0]) + 2.0 * den[1]) * s + den[2];
    for p in poles {
        assert!(den_at(p).norm() < 1e-9 * den[3], "root {p}");
    }
    let v = 10.0;
    let h0 = K_I * K_TE * B_L * N / den[3];
    let exact = |t: f64| {
        let sum: Complex<f64> = poles
            .iter()
            .map(|&p| num(p) / (p * dden(p)) * (p * t).exp())
            .sum();
        v * (h0 + sum.re)
    };

    let dt = 5e-4;
    let mut sim = Ele::new(&[]);
    sim.set("voltage", v);
    let mut samples = vec![sim.get("torque")];
    let mut worst: f64 = 0.0;
    sim.run_until(0.06, dt, |s| {
        let t_l = s.get("torque");
        samples.push(t_l);
        worst = worst.max((t_l - exact(s.time)).abs());
    });
    let peak = samples.iter().copied().fold(0.0, f64::max);
    assert!(worst < 1e-6 * peak, "waveform error {worst} of peak {peak}");

    // The oscillation measured from the simulated torque alone (Prony).
    let measured = prony_poles(&samples, dt);
    let osc_h7 = poles.iter().find(|p| p.im > 0.0).unwrap();
    let osc_sim = measured.iter().find(|p| p.im > 0.0).unwrap();
    println!("damped: H(7) pole {osc_h7}, measured {osc_sim}");
    close(osc_sim.im, osc_h7.im, 1e-2, "damped oscillation frequency");
    close(osc_sim.re, osc_h7.re, 1e-2, "oscillation decay rate");
}

#[test]
fn voltage_is_clamped_to_the_limit() {
    // Blocked load: the current is the clamped voltage over R.
    for (limit, command) in [(V_MAX, 100.0), (V_MAX, -100.0), (24.0, 30.0)] {
        let mut sim = Ele::new(&[("load_inertia", 1e9), ("voltage_limit", limit)]);
        sim.set("voltage", command);
        sim.run_until(0.5, 1e-3, |_| {});
        let v = limit.copysign(command);
        close(sim.get("current"), v / R, 1e-6, "blocked: current");
        close(sim.get("torque"), N * K_I * v / R, 1e-6, "blocked: torque");
    }
    // Free load: the no-load speed of the clamped voltage.
    let mut sim = Ele::new(&[]);
    sim.set("voltage", -1000.0);
    sim.run_until(0.5, 1e-3, |_| {});
    let w_m = free_running_motor_speed(-V_MAX, R, B_L);
    close(sim.get("motor_velocity"), w_m, 1e-7, "free: motor velocity");
}

#[test]
fn out_of_range_parameters_are_rejected_by_name() {
    let cases: &[(&str, f64)] = &[
        ("gear_ratio", 0.0),
        ("gear_ratio", -100.0),
        ("transmission_stiffness", 0.0),
        ("motor_inertia", 0.0),
        ("load_inertia", 0.0),
        ("torque_constant", 0.0),
        ("resistance", 0.0),
        ("voltage_limit", 0.0),
        ("motor_damping", -1e-4),
        ("load_damping", -1.0),
        ("back_emf_constant", -0.1),
    ];
    for (name, value) in cases {
        let err = Ele::try_new(&[(name, *value)])
            .err()
            .unwrap_or_else(|| panic!("{name} = {value} accepted"));
        assert!(err.contains(name), "{name} = {value}: {err}");
    }
    // Zero damping and back-emf are physical (the undamped test uses them).
    assert!(Ele::try_new(&[("motor_damping", 0.0), ("back_emf_constant", 0.0)]).is_ok());
}

const OUTPUTS: [&str; 6] = [
    "torque",
    "angle",
    "angular_velocity",
    "motor_angle",
    "motor_velocity",
    "current",
];
// Scale of each output in the scenario below: N.m, rad, rad/s, rad, rad/s, A.
const SCALE: [f64; 6] = [200.0, 0.1, 2.0, 10.0, 200.0, 20.0];
const SAMPLE: f64 = 1e-2;

/// Voltage steps 20 V, -20 V at 20 ms, 5 V at 50 ms against a -30 N.m
/// external torque, 0.1 s: each step hits the transmission while it rings.
/// The outputs every SAMPLE seconds (a multiple of every step `h`).
fn trajectory(tolerance: Option<f64>, h: f64) -> Vec<[f64; 6]> {
    let mut sim = Ele::with_tolerance(&[], tolerance).unwrap();
    sim.set("external_torque", -30.0);
    let per_sample = (SAMPLE / h).round() as usize;
    let mut out = Vec::new();
    for i in 0..(0.1 / h).round() as usize {
        let t = i as f64 * h;
        sim.set(
            "voltage",
            if t < 0.02 - 1e-9 {
                20.0
            } else if t < 0.05 - 1e-9 {
                -20.0
            } else {
                5.0
            },
        );
        sim.step(h);
        if (i + 1) % per_sample == 0 {
            out.push(OUTPUTS.map(|name| sim.get(name)));
        }
    }
    out
}

/// Largest difference of each output over the samples, as a fraction of its scale.
fn worst_difference(a: &[[f64; 6]], b: &[[f64; 6]]) -> [f64; 6] {
    assert_eq!(a.len(), b.len());
    let mut worst = [0.0f64; 6];
    for (x, y) in a.iter().zip(b) {
        for i in 0..6 {
            worst[i] = worst[i].max((x[i] - y[i]).abs() / SCALE[i]);
        }
    }
    worst
}

#[test]
fn results_do_not_depend_on_communication_step() {
    let reference = trajectory(None, 1e-5);
    // Stated tolerance: 1e-6 of each output's scale.
    for h in [1e-4, 1e-3, 1e-2] {
        let worst = worst_difference(&trajectory(None, h), &reference);
        for (i, w) in worst.iter().enumerate() {
            println!("h = {h}: {}: difference {:.2e}", OUTPUTS[i], w * SCALE[i]);
            assert!(
                *w <= 1e-6,
                "h = {h}: {} differs by {w:e} of scale",
                OUTPUTS[i]
            );
        }
    }
}

#[test]
fn default_tolerance_error_against_tight_reference() {
    // The figures in the FMU documentation come from this test.
    for h in [1e-4, 1e-3] {
        let worst = worst_difference(&trajectory(None, h), &trajectory(Some(1e-11), h));
        for (i, w) in worst.iter().enumerate() {
            println!("h = {h}: {}: error {:.2e}", OUTPUTS[i], w * SCALE[i]);
            assert!(*w <= 1e-6, "h = {h}: {} error {w:e} of scale", OUTPUTS[i]);
        }
    }
}

#[test]
fn a_communication_step_of_a_tenth_of_a_millisecond_costs_one_internal_step() {
    // The resonance (~300 rad/s) does not force the integrator below 0.1 ms:
    // one Dormand-Prince step per fmi2DoStep (the first, from an initial
    // guess, takes three), none rejected.
    let mut sim = Ele::new(&[]);
    sim.set("voltage", 20.0);
    let start = std::time::Instant::now();
    sim.run_until(0.3, 1e-4, |_| {});
    let per_step = start.elapsed() / 3000;
    let ctl = sim.inst.sim.model.solver;
    println!(
        "0.1 ms: {} accepted, {} rejected, {per_step:?} per doStep",
        ctl.accepted, ctl.rejected
    );
    assert!(ctl.accepted <= 3002, "{} internal steps", ctl.accepted);
    assert_eq!(ctl.rejected, 0);
    // At 10 ms the internal step is set by accuracy, not by the step size.
    let mut sim = Ele::new(&[]);
    sim.set("voltage", 20.0);
    sim.run_until(0.3, 1e-2, |_| {});
    let ctl = sim.inst.sim.model.solver;
    println!(
        "10 ms: {} accepted, {} rejected",
        ctl.accepted, ctl.rejected
    );
    assert!(ctl.accepted + ctl.rejected < 1000);
}
