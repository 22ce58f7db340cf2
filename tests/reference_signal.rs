//! ReferenceSignal through the runtime: each shape against its closed form,
//! the impulse area, the chirp's instantaneous frequency (measured from the
//! samples' zero crossings), and independence of the step size.

mod common;

use std::f64::consts::PI;

use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, Instance};
use actuator_fmus::models::ReferenceSignal;
use actuator_fmus::signals::Shape;
use common::{vr, Sim};

type M = ReferenceSignal;

/// An initialised instance with `shape`, Real parameters, and startTime `t0`.
fn try_signal(shape: Shape, params: &[(&str, f64)], t0: f64) -> Result<Sim<M>, String> {
    let mut inst = Instance::<M>::in_process("reference");
    inst.setup_experiment(None, t0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set(BaseType::Integer, &[vr::<M>("shape")], |_| {
        Value::Integer(shape.code())
    })
    .map_err(|e| e.message)?;
    for (name, value) in params {
        inst.set(BaseType::Real, &[vr::<M>(name)], |_| Value::Real(*value))
            .map_err(|e| e.message)?;
    }
    inst.exit_initialization_mode().map_err(|e| e.message)?;
    Ok(Sim { inst, time: t0 })
}

fn signal(shape: Shape, params: &[(&str, f64)]) -> Sim<M> {
    try_signal(shape, params, 0.0).expect("initialisation")
}

/// (t, signal) at every communication point from 0 to `t_end`, step `h`.
fn samples(shape: Shape, params: &[(&str, f64)], t_end: f64, h: f64) -> Vec<(f64, f64)> {
    let mut s = signal(shape, params);
    let mut out = vec![(0.0, s.get("signal"))];
    s.run_until(t_end, h, |s| {
        let y = s.get("signal");
        out.push((s.time, y));
    });
    out
}

const H: f64 = 1e-4;

#[test]
fn step_jumps_at_start_time_even_with_accumulated_time() {
    let p = [("amplitude", 0.1), ("offset", 0.02), ("start_time", 0.05)];
    let y = samples(Shape::Step, &p, 0.1, H);
    // The runtime's time after 500 steps of 1e-4 is not exactly 0.05.
    assert!(y[500].0 != 0.05, "test needs an inexact time");
    for (k, &(_, v)) in y.iter().enumerate() {
        let want = if k >= 500 { 0.02 + 0.1 } else { 0.02 };
        assert_eq!(v, want, "sample {k}");
    }
}

#[test]
fn ramp_rises_by_amplitude_over_duration_then_holds() {
    let p = [
        ("amplitude", 2.0),
        ("offset", -1.0),
        ("start_time", 0.1),
        ("duration", 0.2),
    ];
    for (t, v) in samples(Shape::Ramp, &p, 0.5, H) {
        let want = -1.0 + 2.0 * ((t - 0.1) / 0.2).clamp(0.0, 1.0);
        assert!((v - want).abs() < 1e-12, "t = {t}: {v} vs {want}");
    }
}

#[test]
fn sine_starts_at_zero_phase_at_start_time() {
    let p = [
        ("amplitude", 0.5),
        ("offset", 0.1),
        ("start_time", 0.05),
        ("frequency", 7.0),
    ];
    for (t, v) in samples(Shape::Sine, &p, 0.5, H) {
        let want = if t < 0.05 {
            0.1
        } else {
            0.1 + 0.5 * (2.0 * PI * 7.0 * (t - 0.05)).sin()
        };
        // Time rounding (1e-16 per step) times the slope 2 pi f A.
        assert!((v - want).abs() < 1e-9, "t = {t}: {v} vs {want}");
    }
}

#[test]
fn chirp_matches_its_closed_form_and_holds_the_end_frequency() {
    let (f0, f1, d, t0) = (2.0, 20.0, 0.5, 0.1);
    let p = [
        ("start_time", t0),
        ("frequency", f0),
        ("frequency_end", f1),
        ("duration", d),
    ];
    let mut s = signal(Shape::Chirp, &p);
    s.run_until(1.0, H, |s| {
        let tau = s.time - t0;
        let cycles = match tau {
            x if x <= 0.0 => 0.0,
            x if x <= d => f0 * x + (f1 - f0) * x * x / (2.0 * d),
            x => (f0 + f1) * d / 2.0 + f1 * (x - d),
        };
        let want = (2.0 * PI * cycles).sin();
        assert!((s.get("signal") - want).abs() < 1e-9, "t = {}", s.time);
        let f_want = match tau {
            x if x < 0.0 => 0.0,
            x => f0 + (f1 - f0) * (x / d).min(1.0),
        };
        assert!((s.get("instantaneous_frequency") - f_want).abs() < 1e-9);
    });
}

#[test]
fn chirp_frequency_measured_from_zero_crossings_sweeps_linearly() {
    // Independent of the formula: upward zero crossings, located by linear
    // interpolation between samples, are one period apart; for a linear
    // sweep the mean frequency over a period is the frequency at its middle.
    let (f0, f1, d, t0) = (5.0, 50.0, 1.0, 0.0);
    let p = [
        ("start_time", t0),
        ("frequency", f0),
        ("frequency_end", f1),
        ("duration", d),
    ];
    let y = samples(Shape::Chirp, &p, d, 1e-5);
    let crossings: Vec<f64> = y
        .windows(2)
        .filter(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * (-w[0].1) / (w[1].1 - w[0].1))
        .collect();
    assert!(crossings.len() > 20, "{} crossings", crossings.len());
    for c in crossings.windows(2) {
        let measured = 1.0 / (c[1] - c[0]);
        let mid = 0.5 * (c[0] + c[1]) - t0;
        let expected = f0 + (f1 - f0) * mid / d;
        assert!(
            (measured - expected).abs() < 1e-3 * expected,
            "at {mid:.4} s: {measured} Hz vs {expected} Hz"
        );
    }
}

/// Area of the held signal above the offset: sum of h y(t_k).
fn held_area(y: &[(f64, f64)], h: f64, offset: f64) -> f64 {
    y.iter().map(|&(_, v)| h * (v - offset)).sum()
}

#[test]
fn impulse_area_is_exact_when_the_width_is_whole_steps() {
    for (h, width) in [(1e-4, 1e-3), (1e-3, 1e-3), (5e-4, 2e-3), (1e-4, 1e-4)] {
        let p = [
            ("amplitude", 0.3),
            ("offset", 0.5),
            ("start_time", 0.05),
            ("pulse_width", width),
        ];
        let y = samples(Shape::Impulse, &p, 0.2, h);
        let high = y.iter().filter(|&&(_, v)| v > 0.5).count();
        assert_eq!(high, (width / h).round() as usize, "h = {h}, w = {width}");
        let area = held_area(&y, h, 0.5);
        assert!(
            (area - 0.3).abs() < 1e-12,
            "h = {h}, w = {width}: area {area}"
        );
    }
}

#[test]
fn impulse_area_error_is_below_one_sample_otherwise() {
    let (h, width) = (1e-3, 2.5e-3);
    let p = [
        ("amplitude", 1.0),
        ("start_time", 0.05),
        ("pulse_width", width),
    ];
    let area = held_area(&samples(Shape::Impulse, &p, 0.2, h), h, 0.0);
    assert!((area - 1.0).abs() <= h / width + 1e-12, "area {area}");
}

#[test]
fn values_at_shared_times_do_not_depend_on_the_step_size() {
    let p = [
        ("amplitude", 0.7),
        ("offset", 0.1),
        ("start_time", 0.05),
        ("frequency", 3.0),
        ("frequency_end", 30.0),
        ("duration", 0.3),
        ("pulse_width", 2e-3),
    ];
    for shape in Shape::ALL {
        let coarse = samples(shape, &p, 0.5, 1e-3);
        let fine = samples(shape, &p, 0.5, 1e-4);
        for (k, &(t, v)) in coarse.iter().enumerate() {
            let (tf, vf) = fine[10 * k];
            assert!((t - tf).abs() < 1e-12);
            assert!(
                (v - vf).abs() < 1e-9,
                "{shape:?} at t = {t}: {v} (1 ms) vs {vf} (0.1 ms)"
            );
        }
    }
}

#[test]
fn every_shape_is_the_offset_before_start_time() {
    let p = [("offset", 0.25), ("start_time", 0.3)];
    for shape in Shape::ALL {
        for (t, v) in samples(shape, &p, 0.29, 1e-3) {
            assert_eq!(v, 0.25, "{shape:?} at {t}");
        }
    }
}

#[test]
fn initial_output_is_the_value_at_the_experiment_start_time() {
    let p = [("amplitude", 2.0), ("start_time", 0.1), ("duration", 1.0)];
    let mut s = try_signal(Shape::Ramp, &p, 0.6).unwrap();
    assert!((s.get("signal") - 1.0).abs() < 1e-12);
    s.step(0.1);
    assert!((s.get("signal") - 1.2).abs() < 1e-12);
}

#[test]
fn bad_parameters_are_refused_with_their_name() {
    for (name, value) in [("duration", 0.0), ("pulse_width", 0.0)] {
        let Err(err) = try_signal(Shape::Ramp, &[(name, value)], 0.0) else {
            panic!("{name} = {value} accepted");
        };
        assert!(err.contains(name), "{err}");
    }
    let mut inst = Instance::<M>::in_process("reference");
    inst.enter_initialization_mode().unwrap();
    let err = inst
        .set(BaseType::Integer, &[vr::<M>("shape")], |_| {
            Value::Integer(9)
        })
        .unwrap_err();
    assert!(err.message.contains("SignalShape"), "{}", err.message);
}
