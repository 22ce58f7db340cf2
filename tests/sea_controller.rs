//! SeaImpedanceController as an FMU model: gains it exposes, its errors,
//! and sampling-independence of its filters and delays.

mod common;

use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, Instance};
use actuator_fmus::models::SeaImpedanceController;
use common::Sim;

type Ctrl = Sim<SeaImpedanceController>;

#[test]
fn exposes_table1_gains_and_phase_margin_at_14_hz() {
    let mut c = Ctrl::new(&[]);
    // Seed 002 Table I, f_n = 14 Hz.
    for (name, printed) in [
        ("stiffness_gain_used", 83.0),
        ("damping_gain_used", 0.76),
        ("torque_gain_used", 1.80),
        ("torque_derivative_gain_used", 0.067),
    ] {
        let v = c.get(name);
        assert!(
            (v - printed).abs() <= 0.01 * printed,
            "{name} = {v}, paper {printed}"
        );
    }
    assert!((c.get("phase_margin").to_degrees() - 47.0).abs() < 0.5);
}

#[test]
fn gain_scale_and_manual_mode() {
    let mut nominal = Ctrl::new(&[]);
    let mut scaled = Ctrl::new(&[("gain_scale", 2.0)]);
    // S(18): torque gains x GS, impedance gains / GS, products unchanged.
    let kq = nominal.get("stiffness_gain_used");
    let kt = nominal.get("torque_gain_used");
    assert!((scaled.get("torque_gain_used") - 2.0 * kt).abs() < 1e-12);
    assert!(
        (scaled.get("stiffness_gain_used") * scaled.get("torque_gain_used") - kq * kt).abs() < 1e-9
    );

    // Manual mode: the declared manual gains are used as given.
    let mut inst = Instance::<SeaImpedanceController>::in_process("manual");
    inst.enter_initialization_mode().unwrap();
    let mode = common::vr::<SeaImpedanceController>("gain_mode");
    // An enumeration value outside its items is refused and changes nothing.
    let err = inst
        .set(BaseType::Integer, &[mode], |_| Value::Integer(7))
        .unwrap_err();
    assert!(err.message.contains("GainMode"), "{}", err.message);
    inst.set(BaseType::Integer, &[mode], |_| Value::Integer(2))
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut k = f64::NAN;
    let used = common::vr::<SeaImpedanceController>("stiffness_gain_used");
    inst.get(BaseType::Real, &[used], |_, v| {
        if let Value::Real(x) = v {
            k = x
        }
    })
    .unwrap();
    assert_eq!(k, 83.0, "manual mode uses the manual stiffness gain");
}

#[test]
fn natural_frequency_without_positive_gains_is_an_error_naming_it() {
    let err = Ctrl::try_new(&[("natural_frequency", 5.0)])
        .err()
        .expect("5 Hz must fail");
    assert!(
        err.contains("natural_frequency") && err.contains('5'),
        "{err}"
    );
    // A rule between f_n and the model, so checked at initialisation.
    assert!(err.contains("fmi2ExitInitializationMode"), "{err}");
    // Out of the declared ranges: refused when set, naming the parameter.
    for (name, value) in [
        ("natural_frequency", 0.0),
        ("gain_scale", 0.0),
        ("torque_feedback_delay", 2.0),
        ("velocity_filter_frequency", 0.0),
        ("torque_derivative_filter_frequency", 0.0),
        ("motor_inertia", 0.0),
        ("current_gain", -1.0),
        ("joint_damping", -1e-3),
        ("stiffness_gain", -1.0),
    ] {
        let err = Ctrl::try_new(&[(name, value)])
            .err()
            .unwrap_or_else(|| panic!("{name} = {value} accepted"));
        assert!(
            err.contains("fmi2SetReal") && err.contains(name),
            "{name} = {value}: {err}"
        );
    }
}

/// The controller's current for smooth measurements sampled every `h`.
fn current_trace(h: f64) -> Vec<(f64, f64)> {
    let mut c = Ctrl::new(&[
        ("damping_feedback_delay", 0.73e-3),
        ("stiffness_feedback_delay", 1.9e-3),
    ]);
    let mut out = Vec::new();
    let n = (0.2 / h).round() as usize;
    for k in 0..n {
        let t = k as f64 * h;
        c.set("joint_angle_reference", 0.1);
        c.set(
            "joint_angle_measured",
            0.1 * (1.0 - (-30.0 * t).exp()) + 0.01 * (40.0 * t).sin(),
        );
        c.set("spring_torque_measured", 2.0 * (25.0 * t).sin());
        c.step(h);
        out.push((t, c.get("motor_current")));
    }
    out
}

#[test]
fn filters_and_delays_do_not_depend_on_the_sampling_step() {
    // Same continuous measurements sampled at 0.05, 0.1 and 0.2 ms: the
    // commands agree at common instants to the interpolation error, O(h^2).
    let fine = current_trace(5e-5);
    for (h, tol) in [(1e-4, 2e-3), (2e-4, 8e-3)] {
        let coarse = current_trace(h);
        let ratio = (h / 5e-5).round() as usize;
        let mut worst: f64 = 0.0;
        // Skip the first 5 ms: the filters start at rest from different first samples.
        for (i, &(t, i_m)) in coarse.iter().enumerate().skip((5e-3 / h) as usize) {
            let (tf, i_fine) = fine[i * ratio];
            assert!((t - tf).abs() < 1e-12);
            worst = worst.max((i_m - i_fine).abs());
        }
        let scale = fine.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
        println!("h = {h}: max difference {worst:.2e} A of {scale:.2} A");
        assert!(worst < tol * scale, "h = {h}: {worst}");
    }
}
