//! The example model through the runtime, in process: the step against the
//! closed form, a declared constraint enforced at set, the state table, and
//! (feature `xml`) a GUID constant that matches the declaration.

#[path = "../examples/first_order/model.rs"]
mod model;

use fmi2_export::instance::Value;
use fmi2_export::states::Function;
use fmi2_export::{BaseType, Instance};
use model::FirstOrder;

const U: u32 = 0;
const Y: u32 = 1;
const T: u32 = 2;

fn y(inst: &mut Instance<FirstOrder>) -> f64 {
    let mut y = f64::NAN;
    inst.get(BaseType::Real, &[Y], |_, v| {
        if let Value::Real(x) = v {
            y = x
        }
    })
    .expect("get y");
    y
}

#[test]
fn steps_follow_the_closed_form_of_the_lag() {
    let mut inst = Instance::<FirstOrder>::in_process("lag");
    inst.set(BaseType::Real, &[T], |_| Value::Real(0.05))
        .unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.set(BaseType::Real, &[U], |_| Value::Real(2.0))
        .unwrap();
    let h = 1e-3;
    for k in 0..200 {
        inst.do_step(k as f64 * h, h).unwrap();
        let t = (k + 1) as f64 * h;
        let exact = 2.0 * (1.0 - (-t / 0.05_f64).exp());
        assert!((y(&mut inst) - exact).abs() < 1e-12, "t = {t}");
    }
}

#[test]
fn a_positive_parameter_refuses_zero_at_set_and_keeps_its_value() {
    let mut inst = Instance::<FirstOrder>::in_process("lag");
    let err = inst
        .set(BaseType::Real, &[T], |_| Value::Real(0.0))
        .unwrap_err();
    assert!(err.message.contains("time_constant"), "{}", err.message);
    let mut t = 0.0;
    inst.enter_initialization_mode().unwrap();
    inst.get(BaseType::Real, &[T], |_, v| {
        if let Value::Real(x) = v {
            t = x
        }
    })
    .unwrap();
    assert_eq!(t, 0.1);
}

#[test]
fn the_state_table_refuses_a_step_before_initialisation() {
    let inst = Instance::<FirstOrder>::in_process("lag");
    let why = inst.refusal(Function::DoStep).expect("refused");
    assert!(
        why.contains("fmi2DoStep is not allowed in state Instantiated"),
        "{why}"
    );
    assert!(inst.refusal(Function::SetupExperiment).is_none());
}

#[cfg(feature = "xml")]
#[test]
fn the_guid_constant_matches_the_declaration() {
    use fmi2_export::FmuModel;
    let implied = fmi2_export::model_description::guid::<FirstOrder>();
    assert_eq!(
        FirstOrder::GUID,
        implied,
        "set FirstOrder::GUID to {implied}"
    );
}
