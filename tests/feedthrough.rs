//! Direct feedthrough, for every FMU of the registry: setting an input
//! changes, without a step, exactly the outputs whose declaration names it
//! (`Variable::feedthrough`, written to `<ModelStructure><Outputs>`), and
//! no other output. A getter that reads an input it does not declare fails
//! here.

use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, Causality, FmuModel, Instance, Kind};

fn real_vars<M: FmuModel>(causality: Causality) -> Vec<usize> {
    (0..M::variables().len())
        .filter(|&i| {
            let v = &M::variables()[i];
            v.causality == causality && matches!(v.kind, Kind::Real { .. })
        })
        .collect()
}

fn get<M: FmuModel>(inst: &mut Instance<M>, i: usize) -> f64 {
    let mut out = f64::NAN;
    inst.get(
        BaseType::Real,
        &[M::variables()[i].value_reference],
        |_, v| {
            if let Value::Real(x) = v {
                out = x
            }
        },
    )
    .unwrap();
    out
}

fn set<M: FmuModel>(inst: &mut Instance<M>, i: usize, x: f64) {
    inst.set(BaseType::Real, &[M::variables()[i].value_reference], |_| {
        Value::Real(x)
    })
    .unwrap();
}

fn check<M: FmuModel>(failures: &mut Vec<String>) {
    let vars = M::variables();
    let inputs = real_vars::<M>(Causality::Input);
    let outputs = real_vars::<M>(Causality::Output);
    let mut inst = Instance::<M>::in_process("feedthrough");
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    // Move away from the start, with every input a little off its start value.
    let h = M::DEFAULT_EXPERIMENT.step_size;
    let starts: Vec<f64> = inputs.iter().map(|&i| get(&mut inst, i)).collect();
    for k in 0..20 {
        for (j, &i) in inputs.iter().enumerate() {
            let x = starts[j];
            set(
                &mut inst,
                i,
                x + 0.05 * x.abs().max(1.0) * (0.3 * (k + j) as f64).sin(),
            );
        }
        inst.do_step(k as f64 * h, h).unwrap();
    }
    for &i in &inputs {
        let before: Vec<f64> = outputs.iter().map(|&o| get(&mut inst, o)).collect();
        let x = get(&mut inst, i);
        set(&mut inst, i, x + 1e-2 * x.abs().max(1.0));
        for (k, &o) in outputs.iter().enumerate() {
            let after = get(&mut inst, o);
            if after != before[k] && !vars[o].feedthrough.contains(&vars[i].name) {
                failures.push(format!(
                    "{}: setting input {} changed output {} ({} -> {after}) without a step, \
                     but {} declares no feedthrough from it",
                    M::NAME,
                    vars[i].name,
                    vars[o].name,
                    before[k],
                    vars[o].name
                ));
            }
        }
        set(&mut inst, i, x);
    }
}

thread_local! {
    static FAILURES: std::cell::RefCell<Vec<String>> = const { std::cell::RefCell::new(Vec::new()) };
}

fn check_one<M: FmuModel>() {
    let mut failures = Vec::new();
    check::<M>(&mut failures);
    FAILURES.with(|f| f.borrow_mut().extend(failures));
}

#[test]
fn outputs_depend_directly_only_on_the_inputs_they_declare() {
    actuator_fmus::each_fmu!(check_one);
    let failures = FAILURES.with(|f| std::mem::take(&mut *f.borrow_mut()));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn initial_unknowns_list_declared_feedthrough<M: FmuModel>() {
    use actuator_fmus::fmi2::model_description::{feedthrough_indices, initial_dependencies};
    let vars = M::variables();
    for (u, deps) in initial_dependencies::<M>() {
        for k in feedthrough_indices(vars, u) {
            assert!(
                deps.contains(&k),
                "{}: initial unknown {} does not list {}, from which it declares feedthrough",
                M::NAME,
                vars[u].name,
                vars[k].name
            );
        }
    }
}

#[test]
fn initial_unknowns_depend_on_the_inputs_their_outputs_read_directly() {
    actuator_fmus::each_fmu!(initial_unknowns_list_declared_feedthrough);
}
