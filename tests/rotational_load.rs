//! RotationalLoad against the textbook closed form of a rotational
//! spring-inertia-damper (G = 0, written out here, not the model's matrix
//! exponential), and the pendulum's small-oscillation period
//! 2 pi sqrt(J/G) with gravity. The comparison with an independent scipy
//! integration lives in tests/python/test_rotational_load_scipy.py.

mod common;

use std::f64::consts::PI;

use actuator_fmus::fmi2::instance::Simulation;
use actuator_fmus::models::RotationalLoad;
use common::{mass_spring_damper_step, Sim};

type Load = Sim<RotationalLoad>;

/// Largest deviation of angle, velocity and acceleration from the closed
/// form over `t_end` in steps of `h`, each relative to the signal's peak,
/// for a torque step `tau` split between the two inputs.
fn against_closed_form(
    params: &[(&str, f64)],
    j: f64,
    b: f64,
    k: f64,
    tau: f64,
    h: f64,
    t_end: f64,
) -> [f64; 3] {
    let theta_0 = params
        .iter()
        .find(|p| p.0 == "angle_start")
        .map_or(0.0, |p| p.1);
    let mut sim = Load::new(params);
    sim.set("torque", 0.6 * tau);
    sim.set("external_torque", 0.4 * tau);
    let (mut err, mut peak) = ([0.0f64; 3], [0.0f64; 3]);
    let n = (t_end / h).round() as usize;
    for i in 0..=n {
        let want = mass_spring_damper_step(j, b, k, i as f64 * h).map(|x| tau * x);
        let got = [
            sim.get("angle") - theta_0,
            sim.get("angular_velocity"),
            sim.get("angular_acceleration"),
        ];
        for c in 0..3 {
            peak[c] = peak[c].max(want[c].abs());
            err[c] = err[c].max((got[c] - want[c]).abs());
        }
        if i < n {
            sim.step(h);
        }
    }
    let rel = [err[0] / peak[0], err[1] / peak[1], err[2] / peak[2]];
    println!(
        "{params:?}: max error / peak: angle {:.2e}, velocity {:.2e}, acceleration {:.2e}",
        rel[0], rel[1], rel[2]
    );
    rel
}

#[test]
fn without_gravity_a_torque_step_matches_the_closed_form_to_1e_12() {
    // Underdamped spring: J = 0.5 kg.m2, B = 1, K = 200 N.m/rad
    // (w_n = 20 rad/s, zeta = 0.05), 1 s = 3.2 periods, starting at 0.3 rad.
    let p = [("inertia", 0.5), ("stiffness", 200.0), ("angle_start", 0.3)];
    let rel = against_closed_form(&p, 0.5, 1.0, 200.0, 3.0, 1e-4, 1.0);
    assert!(rel.iter().all(|&e| e < 1e-12), "{rel:?}");
    // The defaults (J = 1, B = 1, no spring): omega -> tau/B with time constant J/B.
    let rel = against_closed_form(&[], 1.0, 1.0, 0.0, 2.0, 1e-4, 2.0);
    assert!(rel.iter().all(|&e| e < 1e-12), "{rel:?}");
    // A free inertia (B = K = 0), in 1 ms steps.
    let rel = against_closed_form(&[("damping", 0.0)], 1.0, 0.0, 0.0, 2.0, 1e-3, 2.0);
    assert!(rel.iter().all(|&e| e < 1e-12), "{rel:?}");
}

/// The period of a free undamped pendulum released from rest at
/// `amplitude` rad from angle_down, from the times its angle crosses
/// angle_down (linear interpolation between steps), over `cycles` periods.
fn pendulum_period(
    inertia: f64,
    gravity: f64,
    angle_down: f64,
    amplitude: f64,
    cycles: usize,
) -> f64 {
    let mut sim = Load::new(&[
        ("inertia", inertia),
        ("damping", 0.0),
        ("gravity_torque", gravity),
        ("angle_down", angle_down),
        ("angle_start", angle_down + amplitude),
    ]);
    let h = 1e-4;
    let mut crossings = Vec::new();
    let mut previous = amplitude;
    while crossings.len() < 2 * cycles + 1 {
        sim.step(h);
        let z = sim.get("angle") - angle_down;
        if previous.signum() != z.signum() {
            crossings.push(sim.time - h * z / (z - previous));
        }
        previous = z;
    }
    (crossings[2 * cycles] - crossings[0]) / cycles as f64
}

#[test]
fn the_pendulum_swings_with_the_small_oscillation_period_within_0_1_percent() {
    // J = 0.2 kg.m2, G = 12 N.m (T = 2 pi sqrt(J/G) = 0.811 s); 1 deg
    // swings about angle_down = -90 deg, over ten periods.
    let (j, g): (f64, f64) = (0.2, 12.0);
    let expected = 2.0 * PI * (j / g).sqrt();
    let period = pendulum_period(j, g, -PI / 2.0, 1f64.to_radians(), 10);
    let rel = (period - expected) / expected;
    println!("pendulum period {period:.6} s, 2 pi sqrt(J/G) = {expected:.6} s, relative {rel:.2e}");
    assert!(rel.abs() < 1e-3, "{rel}");
    // A 60 deg swing is visibly slower (the large-amplitude series,
    // T = T0 (1 + a^2/16 + 11 a^4/3072): +7.3 %), so the test sees the sine.
    let a = 60f64.to_radians();
    let large = pendulum_period(j, g, -PI / 2.0, a, 2);
    let series = expected * (1.0 + a * a / 16.0 + 11.0 * a.powi(4) / 3072.0);
    println!("60 deg swing: period {large:.6} s, series {series:.6} s");
    assert!(
        ((large - series) / series).abs() < 1e-3,
        "{large} vs {series}"
    );
    assert!(large > expected * 1.06);
}

#[test]
fn gravity_holds_the_load_where_the_torques_balance() {
    // tau = G sin(theta - theta_down) at rest: a 6 N.m torque against
    // G = 12 N.m holds the load 30 deg from angle_down.
    let mut sim = Load::new(&[("gravity_torque", 12.0), ("damping", 2.0), ("inertia", 0.2)]);
    sim.set("torque", 6.0);
    assert_eq!(sim.get("angular_acceleration"), 30.0);
    sim.run_until(20.0, 1e-3, |_| {});
    let theta = sim.get("angle");
    println!("rest angle {:.12} deg, expected 30", theta.to_degrees());
    assert!((theta - PI / 6.0).abs() < 1e-10, "{theta}");
    assert!(sim.get("angular_acceleration").abs() < 1e-9);
}

#[test]
fn saved_and_deserialised_states_continue_bitwise_the_same_with_and_without_gravity() {
    let run = |sim: &mut Load| -> Vec<u64> {
        (0..200)
            .map(|_| {
                sim.step(1e-4);
                sim.get("angle").to_bits()
            })
            .collect()
    };
    for g in [0.0, 12.0] {
        let p = [("gravity_torque", g), ("inertia", 0.2), ("stiffness", 5.0)];
        let mut a = Load::new(&p);
        a.set("torque", 4.0);
        a.run_until(0.05, 1e-4, |_| {});
        let t_saved = a.time;
        let mut saved: *mut Simulation<RotationalLoad> = std::ptr::null_mut();
        a.inst.get_state(&mut saved).unwrap();
        let bytes = a.inst.serialize_state(saved).unwrap();
        let original = run(&mut a);
        a.inst.set_state(saved).unwrap();
        a.time = t_saved;
        assert_eq!(run(&mut a), original, "G = {g}: rolled back");
        let mut b = Load::new(&p);
        let mut restored: *mut Simulation<RotationalLoad> = std::ptr::null_mut();
        b.inst.deserialize_state(&bytes, &mut restored).unwrap();
        b.inst.set_state(restored).unwrap();
        b.time = t_saved;
        assert_eq!(run(&mut b), original, "G = {g}: deserialised");
        a.inst.free_state(&mut saved).unwrap();
        b.inst.free_state(&mut restored).unwrap();
    }
}
