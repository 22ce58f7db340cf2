//! A minimal C master for tests that call the exported fmi2 functions
//! directly: a logger that records every message. Tests run their checks
//! for every FMU with the registry's `actuator_fmus::each_fmu!`.
#![allow(dead_code)]

use std::ffi::{c_char, c_void, CStr};
use std::ptr::null_mut;
use std::sync::Mutex;

use actuator_fmus::fmi_sys::fmi2::fmi2CallbackFunctions;

/// (instance name, status, message) of every logged message.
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

pub fn callbacks() -> fmi2CallbackFunctions {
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

/// Callbacks that outlive every instance using them.
pub fn leaked_callbacks() -> &'static fmi2CallbackFunctions {
    Box::leak(Box::new(callbacks()))
}

/// The last message logged by `instance`, or "".
pub fn last_message(instance: &str) -> String {
    MESSAGES
        .lock()
        .unwrap()
        .iter()
        .rev()
        .find(|(i, _, _)| i == instance)
        .map(|(_, _, m)| m.clone())
        .unwrap_or_default()
}
