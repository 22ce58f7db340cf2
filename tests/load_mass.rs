//! LoadMass against the closed-form response of a mass-spring-damper,
//! M z'' + B z' + K z = F, z = x - x_0, written out here from the
//! textbook solution (not the model's matrix exponential), and the
//! independence of its results from the communication step.

mod common;

use actuator_fmus::models::LoadMass;
use common::{mass_spring_damper_step, Sim};

type Mass = Sim<LoadMass>;

/// docs/model-reference.md defaults, restated.
const M: f64 = 50.0;
const B: f64 = 700.0;
const X0: f64 = 0.04;

/// Step times within this of a communication point count as at it.
const ON_GRID: f64 = 1e-12;

/// The force held over [t, t + h).
fn held(steps: &[(f64, f64)], t: f64) -> f64 {
    steps
        .iter()
        .rev()
        .find(|(at, _)| *at <= t + ON_GRID)
        .map_or(0.0, |s| s.1)
}

/// The response to a held force that changes at the given times: a sum of
/// shifted unit step responses (superposition, the system is linear).
fn response(m: f64, b: f64, k: f64, steps: &[(f64, f64)], t: f64) -> [f64; 3] {
    let mut out = [0.0; 3];
    let mut previous = 0.0;
    for &(at, force) in steps.iter().filter(|s| s.0 <= t + ON_GRID) {
        let r = mass_spring_damper_step(m, b, k, (t - at).max(0.0));
        for i in 0..3 {
            out[i] += (force - previous) * r[i];
        }
        previous = force;
    }
    out
}

/// Largest deviation of the simulated position, velocity and acceleration
/// from the closed form, each relative to that signal's largest magnitude.
fn run_against_closed_form(k: f64, b: f64, steps: &[(f64, f64)], h: f64, t_end: f64) -> [f64; 3] {
    let mut sim = Mass::new(&[("stiffness", k), ("damping", b)]);
    let mut err = [0.0f64; 3];
    let mut peak = [0.0f64; 3];
    let n = (t_end / h).round() as usize;
    for i in 0..n {
        let t = i as f64 * h;
        // The force held over [t, t + h), split between the two inputs.
        let f = held(steps, t);
        sim.set("force", 0.7 * f);
        sim.set("external_force", 0.3 * f);
        // acceleration has direct feedthrough: x'' just after t, with the new force.
        let want = response(M, b, k, steps, t);
        let got = [
            sim.get("position") - X0,
            sim.get("velocity"),
            sim.get("acceleration"),
        ];
        for j in 0..3 {
            peak[j] = peak[j].max(want[j].abs());
            err[j] = err[j].max((got[j] - want[j]).abs());
        }
        sim.step(h);
    }
    let t = n as f64 * h;
    let exact = response(M, b, k, steps, t);
    for j in 0..2 {
        let got = [sim.get("position") - X0, sim.get("velocity")][j];
        err[j] = err[j].max((got - exact[j]).abs());
    }
    [err[0] / peak[0], err[1] / peak[1], err[2] / peak[2]]
}

/// docs/model-reference.md: position, velocity and acceleration "agree to
/// 1.5e-13 of their peaks" (measured at most 1.45e-13: K = B = 0, position).
const DOCUMENTED: f64 = 1.5e-13;

fn check(label: &str, rel: [f64; 3], limit: f64) {
    println!(
        "{label}: max error / peak: position {:.2e}, velocity {:.2e}, acceleration {:.2e}",
        rel[0], rel[1], rel[2]
    );
    assert!(rel.iter().all(|&e| e < limit), "{label}: {rel:?}");
}

#[test]
fn a_force_step_on_an_underdamped_spring_matches_the_closed_form() {
    let k = 1e5;
    let (wn, zeta) = ((k / M).sqrt(), B / (2.0 * (k * M).sqrt()));
    println!(
        "K = {k} N/m: w_n = {wn:.2} rad/s, zeta = {zeta:.4}, 0.5 s = {:.2} periods",
        0.5 * wn * (1.0 - zeta * zeta).sqrt() / (2.0 * std::f64::consts::PI)
    );
    let rel = run_against_closed_form(k, B, &[(0.0, 250.0)], 1e-4, 0.5);
    check("K = 1e5 N/m, 250 N step", rel, DOCUMENTED);
}

#[test]
fn b_force_step_without_spring_matches_the_closed_form() {
    // K = 0 (the default): v -> F/B with time constant M/B.
    println!("K = 0: time constant M/B = {:.2} ms", M / B * 1e3);
    let rel = run_against_closed_form(0.0, B, &[(0.0, 100.0)], 1e-4, 0.5);
    check("K = 0, 100 N step", rel, DOCUMENTED);
    // K = B = 0: a free mass, x = F t^2 / (2 M).
    let rel = run_against_closed_form(0.0, 0.0, &[(0.0, 100.0)], 1e-4, 0.5);
    check("K = B = 0, 100 N step", rel, DOCUMENTED);
}

#[test]
fn c_a_force_changing_at_step_boundaries_is_integrated_exactly() {
    // Zero-order hold is exact for a piecewise-constant force: the result is
    // the superposition of step responses, here with a 1 ms step.
    let steps = [(0.0, 300.0), (0.05, -120.0), (0.123, 40.0), (0.2, 0.0)];
    let rel = run_against_closed_form(2e4, 300.0, &steps, 1e-3, 0.4);
    check(
        "K = 2e4 N/m, B = 300 N.s/m, four force levels, 1 ms",
        rel,
        DOCUMENTED,
    );
}

#[test]
fn d_results_do_not_depend_on_the_step_size() {
    // 1 ms and 0.1 ms steps with a constant input reach the same states
    // at the common times (only rounding differs).
    let params = [("stiffness", 1e5), ("damping", B)];
    let mut coarse = Mass::new(&params);
    let mut fine = Mass::new(&params);
    for s in [&mut coarse, &mut fine] {
        s.set("force", 250.0);
        s.set("external_force", -50.0);
    }
    let (mut dx, mut dv, mut x_peak, mut v_peak) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for _ in 0..500 {
        coarse.step(1e-3);
        for _ in 0..10 {
            fine.step(1e-4);
        }
        let (xc, xf) = (coarse.get("position") - X0, fine.get("position") - X0);
        let (vc, vf) = (coarse.get("velocity"), fine.get("velocity"));
        dx = dx.max((xc - xf).abs());
        dv = dv.max((vc - vf).abs());
        x_peak = x_peak.max(xf.abs());
        v_peak = v_peak.max(vf.abs());
    }
    println!(
        "1 ms against 0.1 ms steps over 0.5 s: position {:.2e}, velocity {:.2e} of their peaks",
        dx / x_peak,
        dv / v_peak
    );
    // docs/model-reference.md: "the same states at common times to 2e-13"
    // (measured 1.04e-13 and 1.99e-13).
    assert!(dx / x_peak < 2e-13 && dv / v_peak < 2e-13);
}

#[test]
fn e_the_spring_pulls_back_to_position_start_and_rests_at_f_over_k() {
    let k = 5e4;
    let mut sim = Mass::new(&[("stiffness", k), ("position_start", -0.01)]);
    assert_eq!(sim.get("position"), -0.01);
    assert_eq!(sim.get("velocity"), 0.0);
    sim.set("external_force", 200.0);
    // Feedthrough: the acceleration follows the input before any step.
    assert_eq!(sim.get("acceleration"), 200.0 / M);
    sim.run_until(5.0, 1e-3, |_| {});
    let x = sim.get("position");
    println!("rest position {x} m, closed form {}", -0.01 + 200.0 / k);
    assert!((x - (-0.01 + 200.0 / k)).abs() < 1e-12);
    assert!(sim.get("acceleration").abs() < 1e-9);
}
