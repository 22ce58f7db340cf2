//! The C ABI of the runtime, called the way a C master calls it: NULL and
//! foreign pointers, calls out of order, and the FMI 2.0 Co-Simulation state
//! table (FMI 2.0.4 section 4.2.4), written out here independently of the
//! runtime's own table.

use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use actuator_fmus::fmi2::abi::{self, ERROR, OK};
use actuator_fmus::fmi_sys::fmi2::*;
use actuator_fmus::model_description::guid;
use actuator_fmus::models::HydraulicActuator as H;

static MESSAGES: Mutex<Vec<(String, u32, String)>> = Mutex::new(Vec::new());

// Our FMUs always log through the format "%s" with exactly one string
// argument, so a fixed-argument callee reads the same registers the
// variadic call fills on x86-64 and aarch64.
unsafe extern "C" fn logger(
    _env: *mut c_void,
    instance: *const c_char,
    status: u32,
    _category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    assert_eq!(text(format), "%s");
    MESSAGES
        .lock()
        .unwrap()
        .push((text(instance), status, text(message)));
}

fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: Some(unsafe {
            std::mem::transmute::<
                *const (),
                unsafe extern "C" fn(
                    *mut c_void,
                    *const c_char,
                    u32,
                    *const c_char,
                    *const c_char,
                    ...
                ),
            >(logger as *const ())
        }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    }
}

fn last_message(instance: &str) -> String {
    MESSAGES
        .lock()
        .unwrap()
        .iter()
        .rev()
        .find(|(i, _, _)| i == instance)
        .map(|(_, _, m)| m.clone())
        .unwrap_or_default()
}

fn instantiate_with(
    name: &str,
    kind: fmi2Type,
    g: &str,
    resources: Option<&str>,
    cb: Option<&fmi2CallbackFunctions>,
) -> fmi2Component {
    let name = CString::new(name).unwrap();
    let g = CString::new(g).unwrap();
    let res = resources.map(|r| CString::new(r).unwrap());
    unsafe {
        abi::instantiate::<H>(
            name.as_ptr(),
            kind,
            g.as_ptr(),
            res.as_ref().map_or(null(), |r| r.as_ptr()),
            cb.map_or(null(), |c| c as *const _),
            0,
            0,
        )
    }
}

fn instantiate(name: &str) -> fmi2Component {
    let cb = Box::leak(Box::new(callbacks()));
    let c = instantiate_with(
        name,
        fmi2Type_fmi2CoSimulation,
        &guid::<H>(),
        Some("file:///tmp/"),
        Some(cb),
    );
    assert!(!c.is_null());
    c
}

#[test]
fn instantiate_refuses_bad_arguments_with_a_message() {
    let cb = callbacks();
    let g = guid::<H>();
    assert!(instantiate_with(
        "nocb",
        fmi2Type_fmi2CoSimulation,
        &g,
        Some("file:///"),
        None
    )
    .is_null());
    let no_logger = fmi2CallbackFunctions { logger: None, ..cb };
    assert!(instantiate_with(
        "nolog",
        fmi2Type_fmi2CoSimulation,
        &g,
        Some("file:///"),
        Some(&no_logger)
    )
    .is_null());

    assert!(instantiate_with(
        "me",
        fmi2Type_fmi2ModelExchange,
        &g,
        Some("file:///"),
        Some(&cb)
    )
    .is_null());
    assert!(last_message("me").contains("ModelExchange"));
    assert!(instantiate_with(
        "guid",
        fmi2Type_fmi2CoSimulation,
        "{bad}",
        Some("file:///"),
        Some(&cb)
    )
    .is_null());
    assert!(last_message("guid").contains("GUID {bad}"));
    assert!(instantiate_with("nores", fmi2Type_fmi2CoSimulation, &g, None, Some(&cb)).is_null());
    assert!(last_message("nores").contains("fmuResourceLocation"));
    assert!(instantiate_with(
        "relres",
        fmi2Type_fmi2CoSimulation,
        &g,
        Some("resources"),
        Some(&cb)
    )
    .is_null());
    assert!(last_message("relres").contains("not a URI"));
}

#[test]
fn null_and_foreign_components_are_refused_without_crashing() {
    let mut junk = [0u64; 64];
    let foreign = junk.as_mut_ptr() as fmi2Component;
    for c in [null_mut(), foreign] {
        unsafe {
            assert_eq!(abi::enter_initialization_mode::<H>(c), ERROR);
            assert_eq!(abi::do_step::<H>(c, 0.0, 1e-3), ERROR);
            assert_eq!(abi::get_real::<H>(c, null(), 0, null_mut()), ERROR);
            assert_eq!(abi::reset::<H>(c), ERROR);
            abi::free_instance::<H>(c);
        }
    }
}

#[test]
fn null_arrays_and_buffers_are_errors_and_empty_calls_succeed() {
    let c = instantiate("arrays");
    unsafe {
        assert_eq!(abi::enter_initialization_mode::<H>(c), OK);
        assert_eq!(abi::exit_initialization_mode::<H>(c), OK);
        assert_eq!(abi::get_real::<H>(c, null(), 0, null_mut()), OK);
        assert_eq!(abi::get_real::<H>(c, null(), 2, null_mut()), ERROR);
        assert!(last_message("arrays").contains("vr is NULL but 2 elements"));
        let vr = [10u32];
        assert_eq!(abi::get_real::<H>(c, vr.as_ptr(), 1, null_mut()), ERROR);
        assert_eq!(abi::set_real::<H>(c, vr.as_ptr(), 1, null()), ERROR);
        // Wrong base type for a value reference.
        let mut i = [0i32];
        assert_eq!(
            abi::get_integer::<H>(c, vr.as_ptr(), 1, i.as_mut_ptr()),
            ERROR
        );
        assert!(last_message("arrays").contains("not a Integer variable"));
        assert_eq!(abi::get_fmu_state::<H>(c, null_mut()), ERROR);
        let mut size = 0usize;
        let mut state: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<H>(c, &mut state), OK);
        assert_eq!(abi::serialized_fmu_state_size::<H>(c, state, &mut size), OK);
        let mut small = vec![0 as fmi2Byte; size - 1];
        assert_eq!(
            abi::serialize_fmu_state::<H>(c, state, small.as_mut_ptr(), small.len()),
            ERROR
        );
        assert!(last_message("arrays").contains("too small"));
        // A state pointer this instance never handed out.
        let mut bogus = [0u8; 16];
        assert_eq!(
            abi::set_fmu_state::<H>(c, bogus.as_mut_ptr() as fmi2FMUstate),
            ERROR
        );
        assert_eq!(abi::free_fmu_state::<H>(c, &mut state), OK);
        assert!(state.is_null());
        assert_eq!(abi::free_fmu_state::<H>(c, null_mut()), OK);
        abi::free_instance::<H>(c);
    }
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum S {
    Instantiated,
    Init,
    StepComplete,
    Terminated,
    Error,
}

/// Put a fresh instance into state `s`.
fn in_state(name: &str, s: S) -> fmi2Component {
    let c = instantiate(name);
    unsafe {
        if s == S::Instantiated {
            return c;
        }
        assert_eq!(abi::enter_initialization_mode::<H>(c), OK);
        if s == S::Init {
            return c;
        }
        assert_eq!(abi::exit_initialization_mode::<H>(c), OK);
        match s {
            S::Terminated => assert_eq!(abi::terminate::<H>(c), OK),
            // A step so long the integrator gives up: a model failure.
            S::Error => assert_eq!(abi::do_step::<H>(c, 0.0, 1e7), ERROR),
            _ => {}
        }
    }
    c
}

#[test]
fn state_table_of_fmi2_cosimulation_is_enforced() {
    use S::*;
    type Call = unsafe fn(fmi2Component) -> fmi2Status;
    let input = [0u32]; // valve_command
    let output = [10u32]; // force
    let calls: Vec<(&str, Call, &[S])> = vec![
        (
            "fmi2SetupExperiment",
            |c| unsafe { abi::setup_experiment::<H>(c, 0, 0.0, 0.0, 0, 0.0) },
            &[Instantiated],
        ),
        (
            "fmi2EnterInitializationMode",
            |c| unsafe { abi::enter_initialization_mode::<H>(c) },
            &[Instantiated],
        ),
        (
            "fmi2ExitInitializationMode",
            |c| unsafe { abi::exit_initialization_mode::<H>(c) },
            &[Init],
        ),
        (
            "fmi2Terminate",
            |c| unsafe { abi::terminate::<H>(c) },
            &[StepComplete],
        ),
        (
            "fmi2Reset",
            |c| unsafe { abi::reset::<H>(c) },
            &[Instantiated, Init, StepComplete, Terminated, Error],
        ),
        (
            "fmi2SetDebugLogging",
            |c| unsafe { abi::set_debug_logging::<H>(c, 1, 0, null()) },
            &[Instantiated, Init, StepComplete, Terminated, Error],
        ),
        (
            "fmi2GetReal",
            |c| unsafe {
                let mut v = [0.0];
                abi::get_real::<H>(c, [10u32].as_ptr(), 1, v.as_mut_ptr())
            },
            &[Init, StepComplete, Terminated, Error],
        ),
        (
            "fmi2SetReal(input)",
            |c| unsafe { abi::set_real::<H>(c, [0u32].as_ptr(), 1, [0.1].as_ptr()) },
            &[Instantiated, Init, StepComplete],
        ),
        (
            "fmi2SetReal(fixed parameter)",
            |c| unsafe { abi::set_real::<H>(c, [112u32].as_ptr(), 1, [60.0].as_ptr()) },
            &[Instantiated, Init],
        ),
        (
            "fmi2DoStep",
            |c| unsafe { abi::do_step::<H>(c, 0.0, 1e-4) },
            &[StepComplete],
        ),
        (
            "fmi2GetFMUstate",
            |c| unsafe {
                let mut s: fmi2FMUstate = null_mut();
                abi::get_fmu_state::<H>(c, &mut s)
            },
            &[Instantiated, Init, StepComplete, Terminated, Error],
        ),
        (
            "fmi2CancelStep",
            |c| unsafe { abi::cancel_step::<H>(c) },
            &[],
        ),
        (
            "fmi2GetRealStatus",
            |c| unsafe {
                let mut t = 0.0;
                abi::get_real_status::<H>(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
            },
            &[StepComplete, Terminated],
        ),
    ];
    let _ = (input, output);
    let mut checked = 0;
    for (name, call, allowed) in &calls {
        for s in [Instantiated, Init, StepComplete, Terminated, Error] {
            let inst = format!("table-{name}-{s:?}");
            let c = in_state(&inst, s);
            let status = unsafe { call(c) };
            if allowed.contains(&s) {
                assert_eq!(status, OK, "{name} in {s:?}: {}", last_message(&inst));
            } else {
                assert_eq!(status, ERROR, "{name} must be refused in {s:?}");
                let msg = last_message(&inst);
                assert!(
                    msg.contains("not allowed")
                        || msg.contains("cannot set")
                        || msg.contains("only allowed"),
                    "{name} in {s:?}: {msg:?}"
                );
            }
            unsafe { abi::free_instance::<H>(c) };
            checked += 1;
        }
    }
    assert_eq!(checked, calls.len() * 5);
}

#[test]
fn unsupported_functions_say_so() {
    let c = in_state("unsupported", S::StepComplete);
    unsafe {
        let st = abi::unsupported::<H>(
            c,
            "fmi2GetDirectionalDerivative",
            "providesDirectionalDerivative=false",
        );
        assert_eq!(st, ERROR);
        assert!(last_message("unsupported").contains("not supported"));
        abi::free_instance::<H>(c);
    }
}

#[test]
fn error_state_recovers_by_restoring_an_fmu_state() {
    let c = in_state("recover", S::StepComplete);
    unsafe {
        let mut saved: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<H>(c, &mut saved), OK);
        assert_eq!(abi::do_step::<H>(c, 0.0, 1e7), ERROR);
        assert!(last_message("recover").contains("internal steps"));
        assert_eq!(
            abi::do_step::<H>(c, 0.0, 1e-3),
            ERROR,
            "Error state refuses doStep"
        );
        assert_eq!(abi::set_fmu_state::<H>(c, saved), OK);
        assert_eq!(abi::do_step::<H>(c, 0.0, 1e-3), OK);
        abi::free_instance::<H>(c);
    }
}

#[test]
fn damaged_or_foreign_serialised_states_are_refused() {
    let c = in_state("serial", S::StepComplete);
    unsafe {
        let mut state: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<H>(c, &mut state), OK);
        let mut size = 0usize;
        assert_eq!(abi::serialized_fmu_state_size::<H>(c, state, &mut size), OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(
            abi::serialize_fmu_state::<H>(c, state, bytes.as_mut_ptr(), size),
            OK
        );
        let try_load = |data: &[fmi2Byte]| {
            let mut out: fmi2FMUstate = null_mut();
            let st = abi::deserialize_fmu_state::<H>(c, data.as_ptr(), data.len(), &mut out);
            (st, out)
        };
        let (st, good) = try_load(&bytes);
        assert_eq!(st, OK);
        assert!(!good.is_null());
        for cut in [0, 1, 8, size / 2, size - 1] {
            let (st, out) = try_load(&bytes[..cut]);
            assert_eq!(st, ERROR, "truncated to {cut}");
            assert!(out.is_null());
        }
        let mut longer = bytes.clone();
        longer.extend_from_slice(&[0; 7]);
        assert_eq!(try_load(&longer).0, ERROR);
        let mut corrupt = bytes.clone();
        corrupt[size / 2] ^= 0x11;
        assert_eq!(try_load(&corrupt).0, ERROR);
        assert!(last_message("serial").contains("checksum"));
        // Same bytes, another model's GUID: patch the GUID inside the envelope.
        let mut foreign = bytes.clone();
        let g = guid::<H>();
        let at = foreign
            .windows(g.len())
            .position(|w| w.iter().map(|&b| b as u8).eq(g.bytes()))
            .unwrap();
        foreign[at + 1] = if foreign[at + 1] as u8 == b'0' {
            b'1'
        } else {
            b'0'
        } as fmi2Byte;
        assert_eq!(try_load(&foreign).0, ERROR);
        assert!(last_message("serial").contains("another model"));
        assert_eq!(
            abi::deserialize_fmu_state::<H>(c, null(), 10, &mut state),
            ERROR
        );
        abi::free_instance::<H>(c);
    }
}
