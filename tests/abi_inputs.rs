//! Non-finite and extreme inputs through the C ABI, for every FMU, to show
//! that bad values are refused cleanly (the sibling of tests/abi.rs):
//! non-finite Real parameters and inputs, every declared min/max enforced on
//! set with the parameter and value named, fmi2SetString with NULL /
//! non-UTF-8 / valid strings and bogus value references, enormous step sizes
//! and a wrong currentCommunicationPoint. After each refusal the instance is
//! still usable: it continues exactly as an undisturbed instance does.

mod c_master;

use std::ffi::CString;
use std::ptr::{null, null_mut};

use actuator_fmus::each_fmu;
use actuator_fmus::fmi2::abi::{self, ERROR, FATAL, OK};
use actuator_fmus::fmi2::{Causality, FmuModel, Kind};
use actuator_fmus::fmi_sys::fmi2::*;
use c_master::{last_message, leaked_callbacks};

fn instantiate<M: FmuModel>(name: &str) -> fmi2Component {
    let n = CString::new(name).unwrap();
    let g = CString::new(M::GUID.to_string()).unwrap();
    let r = CString::new("file:///tmp/").unwrap();
    let c = unsafe {
        abi::instantiate::<M>(
            n.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            g.as_ptr(),
            r.as_ptr(),
            leaked_callbacks(),
            0,
            0,
        )
    };
    assert!(!c.is_null());
    c
}

fn initialised<M: FmuModel>(name: &str) -> fmi2Component {
    let c = instantiate::<M>(name);
    unsafe {
        assert_eq!(abi::enter_initialization_mode::<M>(c), OK);
        assert_eq!(abi::exit_initialization_mode::<M>(c), OK);
    }
    c
}

fn get_real<M: FmuModel>(c: fmi2Component, vr: u32) -> f64 {
    let mut x = [f64::NAN];
    assert_eq!(unsafe { abi::get_real::<M>(c, &vr, 1, x.as_mut_ptr()) }, OK);
    x[0]
}

fn output_vrs<M: FmuModel>() -> Vec<u32> {
    M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output && matches!(v.kind, Kind::Real { .. }))
        .map(|v| v.value_reference)
        .collect()
}

fn outputs<M: FmuModel>(c: fmi2Component) -> Vec<f64> {
    let vrs = output_vrs::<M>();
    let mut x = vec![f64::NAN; vrs.len()];
    assert_eq!(
        unsafe { abi::get_real::<M>(c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr()) },
        OK
    );
    x
}

/// Settable Reals: (name, value reference, causality, start, min, max).
type RealVar = (&'static str, u32, Causality, f64, Option<f64>, Option<f64>);

fn settable_reals<M: FmuModel>() -> Vec<RealVar> {
    M::variables()
        .iter()
        .filter_map(|v| match v.kind {
            Kind::Real {
                set: Some(_),
                start,
                min,
                max,
                ..
            } if matches!(v.causality, Causality::Parameter | Causality::Input) => Some((
                v.name,
                v.value_reference,
                v.causality,
                start.unwrap_or(0.0),
                min,
                max,
            )),
            _ => None,
        })
        .collect()
}

/// Just outside a bound, by a relative 1e-9 (at least 1e-12 absolute).
fn beyond(bound: f64, up: bool) -> f64 {
    let d = (bound.abs() * 1e-9).max(1e-12);
    if up {
        bound + d
    } else {
        bound - d
    }
}

fn nonfinite_reals_are_refused_and_change_nothing<M: FmuModel>() {
    let name = format!("nonfinite-{}", M::NAME);
    let mut cases = 0;
    for (var, vr, causality, start, _, _) in settable_reals::<M>() {
        // In Instantiated (parameters and inputs) and, for inputs, after
        // initialisation too.
        let c = instantiate::<M>(&name);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(unsafe { abi::set_real::<M>(c, &vr, 1, &bad) }, ERROR);
            let msg = last_message(&name);
            assert!(
                msg.contains(var) && msg.contains("not a finite number"),
                "{}: {var} = {bad}: {msg:?}",
                M::NAME
            );
            cases += 1;
        }
        unsafe {
            assert_eq!(abi::enter_initialization_mode::<M>(c), OK);
            assert_eq!(get_real::<M>(c, vr), start, "{}: {var} changed", M::NAME);
            assert_eq!(abi::exit_initialization_mode::<M>(c), OK);
            if causality == Causality::Input {
                assert_eq!(abi::set_real::<M>(c, &vr, 1, &f64::NAN), ERROR);
                assert_eq!(get_real::<M>(c, vr), start);
                cases += 1;
            }
            assert_eq!(abi::do_step::<M>(c, 0.0, 1e-4), OK);
            assert!(outputs::<M>(c).iter().all(|x| x.is_finite()));
            abi::free_instance::<M>(c);
        }
    }
    println!("{}: {cases} non-finite values refused", M::NAME);
}

fn declared_ranges_are_enforced_on_set<M: FmuModel>() {
    let name = format!("range-{}", M::NAME);
    let mut cases = 0;
    let c = instantiate::<M>(&name);
    for (var, vr, _, _, min, max) in settable_reals::<M>() {
        for (bound, up) in [(min, false), (max, true)] {
            let Some(bound) = bound else { continue };
            let bad = beyond(bound, up);
            assert_eq!(
                unsafe { abi::set_real::<M>(c, &vr, 1, &bad) },
                ERROR,
                "{}: {var} = {bad} accepted",
                M::NAME
            );
            let msg = last_message(&name);
            assert!(
                msg.contains(var)
                    && msg.contains(&bad.to_string())
                    && msg.contains("outside the physical range"),
                "{}: {var} = {bad}: {msg:?}",
                M::NAME
            );
            // The bound itself is inside the range.
            assert_eq!(
                unsafe { abi::set_real::<M>(c, &vr, 1, &bound) },
                OK,
                "{}: {var} = {bound} (the bound) refused: {}",
                M::NAME,
                last_message(&name)
            );
            cases += 2;
        }
    }
    unsafe { abi::free_instance::<M>(c) };
    // Integers and enumerations with declared ranges.
    let c = instantiate::<M>(&name);
    for v in M::variables() {
        let Kind::Integer {
            set: Some(_),
            min,
            max,
            enumeration,
            ..
        } = v.kind
        else {
            continue;
        };
        let (lo, hi) = match enumeration {
            Some(e) => (
                e.items.iter().map(|i| i.1).min(),
                e.items.iter().map(|i| i.1).max(),
            ),
            None => (min, max),
        };
        for bad in [lo.map(|x| x - 1), hi.map(|x| x + 1)].into_iter().flatten() {
            let vr = v.value_reference;
            assert_eq!(unsafe { abi::set_integer::<M>(c, &vr, 1, &bad) }, ERROR);
            let msg = last_message(&name);
            assert!(
                msg.contains(v.name) && msg.contains(&bad.to_string()),
                "{msg:?}"
            );
            cases += 1;
        }
    }
    unsafe { abi::free_instance::<M>(c) };
    println!("{}: {cases} range cases", M::NAME);
}

fn strings_and_bogus_references_are_refused<M: FmuModel>() {
    let name = format!("strings-{}", M::NAME);
    let c = initialised::<M>(&name);
    let bogus: u32 = 987_654;
    let valid = CString::new("text").unwrap();
    let not_utf8: &[u8] = b"\xff\xfe\xc3\x28\0";
    unsafe {
        // NULL string, non-UTF-8 string, NULL array: refused before the vr.
        let null_string: [fmi2String; 1] = [null()];
        assert_eq!(
            abi::set_string::<M>(c, &bogus, 1, null_string.as_ptr()),
            ERROR
        );
        assert!(last_message(&name).contains("NULL or not UTF-8"));
        let bad = [not_utf8.as_ptr() as fmi2String];
        assert_eq!(abi::set_string::<M>(c, &bogus, 1, bad.as_ptr()), ERROR);
        assert!(last_message(&name).contains("NULL or not UTF-8"));
        assert_eq!(abi::set_string::<M>(c, &bogus, 1, null()), ERROR);
        assert!(last_message(&name).contains("NULL but 1 elements"));
        // A valid string for a reference the FMU does not have.
        let ok = [valid.as_ptr()];
        assert_eq!(abi::set_string::<M>(c, &bogus, 1, ok.as_ptr()), ERROR);
        assert!(
            last_message(&name).contains(&bogus.to_string()),
            "{}",
            last_message(&name)
        );
        // Nothing to set is fine.
        assert_eq!(abi::set_string::<M>(c, null(), 0, null()), OK);
        let mut out: [fmi2String; 1] = [null()];
        assert_eq!(abi::get_string::<M>(c, &bogus, 1, out.as_mut_ptr()), ERROR);
        assert!(out[0].is_null());
        // Unknown references for the other types too.
        let mut x = [0.0];
        assert_eq!(abi::get_real::<M>(c, &bogus, 1, x.as_mut_ptr()), ERROR);
        assert_eq!(abi::set_real::<M>(c, &bogus, 1, &1.0), ERROR);
        assert_eq!(abi::set_boolean::<M>(c, &bogus, 1, &1), ERROR);
        assert_eq!(abi::set_integer::<M>(c, &u32::MAX, 1, &1), ERROR);
        // Still usable.
        assert_eq!(abi::do_step::<M>(c, 0.0, 1e-4), OK);
        abi::free_instance::<M>(c);
    }
}

/// A reference trajectory: `n` steps of 1e-4 from a fresh instance.
fn undisturbed<M: FmuModel>(n: usize) -> Vec<f64> {
    let c = initialised::<M>("reference");
    for k in 0..n {
        assert_eq!(unsafe { abi::do_step::<M>(c, k as f64 * 1e-4, 1e-4) }, OK);
    }
    let y = outputs::<M>(c);
    unsafe { abi::free_instance::<M>(c) };
    y
}

fn extreme_steps_are_refused_or_survived<M: FmuModel>() {
    let name = format!("steps-{}", M::NAME);
    let expected = undisturbed::<M>(3);
    let mut refused = 0;
    for (current, step, why) in [
        (0.0, 1e300, "enormous"),
        (0.0, f64::MAX, "enormous"),
        (0.0, f64::INFINITY, "must be positive and finite"),
        (0.0, f64::NAN, "must be positive and finite"),
        (0.0, -1e-4, "must be positive and finite"),
        (0.0, 0.0, "must be positive and finite"),
        (0.0, -1e300, "must be positive and finite"),
        (1.0, 1e-4, "does not match the FMU time"),
        (-1e-4, 1e-4, "does not match the FMU time"),
        (1e300, 1e-4, "does not match the FMU time"),
        (f64::NAN, 1e-4, "does not match the FMU time"),
    ] {
        let c = initialised::<M>(&name);
        unsafe {
            let mut saved: fmi2FMUstate = null_mut();
            assert_eq!(abi::get_fmu_state::<M>(c, &mut saved), OK);
            let status = abi::do_step::<M>(c, current, step);
            assert_ne!(status, FATAL, "{} doStep({current}, {step})", M::NAME);
            if why == "enormous" {
                // Either refused (an error-controlled integrator gives up,
                // or an output would not be finite, and the instance is in
                // Error), or done with finite outputs.
                if status == OK {
                    let y = outputs::<M>(c);
                    assert!(
                        y.iter().all(|x| x.is_finite()),
                        "{} doStep(0, {step}) gave {y:?}",
                        M::NAME
                    );
                } else {
                    assert_eq!(status, ERROR);
                    let msg = last_message(&name);
                    assert!(
                        msg.starts_with("fmi2DoStep at t = 0"),
                        "{} doStep(0, {step}): {msg}",
                        M::NAME
                    );
                    let mut x = [0.0];
                    let vr = [output_vrs::<M>()[0]];
                    assert_eq!(abi::do_step::<M>(c, 0.0, 1e-4), ERROR, "Error state");
                    assert_eq!(abi::get_real::<M>(c, vr.as_ptr(), 1, x.as_mut_ptr()), OK);
                    refused += 1;
                }
                // The standard's way back: restore a state saved before.
                assert_eq!(abi::set_fmu_state::<M>(c, saved), OK);
            } else {
                assert_eq!(status, ERROR, "{} doStep({current}, {step})", M::NAME);
                let msg = last_message(&name);
                assert!(
                    msg.contains(why),
                    "{} doStep({current}, {step}): {msg}",
                    M::NAME
                );
                // Refused arguments change nothing: it continues directly.
            }
            for k in 0..3 {
                let t = k as f64 * 1e-4;
                assert_eq!(
                    abi::do_step::<M>(c, t, 1e-4),
                    OK,
                    "{} after doStep({current}, {step}): {}",
                    M::NAME,
                    last_message(&name)
                );
            }
            assert_eq!(
                outputs::<M>(c),
                expected,
                "{} after doStep({current}, {step})",
                M::NAME
            );
            assert_eq!(abi::free_fmu_state::<M>(c, &mut saved), OK);
            abi::free_instance::<M>(c);
        }
    }
    println!("{}: {refused} of 2 enormous steps refused", M::NAME);
}

#[test]
fn nonfinite_real_parameters_and_inputs_are_refused_for_every_fmu() {
    each_fmu!(nonfinite_reals_are_refused_and_change_nothing);
}

#[test]
fn every_declared_min_max_is_enforced_on_set_for_every_fmu() {
    each_fmu!(declared_ranges_are_enforced_on_set);
}

#[test]
fn bad_strings_and_bogus_value_references_are_refused_for_every_fmu() {
    each_fmu!(strings_and_bogus_references_are_refused);
}

#[test]
fn enormous_steps_and_wrong_communication_points_leave_a_usable_instance_for_every_fmu() {
    each_fmu!(extreme_steps_are_refused_or_survived);
}
