//! The sensor FMUs against what each stage of the chain must give,
//! computed here from its definition: quantisation to the resolution (and
//! to an encoder's counts), saturation at the range, the lag's exact step
//! response 1 - exp(-2 pi f t), the delay in whole steps, the noise's mean
//! and standard deviation over 1e5 samples, and the same samples after a
//! state restore, in another thread and in another instance order.

mod common;

use std::f64::consts::TAU;

use actuator_fmus::fmi2::instance::{Simulation, Value};
use actuator_fmus::fmi2::{BaseType, FmuModel};
use actuator_fmus::models::{
    AngleSensor, ForceSensor, PositionSensor, PressureSensor, TorqueSensor,
};
use common::{vr, Sim};

const H: f64 = 1e-4;

/// A sensor with these Real parameters and Integer parameters, initialised.
fn sensor<M: FmuModel>(reals: &[(&str, f64)], ints: &[(&str, i32)]) -> Result<Sim<M>, String> {
    let mut inst = actuator_fmus::fmi2::Instance::<M>::in_process("test");
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    for (name, v) in reals {
        inst.set(BaseType::Real, &[vr::<M>(name)], |_| Value::Real(*v))
            .map_err(|e| e.message)?;
    }
    for (name, v) in ints {
        inst.set(BaseType::Integer, &[vr::<M>(name)], |_| Value::Integer(*v))
            .map_err(|e| e.message)?;
    }
    inst.exit_initialization_mode().map_err(|e| e.message)?;
    Ok(Sim { inst, time: 0.0 })
}

/// measured at each communication point for the signal `u(k)`.
fn trace<M: FmuModel>(sim: &mut Sim<M>, n: usize, u: impl Fn(usize) -> f64) -> Vec<f64> {
    (0..n)
        .map(|k| {
            sim.set("signal", u(k));
            let y = sim.get("measured");
            sim.step(H);
            y
        })
        .collect()
}

#[test]
fn by_default_every_sensor_is_ideal() {
    fn ideal<M: FmuModel>() {
        let mut s = sensor::<M>(&[], &[]).unwrap();
        let u = |k: usize| (k as f64 * 0.37).sin() * 1e3 + k as f64;
        let y = trace(&mut s, 200, u);
        assert!(y.iter().enumerate().all(|(k, &y)| y == u(k)), "{}", M::NAME);
    }
    ideal::<AngleSensor>();
    ideal::<PositionSensor>();
    ideal::<ForceSensor>();
    ideal::<TorqueSensor>();
    ideal::<PressureSensor>();
}

#[test]
fn quantisation_rounds_to_the_nearest_multiple_of_the_resolution() {
    let r = 0.01;
    let mut s = sensor::<PositionSensor>(&[("resolution", r)], &[]).unwrap();
    let u = |k: usize| -0.3 + k as f64 * 0.000731;
    let y = trace(&mut s, 800, u);
    for (k, &y) in y.iter().enumerate() {
        let counts = y / r;
        assert!(
            (counts - counts.round()).abs() < 1e-9,
            "{y} is not a multiple of {r}"
        );
        assert!((y - u(k)).abs() <= r / 2.0 + 1e-15, "{y} vs {}", u(k));
    }
    // A 14-bit encoder: 1000.4 counts read as 1000, 1000.6 as 1001.
    let lsb = TAU / 16384.0;
    let mut e = sensor::<AngleSensor>(&[], &[("counts_per_revolution", 16384)]).unwrap();
    let y = trace(&mut e, 2, |k| [1000.4, 1000.6][k] * lsb);
    assert_eq!(y, vec![1000.0 * lsb, 1001.0 * lsb]);
    // Both set: refused with a message naming them.
    let err = sensor::<AngleSensor>(&[("resolution", 1e-3)], &[("counts_per_revolution", 4096)])
        .err()
        .expect("refused");
    println!("{err}");
    assert!(
        err.contains("resolution") && err.contains("counts_per_revolution"),
        "{err}"
    );
}

#[test]
fn the_output_saturates_at_the_range() {
    let mut s = sensor::<ForceSensor>(
        &[
            ("minimum", -1.0),
            ("maximum", 2.0),
            ("gain", 2.0),
            ("offset", 0.5),
        ],
        &[],
    )
    .unwrap();
    let u = [5.0, -3.0, 0.25, 0.7, -0.75, -0.8];
    let y = trace(&mut s, u.len(), |k| u[k]);
    assert_eq!(y, vec![2.0, -1.0, 1.0, 1.9, -1.0, -1.0]);
    let err = sensor::<ForceSensor>(&[("minimum", 3.0), ("maximum", 2.0)], &[])
        .err()
        .expect("refused");
    assert!(err.contains("minimum") && err.contains("maximum"), "{err}");
}

#[test]
fn the_lag_is_the_exact_first_order_step_response() {
    // 50 Hz: y = 1 - exp(-2 pi f (t - t_0)) after a unit step at t_0 = 1 ms,
    // starting at the first input (0.2, held before the step).
    let f = 50.0;
    let mut s = sensor::<TorqueSensor>(&[("bandwidth", f)], &[]).unwrap();
    let k0 = 10;
    let y = trace(&mut s, 400, |k| if k < k0 { 0.2 } else { 1.0 });
    let mut worst = 0.0f64;
    for (k, &y) in y.iter().enumerate() {
        let want = if k <= k0 {
            0.2
        } else {
            1.0 - 0.8 * (-TAU * f * (k - k0) as f64 * H).exp()
        };
        worst = worst.max((y - want).abs());
    }
    println!("lag against 1 - exp(-2 pi f t): max error {worst:.1e}");
    assert!(worst < 1e-13, "{worst}");
}

#[test]
fn the_delay_is_a_whole_number_of_steps() {
    // 0.54 ms at 0.1 ms steps: round(5.4) = 5 steps; the first input before that.
    let mut s = sensor::<PressureSensor>(&[("delay", 0.54e-3)], &[]).unwrap();
    let u = |k: usize| 1e5 * (k + 1) as f64;
    let y = trace(&mut s, 50, u);
    for (k, &y) in y.iter().enumerate() {
        assert_eq!(y, u(k.saturating_sub(5)), "k = {k}");
    }
    // With the lag as well: the lag of the delayed signal.
    let mut s = sensor::<PressureSensor>(&[("delay", 0.3e-3), ("bandwidth", 100.0)], &[]).unwrap();
    let y = trace(&mut s, 20, |k| if k < 2 { 0.0 } else { 1.0 });
    let a = (-TAU * 100.0 * H).exp();
    for (k, &y) in y.iter().enumerate() {
        // The delayed step arrives at k = 5; the lag sees it from the step after.
        let want = if k <= 5 {
            0.0
        } else {
            1.0 - a.powi(k as i32 - 5)
        };
        assert!((y - want).abs() < 1e-14, "k = {k}: {y} vs {want}");
    }
    // Another step size while a delay is set: refused, naming the cause.
    let err = s
        .inst
        .do_step(s.time, 2.0 * H)
        .expect_err("refused")
        .message;
    println!("{err}");
    assert!(err.contains("constant communication step"), "{err}");
}

/// measured - signal over `n` steps of a noisy TorqueSensor (seed `seed`).
fn noise_samples(seed: i32, n: usize) -> Vec<f64> {
    let mut s = sensor::<TorqueSensor>(&[("noise_std_dev", 0.05)], &[("seed", seed)]).unwrap();
    trace(&mut s, n, |k| (k as f64 * 1e-3).sin())
        .iter()
        .enumerate()
        .map(|(k, y)| y - (k as f64 * 1e-3).sin())
        .collect()
}

#[test]
fn noise_has_the_stated_mean_and_standard_deviation_over_1e5_samples() {
    let sigma = 0.05;
    let x = noise_samples(1, 100_000);
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let std = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    // Gaussian: 68.27 % within one sigma, 95.45 % within two.
    let within = |m: f64| x.iter().filter(|v| v.abs() < m * sigma).count() as f64 / n;
    println!(
        "1e5 samples: mean {:.2e} ({:.2} % of sigma), std {std:.5} ({:+.2} %), within 1 sigma {:.4}, 2 sigma {:.4}",
        mean,
        100.0 * mean.abs() / sigma,
        100.0 * (std / sigma - 1.0),
        within(1.0),
        within(2.0)
    );
    assert!(mean.abs() < 0.02 * sigma);
    assert!((std / sigma - 1.0).abs() < 0.02);
    assert!((within(1.0) - 0.6827).abs() < 0.01 && (within(2.0) - 0.9545).abs() < 0.01);
    // Successive samples are uncorrelated.
    let lag1 = x.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (n - 1.0) / (std * std);
    assert!(lag1.abs() < 0.02, "{lag1}");
}

#[test]
fn the_same_seed_gives_the_same_samples_in_reruns_threads_and_instance_orders() {
    let alone = noise_samples(7, 3000);
    assert_eq!(noise_samples(7, 3000), alone, "rerun");
    let threaded = std::thread::spawn(|| noise_samples(7, 3000))
        .join()
        .unwrap();
    assert_eq!(threaded, alone, "another thread");
    assert_ne!(noise_samples(8, 3000), alone, "another seed");
    // Two instances stepped alternately, created in the other order.
    let mut b = sensor::<TorqueSensor>(&[("noise_std_dev", 0.05)], &[("seed", 8)]).unwrap();
    let mut a = sensor::<TorqueSensor>(&[("noise_std_dev", 0.05)], &[("seed", 7)]).unwrap();
    let mut interleaved = Vec::new();
    for k in 0..3000 {
        let u = (k as f64 * 1e-3).sin();
        a.set("signal", u);
        b.set("signal", u);
        interleaved.push(a.get("measured") - u);
        b.get("measured");
        a.step(H);
        b.step(H);
    }
    assert_eq!(interleaved, alone, "instance order");
}

#[test]
fn a_restored_or_deserialised_state_draws_the_same_samples() {
    let p = [
        ("noise_std_dev", 0.05),
        ("delay", 0.3e-3),
        ("bandwidth", 200.0),
        ("resolution", 1e-3),
    ];
    let mut a = sensor::<TorqueSensor>(&p, &[("seed", 3)]).unwrap();
    let u = |k: usize| (k as f64 * 0.01).sin();
    trace(&mut a, 500, u);
    let t_saved = a.time;
    let mut saved: *mut Simulation<TorqueSensor> = std::ptr::null_mut();
    a.inst.get_state(&mut saved).unwrap();
    let bytes = a.inst.serialize_state(saved).unwrap();
    let original = trace(&mut a, 1000, |k| u(k + 500));
    a.inst.set_state(saved).unwrap();
    a.time = t_saved;
    assert_eq!(trace(&mut a, 1000, |k| u(k + 500)), original, "rolled back");
    let mut b = sensor::<TorqueSensor>(&[], &[]).unwrap();
    let mut restored: *mut Simulation<TorqueSensor> = std::ptr::null_mut();
    b.inst.deserialize_state(&bytes, &mut restored).unwrap();
    b.inst.set_state(restored).unwrap();
    b.time = t_saved;
    assert_eq!(
        trace(&mut b, 1000, |k| u(k + 500)),
        original,
        "deserialised"
    );
    a.inst.free_state(&mut saved).unwrap();
    b.inst.free_state(&mut restored).unwrap();
}
