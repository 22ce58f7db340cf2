//! Fuzz targets for the FMUs' C ABI (no input may crash or hang an FMU), shared by the
//! libFuzzer binaries in `fuzz_targets/` (`cargo fuzz run <target>`) and by
//! the fixed-seed replay in `tests/fuzz_smoke.rs` (plain `cargo test`).
//!
//! Both targets go through `actuator_fmus::fmi2::abi`, the functions the
//! exported fmi2 symbols call, for every model. The only failure is a
//! crash: a panic that escapes, a status fmi2Fatal (the ABI turns an
//! internal panic into Fatal), an abort or a hang. Every fmi2Error is fine.
//!
//! * `deserialize_state(data)`: `data[0]` picks the model, `data[1]` the
//!   mode: raw bytes into fmi2DeSerializeFMUstate, or the bytes as payload
//!   inside a well-formed envelope (magic, version, GUID, length, CRC-32),
//!   so the decoder of the model state itself is reached; a state that
//!   decodes is then restored and stepped.
//! * `call_sequence(data)`: `data[0]` picks the model; the rest is decoded
//!   into FMI calls with arguments (NULL arrays, wrong sizes, unknown value
//!   references, arbitrary doubles, NULL and non-UTF-8 strings, foreign
//!   FMU-state pointers), in any order the bytes say.
#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, c_void, CString};
use std::ptr::{null, null_mut};

use actuator_fmus::fmi2::abi::{self, FATAL, OK};
use actuator_fmus::fmi2::{Causality, FmuModel, Kind};
use actuator_fmus::fmi_sys::fmi2::*;
use actuator_fmus::models::{visit_fmu_at, FmuVisitor};

/// Our FMUs always log through the format "%s" and one string, so a
/// fixed-argument callee is called correctly (see tests/abi.rs).
unsafe extern "C" fn quiet_logger(
    _env: *mut c_void,
    _instance: *const c_char,
    _status: u32,
    _category: *const c_char,
    _format: *const c_char,
    _message: *const c_char,
) {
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
            >(quiet_logger as *const ())
        }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    }
}

fn check(status: fmi2Status, what: &str) {
    assert_ne!(
        status, FATAL,
        "{what} returned fmi2Fatal (an internal panic)"
    );
}

unsafe fn instantiate<M: FmuModel>(cb: &fmi2CallbackFunctions, logging: bool) -> fmi2Component {
    let name = CString::new("fuzz").unwrap();
    let g = CString::new(M::GUID.to_string()).unwrap();
    let res = CString::new("file:///tmp/").unwrap();
    unsafe {
        abi::instantiate::<M>(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            g.as_ptr(),
            res.as_ptr(),
            cb,
            0,
            logging as fmi2Boolean,
        )
    }
}

fn real_outputs<M: FmuModel>() -> Vec<u32> {
    M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output && matches!(v.kind, Kind::Real { .. }))
        .map(|v| v.value_reference)
        .collect()
}

/// The envelope of `fmi2-export/src/fmu_state.rs`, written out independently.
fn envelope(guid: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = b"AFMUSTAT".to_vec();
    out.extend_from_slice(&1u16.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u16).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    out.extend_from_slice(payload);
    let crc = crc32(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

/// CRC-32 (IEEE), bitwise; the fuzz inputs are small.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A valid serialised state of model `M` after `steps` steps (a seed for
/// the corpus and for mutation in the replay test).
pub fn valid_state<M: FmuModel>(steps: usize) -> Vec<u8> {
    let cb = callbacks();
    unsafe {
        let c = instantiate::<M>(&cb, false);
        assert_eq!(abi::enter_initialization_mode::<M>(c), OK);
        assert_eq!(abi::exit_initialization_mode::<M>(c), OK);
        for k in 0..steps {
            assert_eq!(abi::do_step::<M>(c, k as f64 * 1e-4, 1e-4), OK);
        }
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(abi::get_fmu_state::<M>(c, &mut s), OK);
        let mut n = 0usize;
        assert_eq!(abi::serialized_fmu_state_size::<M>(c, s, &mut n), OK);
        let mut bytes = vec![0u8; n];
        assert_eq!(
            abi::serialize_fmu_state::<M>(c, s, bytes.as_mut_ptr() as *mut fmi2Byte, n),
            OK
        );
        abi::free_instance::<M>(c);
        bytes
    }
}

/// The payload (postcard bytes) inside a valid serialised state.
pub fn payload_of(state: &[u8]) -> Vec<u8> {
    let guid_len = u16::from_le_bytes([state[10], state[11]]) as usize;
    let start = 12 + guid_len + 4;
    state[start..state.len() - 4].to_vec()
}

pub fn deserialize_state(data: &[u8]) {
    if data.len() < 2 {
        return;
    }
    // The first byte picks the model from the registry.
    struct Deserialize<'a>(u8, &'a [u8]);
    impl FmuVisitor for Deserialize<'_> {
        fn visit<M: FmuModel>(&mut self) {
            deserialize_into::<M>(self.0, self.1);
        }
    }
    visit_fmu_at(data[0] as usize, &mut Deserialize(data[1], &data[2..]));
}

fn deserialize_into<M: FmuModel>(mode: u8, bytes: &[u8]) {
    let cb = callbacks();
    let data = if mode % 2 == 1 {
        envelope(M::GUID, bytes)
    } else {
        bytes.to_vec()
    };
    unsafe {
        let c = instantiate::<M>(&cb, false);
        assert!(!c.is_null());
        check(abi::enter_initialization_mode::<M>(c), "enter");
        check(abi::exit_initialization_mode::<M>(c), "exit");
        // Into a new state, and over an existing one.
        let mut fresh: fmi2FMUstate = null_mut();
        let mut existing: fmi2FMUstate = null_mut();
        check(abi::get_fmu_state::<M>(c, &mut existing), "get state");
        for slot in [&mut fresh, &mut existing] {
            let st = abi::deserialize_fmu_state::<M>(
                c,
                data.as_ptr() as *const fmi2Byte,
                data.len(),
                slot,
            );
            check(st, "fmi2DeSerializeFMUstate");
            if st != OK {
                continue;
            }
            // It decoded: restore it and use the instance.
            check(abi::set_fmu_state::<M>(c, *slot), "fmi2SetFMUstate");
            let mut t = 0.0;
            let st = abi::get_real_status::<M>(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t);
            check(st, "fmi2GetRealStatus");
            let outs = real_outputs::<M>();
            let mut y = vec![0.0; outs.len()];
            check(
                abi::get_real::<M>(c, outs.as_ptr(), outs.len(), y.as_mut_ptr()),
                "fmi2GetReal",
            );
            if mode & 2 != 0 {
                check(abi::do_step::<M>(c, t, 1e-4), "fmi2DoStep");
            }
            let mut n = 0usize;
            if abi::serialized_fmu_state_size::<M>(c, *slot, &mut n) == OK && n < (1 << 20) {
                let mut out = vec![0u8; n];
                check(
                    abi::serialize_fmu_state::<M>(c, *slot, out.as_mut_ptr() as *mut fmi2Byte, n),
                    "fmi2SerializeFMUstate",
                );
            }
            check(abi::reset::<M>(c), "fmi2Reset");
        }
        check(abi::free_fmu_state::<M>(c, &mut fresh), "free");
        abi::free_instance::<M>(c); // frees `existing` too
    }
}

/// Reads the fuzz input as a stream of small values (zeros when it ends).
struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl Bytes<'_> {
    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }
    fn done(&self) -> bool {
        self.pos >= self.data.len()
    }
    fn f64(&mut self) -> f64 {
        // Mostly meaningful numbers, sometimes raw bit patterns.
        match self.u8() % 8 {
            0 => 0.0,
            1 => 1e-4,
            2 => f64::NAN,
            3 => f64::INFINITY,
            4 => -1e300,
            5 => (self.u8() as f64 - 128.0) * 10f64.powi(self.u8() as i32 % 20 - 10),
            _ => {
                let mut b = [0u8; 8];
                for x in &mut b {
                    *x = self.u8();
                }
                f64::from_le_bytes(b)
            }
        }
    }
    /// An array length: usually small, sometimes 0 or a lie.
    fn len(&mut self) -> usize {
        match self.u8() % 8 {
            0 => 0,
            7 => 1 << 20, // a length with no array behind it: must come with NULL
            n => n as usize,
        }
    }
}

pub fn call_sequence(data: &[u8]) {
    if data.is_empty() {
        return;
    }
    struct Sequence<'a>(&'a [u8]);
    impl FmuVisitor for Sequence<'_> {
        fn visit<M: FmuModel>(&mut self) {
            call_sequence_on::<M>(self.0);
        }
    }
    visit_fmu_at(data[0] as usize, &mut Sequence(&data[1..]));
}

const MAX_CALLS: usize = 256;

fn call_sequence_on<M: FmuModel>(data: &[u8]) {
    let cb = callbacks();
    let mut r = Bytes { data, pos: 0 };
    let vrs: Vec<u32> = M::variables().iter().map(|v| v.value_reference).collect();
    let pick_vr = |b: u8| -> u32 {
        match b % 16 {
            15 => u32::MAX,
            14 => 999_999,
            _ => vrs[b as usize % vrs.len()],
        }
    };
    let mut junk = [0u64; 64];
    let mut c: fmi2Component = null_mut();
    let mut states: Vec<fmi2FMUstate> = Vec::new();
    let not_utf8 = b"\xff\xfe\0";
    let text = CString::new("logAll").unwrap();
    let mut calls = 0;
    while !r.done() && calls < MAX_CALLS {
        calls += 1;
        let op = r.u8();
        // Which component: the live one, NULL, or someone else's memory.
        let target = match op >> 6 {
            3 if op & 1 == 1 => null_mut(),
            3 => junk.as_mut_ptr() as fmi2Component,
            _ => c,
        };
        unsafe {
            match op % 24 {
                0 => {
                    if c.is_null() {
                        c = instantiate::<M>(&cb, r.u8() % 2 == 1);
                    }
                }
                1 => {
                    abi::free_instance::<M>(target);
                    if target == c {
                        c = null_mut();
                        states.clear();
                    }
                }
                2 => {
                    let (td, tol, start, sd, stop) = (
                        r.u8() as i32 % 2,
                        r.f64(),
                        r.f64(),
                        r.u8() as i32 % 2,
                        r.f64(),
                    );
                    check(
                        abi::setup_experiment::<M>(target, td, tol, start, sd, stop),
                        "setup",
                    );
                }
                3 => check(abi::enter_initialization_mode::<M>(target), "enter"),
                4 => check(abi::exit_initialization_mode::<M>(target), "exit"),
                5 => check(abi::terminate::<M>(target), "terminate"),
                6 => check(abi::reset::<M>(target), "reset"),
                7 | 8 => {
                    let n = r.len();
                    let (vr, val): (Vec<u32>, Vec<f64>) =
                        (0..n.min(8)).map(|_| (pick_vr(r.u8()), r.f64())).unzip();
                    let pv = if n <= 8 && r.u8() % 8 != 0 {
                        vr.as_ptr()
                    } else {
                        null()
                    };
                    let pval = if n <= 8 && r.u8() % 8 != 0 {
                        val.as_ptr()
                    } else {
                        null()
                    };
                    if op % 24 == 7 {
                        check(abi::set_real::<M>(target, pv, n, pval), "set real");
                    } else {
                        let mut out = val.clone();
                        let po = if pval.is_null() {
                            null_mut()
                        } else {
                            out.as_mut_ptr()
                        };
                        check(abi::get_real::<M>(target, pv, n, po), "get real");
                    }
                }
                9 | 10 => {
                    let n = r.len().min(8);
                    let vr: Vec<u32> = (0..n).map(|_| pick_vr(r.u8())).collect();
                    let mut val: Vec<i32> = (0..n).map(|_| r.u8() as i32 - 128).collect();
                    if op % 24 == 9 {
                        check(
                            abi::set_integer::<M>(target, vr.as_ptr(), n, val.as_ptr()),
                            "set int",
                        );
                        check(
                            abi::set_boolean::<M>(target, vr.as_ptr(), n, val.as_ptr()),
                            "set bool",
                        );
                    } else {
                        check(
                            abi::get_integer::<M>(target, vr.as_ptr(), n, val.as_mut_ptr()),
                            "get int",
                        );
                        check(
                            abi::get_boolean::<M>(target, vr.as_ptr(), n, val.as_mut_ptr()),
                            "get bool",
                        );
                    }
                }
                11 => {
                    let vr = [pick_vr(r.u8())];
                    let s: fmi2String = match r.u8() % 3 {
                        0 => null(),
                        1 => not_utf8.as_ptr() as fmi2String,
                        _ => text.as_ptr(),
                    };
                    check(abi::set_string::<M>(target, vr.as_ptr(), 1, &s), "set str");
                    let mut out: fmi2String = null();
                    check(
                        abi::get_string::<M>(target, vr.as_ptr(), 1, &mut out),
                        "get str",
                    );
                }
                12..=14 => {
                    let mut t = 0.0;
                    abi::get_real_status::<M>(
                        target,
                        fmi2StatusKind_fmi2LastSuccessfulTime,
                        &mut t,
                    );
                    let current = if r.u8() % 4 == 0 { r.f64() } else { t };
                    let h = if r.u8() % 4 == 0 { r.f64() } else { 1e-4 };
                    check(abi::do_step::<M>(target, current, h), "doStep");
                }
                15 => {
                    let mut s: fmi2FMUstate = null_mut();
                    if abi::get_fmu_state::<M>(target, &mut s) == OK && target == c {
                        states.push(s);
                    }
                }
                16 => {
                    let s = match (r.u8() as usize).checked_rem(states.len()) {
                        Some(i) => states[i],
                        None => junk.as_mut_ptr() as fmi2FMUstate,
                    };
                    check(abi::set_fmu_state::<M>(target, s), "set state");
                }
                17 => {
                    if let Some(i) = (r.u8() as usize).checked_rem(states.len()) {
                        let mut s = states[i];
                        check(abi::free_fmu_state::<M>(target, &mut s), "free state");
                        if s.is_null() {
                            states.swap_remove(i);
                        }
                    } else {
                        check(abi::free_fmu_state::<M>(target, null_mut()), "free NULL");
                    }
                }
                18 => {
                    // Serialise a state, damage it (or not), read it back.
                    let Some(i) = (r.u8() as usize).checked_rem(states.len()) else {
                        continue;
                    };
                    let mut n = 0usize;
                    if abi::serialized_fmu_state_size::<M>(target, states[i], &mut n) != OK {
                        continue;
                    }
                    let size = match r.u8() % 4 {
                        0 => n.saturating_sub(1),
                        _ => n,
                    };
                    let mut buf = vec![0u8; size.max(1)];
                    let st = abi::serialize_fmu_state::<M>(
                        target,
                        states[i],
                        buf.as_mut_ptr() as *mut fmi2Byte,
                        size,
                    );
                    check(st, "serialize");
                    if r.u8() % 2 == 0 && !buf.is_empty() {
                        let k = r.u8() as usize % buf.len();
                        buf[k] ^= r.u8() | 1;
                    }
                    let cut = buf.len().saturating_sub(r.u8() as usize % 3);
                    let mut s: fmi2FMUstate = if r.u8() % 2 == 0 {
                        null_mut()
                    } else {
                        states[i]
                    };
                    let st = abi::deserialize_fmu_state::<M>(
                        target,
                        buf.as_ptr() as *const fmi2Byte,
                        cut,
                        &mut s,
                    );
                    check(st, "deserialize");
                    if st == OK && !states.contains(&s) {
                        states.push(s);
                    }
                }
                19 => {
                    let cats: [fmi2String; 2] = [text.as_ptr(), not_utf8.as_ptr() as fmi2String];
                    let n = r.u8() as usize % 3;
                    let p = if r.u8() % 4 == 0 {
                        null()
                    } else {
                        cats.as_ptr()
                    };
                    check(
                        abi::set_debug_logging::<M>(target, r.u8() as i32 % 2, n, p),
                        "debug logging",
                    );
                }
                20 => {
                    let mut st: fmi2Status = 0;
                    let mut x = 0.0;
                    let mut i = 0;
                    let mut s: fmi2String = null();
                    let kind = r.u8() as fmi2StatusKind % 5;
                    check(abi::get_status::<M>(target, kind, &mut st), "status");
                    check(
                        abi::get_real_status::<M>(target, kind, &mut x),
                        "real status",
                    );
                    check(
                        abi::get_integer_status::<M>(target, kind, &mut i),
                        "int status",
                    );
                    check(
                        abi::get_boolean_status::<M>(target, kind, &mut i),
                        "bool status",
                    );
                    check(
                        abi::get_string_status::<M>(target, kind, &mut s),
                        "str status",
                    );
                    check(
                        abi::get_real_status::<M>(target, kind, null_mut()),
                        "NULL status",
                    );
                }
                21 => check(abi::cancel_step::<M>(target), "cancel"),
                22 => check(
                    abi::unsupported::<M>(target, abi::Function::GetDirectionalDerivative, "flag"),
                    "unsupported",
                ),
                _ => {
                    let mut s: fmi2FMUstate = null_mut();
                    check(
                        abi::get_fmu_state::<M>(target, null_mut()),
                        "get state NULL",
                    );
                    check(
                        abi::serialized_fmu_state_size::<M>(target, s, null_mut()),
                        "size NULL",
                    );
                    check(
                        abi::deserialize_fmu_state::<M>(target, null(), 5, &mut s),
                        "deserialize NULL",
                    );
                }
            }
        }
    }
    unsafe { abi::free_instance::<M>(c) };
}
