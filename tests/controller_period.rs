//! The sampled controllers run only at the period they were designed for:
//! for every FMU of the registry that declares `sample_period`, a doStep
//! of another size (here twice, half, and 1 + 1e-6 times the period) is
//! refused with an error naming both periods and the fix, the instance is
//! then in the Error state as FMI 2.0 has it for fmi2Error, and restoring
//! a state taken before lets it go on at the right period. A difference
//! within the 1e-9 relative tolerance (a master's k h rounding) steps.
//! SeaImpedanceController, a continuous design, steps at any size.

mod common;

use actuator_fmus::each_fmu;
use actuator_fmus::fmi2::instance::{Phase, Simulation, Value};
use actuator_fmus::fmi2::{BaseType, FmuModel, Instance};
use actuator_fmus::models::SeaImpedanceController;
use common::vr;

fn initialised<M: FmuModel>(h: f64) -> Box<Instance<M>> {
    let mut inst = Instance::<M>::in_process("period");
    inst.set(BaseType::Real, &[vr::<M>("sample_period")], |_| {
        Value::Real(h)
    })
    .unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode()
        .unwrap_or_else(|e| panic!("{}: {e:?}", M::NAME));
    inst
}

fn refuses_other_periods<M: FmuModel>() {
    if !M::variables().iter().any(|v| v.name == "sample_period") {
        return;
    }
    let h = 1e-3;
    for wrong in [2e-3, 5e-4, 1e-3 * (1.0 + 1e-6)] {
        let mut inst = initialised::<M>(h);
        let mut before: *mut Simulation<M> = std::ptr::null_mut();
        inst.get_state(&mut before).unwrap();
        let e = inst.do_step(0.0, wrong).expect_err("another period");
        let text = e.message;
        assert!(
            text.contains(&format!("communicationStepSize {wrong} s"))
                && text.contains("differs from sample_period 0.001 s")
                && text.contains("set sample_period to the master's step"),
            "{}: {text}",
            M::NAME
        );
        assert_eq!(inst.phase(), Phase::Error, "{}", M::NAME);
        // fmi2SetFMUstate from before the refusal: usable again.
        inst.set_state(before).unwrap();
        assert_eq!(inst.phase(), Phase::StepComplete);
        inst.do_step(0.0, h).unwrap();
    }
    // Within the tolerance: the same period.
    let mut inst = initialised::<M>(h);
    inst.do_step(0.0, h * (1.0 + 1e-10)).unwrap();
}

#[test]
fn every_sampled_controller_refuses_a_step_of_another_period() {
    each_fmu!(refuses_other_periods);
}

#[test]
fn the_sea_controller_steps_at_any_size() {
    type C = SeaImpedanceController;
    let mut inst = Instance::<C>::in_process("sea");
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut t = 0.0;
    for h in [1e-4, 3e-4, 1e-3, 5e-5] {
        inst.do_step(t, h).unwrap();
        t += h;
    }
}
