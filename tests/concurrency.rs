//! Instances are independent: no global mutable state, so many instances
//! stepped from several threads give exactly the sequential results, and
//! instantiate/free cycles do not grow the process.

use std::ffi::CString;
use std::ptr::null_mut;

use actuator_fmus::each_fmu;
use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{abi, BaseType, Causality, FmuModel, Instance, Kind};
use actuator_fmus::fmi_sys::fmi2::*;

fn inputs<M: FmuModel>() -> Vec<u32> {
    M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Input && matches!(v.kind, Kind::Real { .. }))
        .map(|v| v.value_reference)
        .collect()
}

fn outputs<M: FmuModel>() -> Vec<u32> {
    M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.value_reference)
        .collect()
}

/// The first Real parameter with a non-zero start value: what makes
/// instances of a model without inputs differ.
fn scaled_parameter<M: FmuModel>() -> Option<(u32, f64)> {
    M::variables().iter().find_map(|v| match v.kind {
        Kind::Real { start: Some(x), .. } if v.causality == Causality::Parameter && x != 0.0 => {
            Some((v.value_reference, x))
        }
        _ => None,
    })
}

/// 200 steps of instance `seed`, each instance driven by its own input
/// signal; a model with no input (a signal source, whose signal starts at
/// 0.1 s by default) gets its own value of a parameter and 2000 steps.
fn trajectory<M: FmuModel>(seed: usize) -> Vec<f64> {
    let (ins, outs) = (inputs::<M>(), outputs::<M>());
    let mut inst = Instance::<M>::in_process(&format!("i{seed}"));
    if ins.is_empty() {
        let (vr, x) = scaled_parameter::<M>().expect("a parameter to vary");
        let x = x * (1.0 + seed as f64 / 100.0);
        inst.set(BaseType::Real, &[vr], |_| Value::Real(x)).unwrap();
    }
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut result = Vec::new();
    let steps = if ins.is_empty() { 2000 } else { 200 };
    for k in 0..steps {
        let t = k as f64 * 1e-4;
        let u = 0.05 * (1.0 + seed as f64 / 100.0) * (300.0 * t).sin();
        if !ins.is_empty() {
            inst.set(BaseType::Real, &ins[..1], |_| Value::Real(u))
                .unwrap();
        }
        inst.do_step(t, 1e-4).unwrap();
        inst.get(BaseType::Real, &outs, |_, v| {
            if let Value::Real(x) = v {
                result.push(x)
            }
        })
        .unwrap();
    }
    result
}

fn concurrent_equals_sequential<M: FmuModel>() {
    let sequential: Vec<Vec<f64>> = (0..100).map(trajectory::<M>).collect();
    let threads = 4;
    let concurrent: Vec<Vec<f64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                s.spawn(move || {
                    (t..100)
                        .step_by(threads)
                        .map(|i| (i, trajectory::<M>(i)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        let mut all = vec![Vec::new(); 100];
        for h in handles {
            for (i, r) in h.join().unwrap() {
                all[i] = r;
            }
        }
        all
    });
    assert_eq!(sequential, concurrent, "{}", M::NAME);
    // And the instances really differ from each other.
    assert_ne!(sequential[0], sequential[99], "{}", M::NAME);
}

/// The memory test reads the whole process's resident size: the threaded
/// test must not allocate beside it (cargo runs a file's tests in parallel).
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn alone() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner())
}

#[test]
fn hundred_instances_on_four_threads_match_sequential_runs() {
    let _alone = alone();
    each_fmu!(concurrent_equals_sequential);
}

fn resident_kib() -> usize {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
    let pages: usize = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4
}

unsafe extern "C" {
    // Provided by fmi-sys's logger.c: formats and forwards to the `log` crate.
    fn callback_logger_handler(
        env: fmi2ComponentEnvironment,
        name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
}

fn cycle<M: FmuModel>(n: usize) {
    let callbacks = fmi2CallbackFunctions {
        logger: Some(callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let name = CString::new("cycle").unwrap();
    let guid = CString::new(M::GUID).unwrap();
    let res = CString::new("file:///tmp/").unwrap();
    for _ in 0..n {
        unsafe {
            let c = abi::instantiate::<M>(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                res.as_ptr(),
                &callbacks,
                0,
                0,
            );
            assert!(!c.is_null());
            assert_eq!(abi::enter_initialization_mode::<M>(c), abi::OK);
            assert_eq!(abi::exit_initialization_mode::<M>(c), abi::OK);
            let mut s: fmi2FMUstate = null_mut();
            assert_eq!(abi::get_fmu_state::<M>(c, &mut s), abi::OK);
            assert_eq!(abi::do_step::<M>(c, 0.0, 1e-4), abi::OK);
            abi::free_instance::<M>(c); // frees the FMU state too
        }
    }
}

#[test]
fn ten_thousand_instantiate_free_cycles_do_not_grow_memory() {
    fn check<M: FmuModel>() {
        // Warm up the allocator. A fixed count, not one fitted to the
        // machine's speed: the auto-tuning controllers initialise in 10-20
        // ms, so they run 300 cycles, the others 10,000.
        cycle::<M>(50);
        let n = if M::variables().iter().any(|v| v.name == "auto_tune") {
            300
        } else {
            10_000
        };
        let before = resident_kib();
        cycle::<M>(n);
        let grown = resident_kib().saturating_sub(before);
        println!(
            "{}: resident memory grew by {grown} KiB over {n} cycles",
            M::NAME
        );
        assert!(grown < 2048, "{}: grew {grown} KiB", M::NAME);
    }
    let _alone = alone();
    each_fmu!(check);
}
