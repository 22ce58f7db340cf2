//! SeaPlant physics against independent calculations: closed forms written
//! out here from docs/model-reference.md and seed 002 S(1)-(9), not the
//! model's code.

mod common;

use actuator_fmus::fmi2::instance::Simulation;
use actuator_fmus::models::SeaPlant;
use common::Sim;
use nalgebra::{Complex, Matrix3};
use std::f64::consts::PI;

type Sea = Sim<SeaPlant>;

// docs/model-reference.md defaults, restated so the tests do not read them
// from the model.
const I_M: f64 = 0.2223;
const B_M: f64 = 1.383;
const K: f64 = 219.0;
const I_J: f64 = 0.0140;
const B_J: f64 = 0.0959;
const BETA: f64 = 5.134;

const OUTPUTS: [&str; 5] = [
    "spring_torque",
    "joint_angle",
    "joint_velocity",
    "motor_angle",
    "motor_velocity",
];

/// Times at which `x` changes sign, linearly interpolated between samples.
fn zero_crossings(t: &[f64], x: &[f64]) -> Vec<f64> {
    (1..x.len())
        .filter(|&i| x[i - 1] != 0.0 && x[i - 1].signum() != x[i].signum())
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * x[i - 1] / (x[i - 1] - x[i]))
        .collect()
}

/// Angular frequency from the first and last of the half periods between crossings.
fn frequency_from_crossings(c: &[f64]) -> f64 {
    PI * (c.len() - 1) as f64 / (c[c.len() - 1] - c[0])
}

#[test]
fn a_undamped_spring_mode_rings_at_the_two_mass_frequency() {
    // Relative coordinate d = q_m - q_j: d'' = (beta i - k d)/I_m - k d/I_j,
    // so d'' + w^2 d = beta i / I_m with w^2 = k (I_m + I_j) / (I_m I_j).
    let w = (K * (I_M + I_J) / (I_M * I_J)).sqrt();
    let i = 1.5;
    // Two excitations: an initial deflection at rest, and a current step
    // (d oscillates about beta i / (I_m w^2)); (q_m(0), i_m, mean tau_k).
    let cases = [(0.01, 0.0, 0.0), (0.0, i, K * BETA * i / (I_M * w * w))];
    for (q_m0, current, tau_mean) in cases {
        let mut sim = Sea::new(&[
            ("motor_damping", 0.0),
            ("joint_damping", 0.0),
            ("motor_angle_start", q_m0),
        ]);
        sim.set("motor_current", current);
        // Closed form: d = d_ss + (d_0 - d_ss) cos(w t), tau_k = k d.
        let d_ss = BETA * current / (I_M * w * w);
        let exact = |t: f64| K * (d_ss + (q_m0 - d_ss) * (w * t).cos());
        let amplitude = K * (q_m0 - d_ss).abs();
        let (mut t, mut x) = (vec![0.0], vec![sim.get("spring_torque") - tau_mean]);
        let mut err = (sim.get("spring_torque") - exact(0.0)).abs();
        sim.run_until(0.5, 1e-4, |s| {
            t.push(s.time);
            x.push(s.get("spring_torque") - tau_mean);
            err = err.max((s.get("spring_torque") - exact(s.time)).abs());
        });
        let c = zero_crossings(&t, &x);
        assert!(c.len() >= 15, "{} crossings", c.len());
        let measured = frequency_from_crossings(&c);
        let f_err = (measured - w).abs() / w;
        let rel = err / amplitude;
        println!(
            "(a) i = {current}: w = {measured} rad/s from the crossings, closed form {w}, rel. error {f_err:.2e}; \
             spring torque against the closed form over 0.5 s: {rel:.2e} of its amplitude"
        );
        // The step is exact (matrix exponential): what is left is rounding
        // over 5000 steps, measured 5.0e-12 and 2.4e-11 of the amplitude
        // (allowed 5e-11), and the crossings' linear interpolation of the
        // frequency, measured 8.1e-10 (allowed 2e-9).
        assert!(
            rel < 5e-11,
            "spring torque off the closed form by {rel:.2e} of its amplitude"
        );
        assert!(f_err < 2e-9, "w = {measured}, closed form {w}");
    }
}

#[test]
fn b_external_torque_against_a_held_motor_deflects_the_spring_by_tau_over_k() {
    let tau = 2.0;
    // Held by a huge reflected inertia and friction: the motor creeps at
    // tau/(b_m + b_j), so tau_k = -tau b_m/(b_m + b_j) = -tau (1 - 1e-7).
    let mut held = Sea::new(&[("motor_inertia", 1e4), ("motor_damping", 1e6)]);
    held.set("external_torque", tau);
    // Held by the balancing current beta i_m = -tau_ext: everything stops.
    let mut balanced = Sea::new(&[]);
    balanced.set("external_torque", tau);
    balanced.set("motor_current", -tau / BETA);
    for (name, sim) in [("held", &mut held), ("balanced", &mut balanced)] {
        sim.run_until(8.0, 1e-3, |_| {});
        let tau_k = sim.get("spring_torque");
        let deflection = sim.get("joint_angle") - sim.get("motor_angle");
        let (e_tau, e_def) = (
            (tau_k + tau).abs() / tau,
            (deflection - tau / K).abs() / (tau / K),
        );
        println!("(b) {name}: tau_k = {tau_k}, q_j - q_m = {deflection}, rel. errors {e_tau:.1e} {e_def:.1e}");
        assert!(e_tau < 1e-6, "{name}: tau_k = {tau_k}, expected {}", -tau);
        assert!(
            e_def < 1e-6,
            "{name}: deflection {deflection}, expected {}",
            tau / K
        );
    }
    assert!(balanced.get("joint_velocity").abs() < 1e-9);
}

#[test]
fn c_constant_current_on_a_free_joint_gives_the_friction_limited_speed() {
    // Steady state q_m' = q_j' = w: motor beta i = b_m w + tau_k, joint
    // tau_k = b_j w, so w = beta i/(b_m + b_j), tau_k = b_j beta i/(b_m + b_j).
    let i = 1.0;
    let w = BETA * i / (B_M + B_J);
    let tau_k = B_J * w;
    let mut sim = Sea::new(&[]);
    sim.set("motor_current", i);
    // Slowest pole -(b_m + b_j)/(I_m + I_j) ~ -6.3/s: 8 s leaves e^-50.
    sim.run_until(8.0, 1e-3, |_| {});
    for (name, want) in [
        ("motor_velocity", w),
        ("joint_velocity", w),
        ("spring_torque", tau_k),
    ] {
        let got = sim.get(name);
        let err = (got - want).abs() / want;
        println!("(c) {name} = {got}, closed form {want}, rel. error {err:.1e}");
        assert!(err < 1e-9, "{name} = {got}, closed form {want}");
    }
}

// (d) With r(s) of S(6), P_F(s) P_L(s) of S(9) and S(3) reduces to
//   q_j/i_m = beta k / (s c(s)),  tau_k/i_m = P_F = beta k (I_j s + b_j) / c(s),
//   c(s) = (I_m s + b_m)(I_j s^2 + b_j s + k) + k (I_j s + b_j) = c3 s^3 + c2 s^2 + c1 s + c0.
const C: [f64; 4] = [
    K * (B_M + B_J),
    K * (I_M + I_J) + B_M * B_J,
    I_M * B_J + B_M * I_J,
    I_M * I_J,
];

fn c_of(s: Complex<f64>) -> Complex<f64> {
    ((s * C[3] + C[2]) * s + C[1]) * s + C[0]
}

fn dc_of(s: Complex<f64>) -> Complex<f64> {
    (s * (3.0 * C[3]) + 2.0 * C[2]) * s + C[1]
}

/// The three roots of c(s): companion-matrix eigenvalues, polished by Newton.
fn poles() -> Vec<Complex<f64>> {
    let (a2, a1, a0) = (C[2] / C[3], C[1] / C[3], C[0] / C[3]);
    let companion = Matrix3::new(-a2, -a1, -a0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    companion
        .complex_eigenvalues()
        .iter()
        .map(|&p0| (0..5).fold(p0, |p, _| p - c_of(p) / dc_of(p)))
        .collect()
}

/// Step responses (q_j, tau_k) to a current step of `i` at t = 0, by
/// residues of beta k i / (s^2 c(s)) and beta k i (I_j s + b_j) / (s c(s)).
fn step_response(i: f64, t: f64, poles: &[Complex<f64>]) -> (f64, f64) {
    let g = BETA * K * i;
    // Double pole at 0: coefficient of s in e^(st)/c(s), with
    // 1/c = a0 + a1 s + ...; the ramp g a0 t is the speed of test (c).
    let (a0, a1) = (1.0 / C[0], -C[1] / (C[0] * C[0]));
    let mut q = g * (a0 * t + a1);
    let mut tau = g * B_J / C[0];
    for &p in poles {
        let e = (p * t).exp() / dc_of(p);
        q += (e * g / (p * p)).re;
        tau += (e * g * (p * I_J + B_J) / p).re;
    }
    (q, tau)
}

#[test]
fn d_current_step_follows_the_s9_s3_transfer_functions() {
    // First check the reduction above against S(3), S(6), S(9) as printed.
    for s in [
        Complex::new(0.3, 2.0),
        Complex::new(-1.0, 40.0),
        Complex::new(5.0, -300.0),
    ] {
        let p_l = 1.0 / (s * s * I_J + s * B_J);
        let r = (s * s * I_J + s * B_J) / (s * s * I_J + s * B_J + K);
        let p_f = r * (BETA * K) / (s * s * I_M + s * B_M + r * K);
        let reduced_q = BETA * K / (s * c_of(s));
        let reduced_tau = (s * I_J + B_J) * (BETA * K) / c_of(s);
        assert!((p_f * p_l - reduced_q).norm() < 1e-12 * reduced_q.norm());
        assert!((p_f - reduced_tau).norm() < 1e-12 * reduced_tau.norm());
    }
    let poles = poles();
    assert!(poles
        .iter()
        .all(|p| c_of(*p).norm() < 1e-9 * C[0] && p.re < 0.0));
    let i = 0.8;
    for h in [1e-4, 1e-3] {
        let mut sim = Sea::new(&[]);
        sim.set("motor_current", i);
        let (mut e_q, mut e_tau, mut q_max, mut tau_max) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        sim.run_until(1.0, h, |s| {
            let (q, tau) = step_response(i, s.time, &poles);
            e_q = e_q.max((s.get("joint_angle") - q).abs());
            e_tau = e_tau.max((s.get("spring_torque") - tau).abs());
            q_max = q_max.max(q.abs());
            tau_max = tau_max.max(tau.abs());
        });
        println!(
            "(d) h = {h}: max |q_j - closed form| = {e_q:.2e} rad of {q_max:.3} rad, \
             max |tau_k - closed form| = {e_tau:.2e} N.m of {tau_max:.3} N.m"
        );
        assert!(e_q < 1e-9 * q_max, "q_j error {e_q}");
        assert!(e_tau < 1e-9 * tau_max, "tau_k error {e_tau}");
    }
}

#[test]
fn e_out_of_range_parameters_are_rejected_by_name() {
    let cases: &[(&str, f64)] = &[
        ("motor_inertia", 0.0),
        ("motor_inertia", -0.1),
        ("spring_stiffness", 0.0),
        ("joint_inertia", 0.0),
        ("current_gain", 0.0),
        ("current_gain", -5.0),
        ("motor_damping", -0.1),
        ("joint_damping", -1e-3),
    ];
    for (name, value) in cases {
        let err = Sea::try_new(&[(name, *value)])
            .err()
            .unwrap_or_else(|| panic!("{name} = {value} accepted"));
        assert!(err.contains(name), "{name} = {value}: {err}");
        // The declared range refuses it when it is set, before initialisation.
        assert!(err.contains("fmi2SetReal"), "{name} = {value}: {err}");
    }
    // The undamped plant is physical.
    assert!(Sea::try_new(&[("motor_damping", 0.0), ("joint_damping", 0.0)]).is_ok());
}

#[test]
fn f_results_do_not_depend_on_communication_step() {
    // Inputs piecewise constant, switching at t = 0.1 (a multiple of every h).
    let run = |h: f64| {
        let mut sim = Sea::new(&[("joint_angle_start", 0.05)]);
        sim.set("motor_current", 0.7);
        sim.set("external_torque", -0.3);
        sim.run_until(0.1, h, |_| {});
        sim.set("motor_current", -1.2);
        sim.set("external_torque", 0.5);
        sim.run_until(0.2, h, |_| {});
        OUTPUTS.map(|name| sim.get(name))
    };
    let reference = run(1e-5);
    // Stated tolerance: 1e-10 of each output's scale (torque 1 N.m,
    // angle 0.1 rad, velocity 1 rad/s); the method has no truncation error.
    let scale = [1.0, 0.1, 1.0, 0.1, 1.0];
    for h in [1e-4, 1e-3, 1e-2] {
        let r = run(h);
        let worst = (0..5)
            .map(|k| (r[k] - reference[k]).abs() / reference[k].abs().max(scale[k]))
            .fold(0.0, f64::max);
        println!("(f) h = {h}: worst relative difference to h = 1e-5: {worst:.1e}");
        assert!(worst < 1e-10, "h = {h}: {r:?} vs {reference:?}");
    }
}

/// Outputs after each of `n` steps of `h`, with the inputs set first.
fn continue_run(sim: &mut Sea, n: usize, h: f64) -> Vec<[f64; 5]> {
    sim.set("motor_current", -0.2);
    sim.set("external_torque", 0.1);
    let mut out = Vec::new();
    for k in 0..n {
        // The step size changes midway, so the cached step map is rebuilt.
        sim.step(if k < n / 2 { h } else { 3.0 * h });
        out.push(OUTPUTS.map(|name| sim.get(name)));
    }
    out
}

#[test]
fn g_saved_restored_and_serialised_states_continue_identically() {
    let mut a = Sea::new(&[("motor_angle_start", 0.02)]);
    a.set("motor_current", 0.5);
    a.run_until(0.05, 1e-4, |_| {});
    let t_saved = a.time;
    let mut saved: *mut Simulation<SeaPlant> = std::ptr::null_mut();
    a.inst.get_state(&mut saved).unwrap();
    let bytes = a.inst.serialize_state(saved).unwrap();
    let original = continue_run(&mut a, 400, 1e-4);

    // Rolled back in the same instance.
    a.inst.set_state(saved).unwrap();
    a.time = t_saved;
    assert_eq!(continue_run(&mut a, 400, 1e-4), original);

    // Deserialised into a fresh instance that never stepped.
    let mut b = Sea::new(&[]);
    let mut restored: *mut Simulation<SeaPlant> = std::ptr::null_mut();
    b.inst.deserialize_state(&bytes, &mut restored).unwrap();
    b.inst.set_state(restored).unwrap();
    b.time = t_saved;
    let replay = continue_run(&mut b, 400, 1e-4);
    let differing = replay.iter().zip(&original).filter(|(x, y)| x != y).count();
    println!(
        "(g) {} steps after deserialisation, {differing} differ",
        replay.len()
    );
    assert_eq!(replay, original, "bitwise identical continuation");

    a.inst.free_state(&mut saved).unwrap();
    b.inst.free_state(&mut restored).unwrap();
}
