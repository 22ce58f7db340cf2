//! HydraulicActuator cost: doStep at 0.1 ms and 1 ms from a native caller,
//! and one set/doStep/get round trip through the C ABI.

use std::ffi::CString;
use std::ptr::null_mut;

use actuator_fmus::fmi2::abi;
use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, Instance};
use actuator_fmus::fmi_sys::fmi2::*;
use actuator_fmus::models::HydraulicActuator;
use criterion::{black_box, criterion_group, criterion_main, Criterion};

/// A loaded actuator with a moving piston (valve 20 % open, mid stroke).
fn running() -> Box<Instance<HydraulicActuator>> {
    let mut inst = Instance::<HydraulicActuator>::in_process("bench");
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.set(BaseType::Real, &[0], |_| Value::Real(0.2))
        .unwrap();
    inst
}

fn do_step(c: &mut Criterion) {
    for h in [1e-4, 1e-3] {
        c.bench_function(&format!("HydraulicActuator doStep {} ms", h * 1e3), |b| {
            let mut inst = running();
            let mut t = 0.0;
            b.iter(|| {
                // Keep the piston inside the stroke: restart every 0.2 s.
                if t > 0.2 {
                    inst = running();
                    t = 0.0;
                }
                inst.do_step(t, h).unwrap();
                t += h;
            });
        });
    }
}

fn round_trip(c: &mut Criterion) {
    let callbacks = fmi2CallbackFunctions {
        // fmi-sys's C logger (forwards to the `log` crate; no logger is installed here).
        logger: Some(actuator_fmus::fmi_sys::fmi2::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let name = CString::new("bench").unwrap();
    let guid = CString::new(actuator_fmus::model_description::guid::<HydraulicActuator>()).unwrap();
    let res = CString::new("file:///tmp/").unwrap();
    let comp = unsafe {
        abi::instantiate::<HydraulicActuator>(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            res.as_ptr(),
            &callbacks,
            0,
            0,
        )
    };
    unsafe {
        abi::enter_initialization_mode::<HydraulicActuator>(comp);
        abi::exit_initialization_mode::<HydraulicActuator>(comp);
    }
    let inputs = [0u32, 1];
    let outputs = [10u32, 11, 12, 13, 14];
    let mut values = [0.0; 5];
    let mut t = 0.0;
    let h = 1e-4;
    c.bench_function("HydraulicActuator set/doStep(0.1 ms)/get via C ABI", |b| {
        b.iter(|| unsafe {
            // Alternate the command so the piston oscillates around mid stroke.
            let u = if (t * 10.0) as i64 % 2 == 0 {
                0.1
            } else {
                -0.1
            };
            abi::set_real::<HydraulicActuator>(comp, inputs.as_ptr(), 2, [u, 0.0].as_ptr());
            abi::do_step::<HydraulicActuator>(comp, t, h);
            abi::get_real::<HydraulicActuator>(comp, outputs.as_ptr(), 5, values.as_mut_ptr());
            black_box(&values);
            t += h;
        });
    });
    unsafe { abi::free_instance::<HydraulicActuator>(comp) };
}

criterion_group!(benches, do_step, round_trip);
criterion_main!(benches);
