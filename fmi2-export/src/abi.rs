//! The C side of the runtime: pointer and array checks, panic containment,
//! and status conversion. `export_fmu!` binds these generic functions to the
//! exported fmi2 symbols of one model's shared library.
//!
//! # Safety
//! Every `unsafe fn` here has the contract of the fmi2 function it
//! implements: pointer arguments are NULL or valid for the announced
//! number of elements, and a component is used by one thread at a time.
//! NULL pointers, unknown components and unknown FMU states are detected
//! and refused; dangling pointers cannot be.
#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_sys::fmi2::*;

use super::instance::{CallResult, Instance, Severity, Simulation, Value};
use super::logger::{Level, Logger};
pub use super::states::Function;
use super::{BaseType, FmuModel, Phase};

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Resolve a component pointer to one of our live instances.
unsafe fn instance<'a, M: FmuModel>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    if c.is_null() || (c as usize) % std::mem::align_of::<Instance<M>>() != 0 {
        return None;
    }
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    (inst.magic() == Instance::<M>::MAGIC).then_some(inst)
}

/// Run one FMI call on an instance: reject bad components, log failures,
/// and turn a panic into fmi2Fatal instead of unwinding into C.
pub unsafe fn call<M: FmuModel>(
    c: fmi2Component,
    function: Function,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> fmi2Status {
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        // No instance, so no logger: the status is all a master gets.
        return ERROR;
    };
    if inst.phase() == Phase::Fatal {
        inst.log(
            Level::Fatal,
            &format!(
                "{function}: the instance is in state Fatal; only fmi2FreeInstance is possible"
            ),
        );
        return FATAL;
    }
    inst.trace(|| format!("{function} called"));
    if let Some(why) = inst.refusal(function) {
        inst.log(Level::Error, &why);
        return ERROR;
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(Ok(())) => OK,
        Ok(Err(e)) => {
            let (level, status) = match e.severity {
                Severity::Discard => (Level::Warning, DISCARD),
                Severity::Error => (Level::Error, ERROR),
                Severity::Fatal => (Level::Fatal, FATAL),
            };
            inst.log(level, &e.message);
            if status == FATAL {
                inst.set_fatal();
            }
            status
        }
        Err(payload) => {
            inst.set_fatal();
            inst.log(
                Level::Fatal,
                &format!(
                    "{function}: internal error ({}); the instance is unusable, please report this",
                    panic_text(&*payload)
                ),
            );
            FATAL
        }
    }
}

/// A checked view of a C array argument.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str, function: &str) -> CallResult<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(super::CallError::error(format!(
            "{function}: {what} is NULL but {n} elements were announced"
        )))
    } else {
        Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

unsafe fn slice_mut<'a, T>(
    ptr: *mut T,
    n: usize,
    what: &str,
    function: &str,
) -> CallResult<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(super::CallError::error(format!(
            "{function}: {what} is NULL but {n} elements were announced"
        )))
    } else {
        Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

fn null_arg(function: &str, what: &str) -> super::CallError {
    super::CallError::error(format!("{function}: {what} is NULL"))
}

unsafe fn c_str<'a>(ptr: *const c_char) -> Option<Result<&'a str, std::str::Utf8Error>> {
    (!ptr.is_null()).then(|| unsafe { CStr::from_ptr(ptr) }.to_str())
}

pub fn get_types_platform() -> *const c_char {
    fmi2TypesPlatform.as_ptr() as *const c_char
}

pub fn get_version() -> *const c_char {
    fmi2Version.as_ptr() as *const c_char
}

pub unsafe fn instantiate<M: FmuModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        let functions = unsafe { *functions };
        if functions.logger.is_none() {
            // The standard requires a logger; without one no error could be reported.
            return std::ptr::null_mut();
        }
        let name = match unsafe { c_str(instance_name) } {
            Some(Ok(s)) if !s.is_empty() => s,
            _ => {
                Logger::new(functions.logger, functions.componentEnvironment, "", true).log(
                    Level::Error,
                    "fmi2Instantiate: instanceName is NULL, empty or not UTF-8",
                );
                return std::ptr::null_mut();
            }
        };
        let logger = || {
            Logger::new(
                functions.logger,
                functions.componentEnvironment,
                name,
                logging_on != 0,
            )
        };
        let fail = |message: String| {
            logger().log(Level::Error, &message);
            std::ptr::null_mut()
        };
        if fmu_type != fmi2Type_fmi2CoSimulation {
            return fail(format!(
                "fmi2Instantiate: {} is a Co-Simulation FMU; fmuType {fmu_type} (ModelExchange) is not supported",
                M::NAME
            ));
        }
        let guid = match unsafe { c_str(guid) } {
            Some(Ok(s)) => s,
            _ => return fail("fmi2Instantiate: fmuGUID is NULL or not UTF-8".into()),
        };
        // No model reads resources, so any fmuResourceLocation will do,
        // NULL and "" too (the standard's own example master passes "").
        let _ = resource_location;
        match Instance::<M>::new(logger(), guid) {
            Ok(inst) => Box::into_raw(inst) as fmi2Component,
            Err(message) => fail(message),
        }
    });
    result.unwrap_or(std::ptr::null_mut())
}

pub unsafe fn free_instance<M: FmuModel>(c: fmi2Component) {
    if let Some(inst) = unsafe { instance::<M>(c) } {
        inst.retire();
        let boxed = unsafe { Box::from_raw(inst as *mut Instance<M>) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
    }
}

pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: Function = Function::SetDebugLogging;
    unsafe {
        call::<M>(c, F, |inst| {
            let ptrs = slice(categories, n, "categories", F.name())?;
            let mut names = Vec::with_capacity(n);
            for &p in ptrs {
                match c_str(p) {
                    Some(Ok(s)) => names.push(s),
                    _ => {
                        return Err(super::CallError::error(format!(
                            "{F}: a category is NULL or not UTF-8"
                        )))
                    }
                }
            }
            inst.set_debug_logging(logging_on != 0, &names)
        })
    }
}

pub unsafe fn setup_experiment<M: FmuModel>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    unsafe {
        call::<M>(c, Function::SetupExperiment, |inst| {
            inst.setup_experiment(
                (tolerance_defined != 0).then_some(tolerance),
                start_time,
                (stop_time_defined != 0).then_some(stop_time),
            )
        })
    }
}

pub unsafe fn enter_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, Function::EnterInitializationMode, |i| {
            i.enter_initialization_mode()
        })
    }
}

pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, Function::ExitInitializationMode, |i| {
            i.exit_initialization_mode()
        })
    }
}

pub unsafe fn terminate<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe { call::<M>(c, Function::Terminate, |i| i.terminate()) }
}

pub unsafe fn reset<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe { call::<M>(c, Function::Reset, |i| i.reset()) }
}

pub unsafe fn get_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    values: *mut f64,
) -> fmi2Status {
    const F: Function = Function::GetReal;
    unsafe {
        call::<M>(c, F, |inst| {
            let vrs = slice(vr, n, "vr", F.name())?;
            let out = slice_mut(values, n, "value", F.name())?;
            inst.get(BaseType::Real, vrs, |i, v| {
                if let Value::Real(x) = v {
                    out[i] = x;
                }
            })
        })
    }
}

pub unsafe fn get_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    values: *mut i32,
) -> fmi2Status {
    const F: Function = Function::GetInteger;
    unsafe {
        call::<M>(c, F, |inst| {
            let vrs = slice(vr, n, "vr", F.name())?;
            let out = slice_mut(values, n, "value", F.name())?;
            inst.get(BaseType::Integer, vrs, |i, v| {
                if let Value::Integer(x) = v {
                    out[i] = x;
                }
            })
        })
    }
}

pub unsafe fn get_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    values: *mut i32,
) -> fmi2Status {
    const F: Function = Function::GetBoolean;
    unsafe {
        call::<M>(c, F, |inst| {
            let vrs = slice(vr, n, "vr", F.name())?;
            let out = slice_mut(values, n, "value", F.name())?;
            inst.get(BaseType::Boolean, vrs, |i, v| {
                if let Value::Boolean(x) = v {
                    out[i] = x as i32;
                }
            })
        })
    }
}

pub unsafe fn get_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    values: *mut fmi2String,
) -> fmi2Status {
    const F: Function = Function::GetString;
    unsafe {
        call::<M>(c, F, |inst| {
            let vrs = slice(vr, n, "vr", F.name())?;
            let _ = slice_mut(values, n, "value", F.name())?;
            // No String variables: any reference is unknown.
            inst.get(BaseType::String, vrs, |_, _| {})
        })
    }
}

pub unsafe fn set_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    values: *const f64,
) -> fmi2Status {
    const F: Function = Function::SetReal;
    unsafe {
        call::<M>(c, F, |inst| {
            let vrs = slice(vr, n, "vr", F.name())?;
            let vals = slice(values, n, "value", F.name())?;
            inst.set(BaseType::Real, vrs, |i| Value::Real(vals[i]))
        })
    }
}

pub unsafe fn set_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    values: *const i32,
) -> fmi2Status {
    const F: Function = Function::SetInteger;
    unsafe {
        call::<M>(c, F, |inst| {
            let vrs = slice(vr, n, "vr", F.name())?;
            let vals = slice(values, n, "value", F.name())?;
            inst.set(BaseType::Integer, vrs, |i| Value::Integer(vals[i]))
        })
    }
}

pub unsafe fn set_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    values: *const i32,
) -> fmi2Status {
    const F: Function = Function::SetBoolean;
    unsafe {
        call::<M>(c, F, |inst| {
            let vrs = slice(vr, n, "vr", F.name())?;
            let vals = slice(values, n, "value", F.name())?;
            inst.set(BaseType::Boolean, vrs, |i| Value::Boolean(vals[i] != 0))
        })
    }
}

pub unsafe fn set_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const u32,
    n: usize,
    values: *const fmi2String,
) -> fmi2Status {
    const F: Function = Function::SetString;
    unsafe {
        call::<M>(c, F, |inst| {
            let vrs = slice(vr, n, "vr", F.name())?;
            let vals = slice(values, n, "value", F.name())?;
            for (i, &p) in vals.iter().enumerate() {
                if !matches!(c_str(p), Some(Ok(_))) {
                    return Err(super::CallError::error(format!(
                        "{F}: value[{i}] is NULL or not UTF-8"
                    )));
                }
            }
            inst.set(BaseType::String, vrs, |_| Value::Boolean(false))
        })
    }
}

pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: Function = Function::GetFmuState;
    unsafe {
        call::<M>(c, F, |inst| {
            let state = state
                .as_mut()
                .ok_or_else(|| null_arg(F.name(), "FMUstate"))?;
            let mut ptr = *state as *mut Simulation<M>;
            inst.get_state(&mut ptr)?;
            *state = ptr as fmi2FMUstate;
            Ok(())
        })
    }
}

pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe {
        call::<M>(c, Function::SetFmuState, |inst| {
            inst.set_state(state as *mut Simulation<M>)
        })
    }
}

pub unsafe fn free_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: Function = Function::FreeFmuState;
    unsafe {
        call::<M>(c, F, |inst| {
            let Some(state) = state.as_mut() else {
                return Ok(()); // "If a null pointer is provided, the call is ignored."
            };
            let mut ptr = *state as *mut Simulation<M>;
            inst.free_state(&mut ptr)?;
            *state = ptr as fmi2FMUstate;
            Ok(())
        })
    }
}

pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: Function = Function::SerializedFmuStateSize;
    unsafe {
        call::<M>(c, F, |inst| {
            let size = size.as_mut().ok_or_else(|| null_arg(F.name(), "size"))?;
            *size = inst.serialize_state(state as *mut Simulation<M>)?.len();
            Ok(())
        })
    }
}

pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: Function = Function::SerializeFmuState;
    unsafe {
        call::<M>(c, F, |inst| {
            let data = inst.serialize_state(state as *mut Simulation<M>)?;
            if size < data.len() {
                return Err(super::CallError::error(format!(
                    "{F}: buffer of {size} bytes is too small, {} needed (ask fmi2SerializedFMUstateSize)",
                    data.len()
                )));
            }
            let out = slice_mut(bytes as *mut u8, data.len(), "serializedState", F.name())?;
            out.copy_from_slice(&data);
            Ok(())
        })
    }
}

pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: Function = Function::DeSerializeFmuState;
    unsafe {
        call::<M>(c, F, |inst| {
            let data = slice(bytes as *const u8, size, "serializedState", F.name())?;
            let state = state
                .as_mut()
                .ok_or_else(|| null_arg(F.name(), "FMUstate"))?;
            let mut ptr = *state as *mut Simulation<M>;
            inst.deserialize_state(data, &mut ptr)?;
            *state = ptr as fmi2FMUstate;
            Ok(())
        })
    }
}

pub unsafe fn unsupported<M: FmuModel>(
    c: fmi2Component,
    function: Function,
    flag: &str,
) -> fmi2Status {
    unsafe { call::<M>(c, function, |inst| inst.unsupported(function.name(), flag)) }
}

pub unsafe fn do_step<M: FmuModel>(c: fmi2Component, current: f64, step: f64) -> fmi2Status {
    unsafe { call::<M>(c, Function::DoStep, |inst| inst.do_step(current, step)) }
}

/// Never runs: the state table allows fmi2CancelStep in no reachable state.
pub unsafe fn cancel_step<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    unsafe { call::<M>(c, Function::CancelStep, |_| Ok(())) }
}

pub unsafe fn get_status<M: FmuModel>(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    unsafe {
        call::<M>(c, Function::GetStatus, |inst| {
            inst.no_pending_status("fmi2GetStatus")
        })
    }
}

pub unsafe fn get_real_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut f64,
) -> fmi2Status {
    const F: Function = Function::GetRealStatus;
    unsafe {
        call::<M>(c, F, |inst| {
            if kind != fmi2StatusKind_fmi2LastSuccessfulTime {
                return inst.no_pending_status(F.name());
            }
            let value = value.as_mut().ok_or_else(|| null_arg(F.name(), "value"))?;
            *value = inst.last_successful_time()?;
            Ok(())
        })
    }
}

pub unsafe fn get_integer_status<M: FmuModel>(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    _value: *mut i32,
) -> fmi2Status {
    unsafe {
        call::<M>(c, Function::GetIntegerStatus, |inst| {
            inst.no_pending_status("fmi2GetIntegerStatus")
        })
    }
}

pub unsafe fn get_boolean_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut i32,
) -> fmi2Status {
    const F: Function = Function::GetBooleanStatus;
    unsafe {
        call::<M>(c, F, |inst| {
            if kind != fmi2StatusKind_fmi2Terminated {
                return inst.no_pending_status(F.name());
            }
            let value = value.as_mut().ok_or_else(|| null_arg(F.name(), "value"))?;
            *value = inst.terminated_status()? as i32;
            Ok(())
        })
    }
}

pub unsafe fn get_string_status<M: FmuModel>(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        call::<M>(c, Function::GetStringStatus, |inst| {
            inst.no_pending_status("fmi2GetStringStatus")
        })
    }
}

/// Export the complete FMI 2.0 Co-Simulation function set for one model.
/// Each symbol's signature is checked at compile time against fmi-sys.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        const _: () = {
            use $crate::abi;
            use $crate::fmi_sys::fmi2::*;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                abi::get_types_platform()
            }
            const _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);

            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                abi::get_version()
            }
            const _: fmi2GetVersionTYPE = Some(fmi2GetVersion);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                unsafe { abi::set_debug_logging::<M>(c, on, n, categories) }
            }
            const _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: fmi2Type,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                unsafe {
                    abi::instantiate::<M>(name, ty, guid, resources, functions, visible, logging_on)
                }
            }
            const _: fmi2InstantiateTYPE = Some(fmi2Instantiate);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                unsafe { abi::free_instance::<M>(c) }
            }
            const _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_defined: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                unsafe {
                    abi::setup_experiment::<M>(c, tol_defined, tol, start, stop_defined, stop)
                }
            }
            const _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { abi::enter_initialization_mode::<M>(c) }
            }
            const _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { abi::exit_initialization_mode::<M>(c) }
            }
            const _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                unsafe { abi::terminate::<M>(c) }
            }
            const _: fmi2TerminateTYPE = Some(fmi2Terminate);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                unsafe { abi::reset::<M>(c) }
            }
            const _: fmi2ResetTYPE = Some(fmi2Reset);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { abi::get_real::<M>(c, vr, n, value) }
            }
            const _: fmi2GetRealTYPE = Some(fmi2GetReal);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { abi::get_integer::<M>(c, vr, n, value) }
            }
            const _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { abi::get_boolean::<M>(c, vr, n, value) }
            }
            const _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { abi::get_string::<M>(c, vr, n, value) }
            }
            const _: fmi2GetStringTYPE = Some(fmi2GetString);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { abi::set_real::<M>(c, vr, n, value) }
            }
            const _: fmi2SetRealTYPE = Some(fmi2SetReal);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                unsafe { abi::set_integer::<M>(c, vr, n, value) }
            }
            const _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                unsafe { abi::set_boolean::<M>(c, vr, n, value) }
            }
            const _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                unsafe { abi::set_string::<M>(c, vr, n, value) }
            }
            const _: fmi2SetStringTYPE = Some(fmi2SetString);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { abi::get_fmu_state::<M>(c, s) }
            }
            const _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { abi::set_fmu_state::<M>(c, s) }
            }
            const _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { abi::free_fmu_state::<M>(c, s) }
            }
            const _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                unsafe { abi::serialized_fmu_state_size::<M>(c, s, size) }
            }
            const _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                bytes: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                unsafe { abi::serialize_fmu_state::<M>(c, s, bytes, size) }
            }
            const _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                bytes: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { abi::deserialize_fmu_state::<M>(c, bytes, size, s) }
            }
            const _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _unknowns: *const fmi2ValueReference,
                _n_unknowns: usize,
                _knowns: *const fmi2ValueReference,
                _n_knowns: usize,
                _dv_known: *const fmi2Real,
                _dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe {
                    abi::unsupported::<M>(
                        c,
                        abi::Function::GetDirectionalDerivative,
                        "providesDirectionalDerivative=false",
                    )
                }
            }
            const _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                unsafe {
                    abi::unsupported::<M>(
                        c,
                        abi::Function::SetRealInputDerivatives,
                        "canInterpolateInputs=false",
                    )
                }
            }
            const _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe {
                    abi::unsupported::<M>(
                        c,
                        abi::Function::GetRealOutputDerivatives,
                        "maxOutputDerivativeOrder=0",
                    )
                }
            }
            const _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                current: fmi2Real,
                step: fmi2Real,
                _no_set_prior: fmi2Boolean,
            ) -> fmi2Status {
                unsafe { abi::do_step::<M>(c, current, step) }
            }
            const _: fmi2DoStepTYPE = Some(fmi2DoStep);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                unsafe { abi::cancel_step::<M>(c) }
            }
            const _: fmi2CancelStepTYPE = Some(fmi2CancelStep);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Status,
            ) -> fmi2Status {
                unsafe { abi::get_status::<M>(c, kind, value) }
            }
            const _: fmi2GetStatusTYPE = Some(fmi2GetStatus);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { abi::get_real_status::<M>(c, kind, value) }
            }
            const _: fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { abi::get_integer_status::<M>(c, kind, value) }
            }
            const _: fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { abi::get_boolean_status::<M>(c, kind, value) }
            }
            const _: fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                value: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { abi::get_string_status::<M>(c, kind, value) }
            }
            const _: fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
        };
    };
}
