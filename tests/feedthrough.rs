//! Direct feedthrough, for every FMU of the registry: setting an input
//! changes, without a step, exactly the outputs whose declaration names it
//! (`Variable::feedthrough`, written to `<ModelStructure><Outputs>`), and
//! no other output. Both directions are checked: a getter that reads an
//! input it does not declare fails here, and so does a declared dependency
//! that no operating point shows (an output that does not change when the
//! input it declares is set), unless it is listed in `NEVER_SHOWN` with the
//! reason.

use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::model_description::feedthrough_indices;
use actuator_fmus::fmi2::{BaseType, Causality, FmuModel, Instance, Kind};

fn real_vars<M: FmuModel>(causality: Causality) -> Vec<usize> {
    (0..M::variables().len())
        .filter(|&i| {
            let v = &M::variables()[i];
            v.causality == causality && matches!(v.kind, Kind::Real { .. })
        })
        .collect()
}

fn index<M: FmuModel>(name: &str) -> usize {
    M::variables()
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("{} has no variable {name}", M::NAME))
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

/// Where the dependencies are probed: parameters set before initialisation,
/// and inputs set after the 20 steps that move the model away from its
/// start, just before each input is perturbed.
struct OperatingPoint {
    what: &'static str,
    parameters: &'static [(&'static str, f64)],
    inputs: &'static [(&'static str, f64)],
}

/// The defaults, for every FMU; more points where a declared dependency
/// only acts in a regime the defaults do not reach.
fn operating_points(name: &str) -> Vec<OperatingPoint> {
    let mut points = vec![OperatingPoint {
        what: "defaults",
        parameters: &[],
        inputs: &[],
    }];
    if name == "HydraulicCylinder" {
        // force = F - F_fr + F_stop reads the rod port only through the
        // friction and the end stops, both zero at the defaults (no
        // friction, rod within the stroke).
        points.push(OperatingPoint {
            // At rest, so that the perturbation 0.01 m/s moves F_fr from 0
            // to about F_C (at the 0.05 m/s of the wiggled start the tanh
            // is saturated to 1.0 exactly and nothing would show).
            what: "friction on, rod at rest",
            parameters: &[("coulomb_friction", 50.0), ("breakaway_friction", 75.0)],
            inputs: &[("rod_velocity", 0.0)],
        });
        points.push(OperatingPoint {
            // 1 mm beyond x = L (stroke 0.08 m): the perturbation +0.01 m
            // stays in contact; F_stop = -k_s (x - L) - c_s v.
            what: "rod 1 mm into the end stop at x = L",
            parameters: &[],
            inputs: &[("rod_position", 0.081), ("rod_velocity", 0.0)],
        });
        for (what, v) in [
            ("rod extending at 0.2 m/s: a cavity in A", 0.2),
            ("rod retracting at 0.2 m/s: a cavity in B", -0.2),
        ] {
            // A valve too small to refill the chambers and a rod moving one
            // way (its start value, wiggled by +-0.05 m/s): the growing
            // chamber reaches the -1 bar floor within the first steps, and
            // V_cav = (p_v - xi) V(x) / beta then reads rod_position.
            points.push(OperatingPoint {
                what,
                parameters: if v > 0.0 {
                    &[("nominal_flow", 1e-12), ("rod_velocity", 0.2)]
                } else {
                    &[("nominal_flow", 1e-12), ("rod_velocity", -0.2)]
                },
                inputs: &[],
            });
        }
    }
    points
}

/// Declared dependencies (model, output, input, why) that no operating
/// point can show. Each entry must stay declared and must stay unshown, so
/// the list cannot go stale. None now: the supply flow declared the tank pressure and the
/// tank flow the supply pressure until this test showed that neither reads
/// it (Q_P = Q_PA + Q_PB sees p_s - p_a and p_s - p_b only, Q_T the
/// chamber-to-tank edges and relief valves only).
const NEVER_SHOWN: &[(&str, &str, &str, &str)] = &[];

/// At one operating point: each (input, output) pair the perturbation of the
/// input changed, and the undeclared ones as failures.
fn probe<M: FmuModel>(point: &OperatingPoint, failures: &mut Vec<String>) -> Vec<(usize, usize)> {
    let vars = M::variables();
    let inputs = real_vars::<M>(Causality::Input);
    let outputs = real_vars::<M>(Causality::Output);
    let mut inst = Instance::<M>::in_process("feedthrough");
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    for &(name, x) in point.parameters {
        set(&mut inst, index::<M>(name), x);
    }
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
    for &(name, x) in point.inputs {
        set(&mut inst, index::<M>(name), x);
    }
    let mut changed = Vec::new();
    for &i in &inputs {
        let before: Vec<f64> = outputs.iter().map(|&o| get(&mut inst, o)).collect();
        let x = get(&mut inst, i);
        set(&mut inst, i, x + 1e-2 * x.abs().max(1.0));
        for (k, &o) in outputs.iter().enumerate() {
            let after = get(&mut inst, o);
            if after == before[k] {
                continue;
            }
            changed.push((i, o));
            if !vars[o].feedthrough.contains(&vars[i].name) {
                failures.push(format!(
                    "{} ({}): setting input {} changed output {} ({} -> {after}) without a step, \
                     but {} declares no feedthrough from it",
                    M::NAME,
                    point.what,
                    vars[i].name,
                    vars[o].name,
                    before[k],
                    vars[o].name
                ));
            }
        }
        set(&mut inst, i, x);
    }
    changed
}

fn check<M: FmuModel>(failures: &mut Vec<String>) {
    let vars = M::variables();
    let points = operating_points(M::NAME);
    let mut changed = Vec::new();
    let mut shown_at: Vec<(usize, usize, &str)> = Vec::new();
    for point in &points {
        let pairs = probe::<M>(point, failures);
        shown_at.extend(pairs.iter().map(|&(i, o)| (i, o, point.what)));
        changed.extend(pairs);
    }
    // The other direction: every declared dependency shows at some point.
    let never = |o: usize, i: usize| {
        NEVER_SHOWN
            .iter()
            .any(|&(m, out, inp, _)| m == M::NAME && out == vars[o].name && inp == vars[i].name)
    };
    for o in real_vars::<M>(Causality::Output) {
        for i in feedthrough_indices(vars, o) {
            let shown = changed.contains(&(i, o));
            let at: Vec<&str> = shown_at
                .iter()
                .filter(|&&(i2, o2, _)| (i2, o2) == (i, o))
                .map(|&(_, _, what)| what)
                .collect();
            println!(
                "{}: {} <- {}: shown at {}",
                M::NAME,
                vars[o].name,
                vars[i].name,
                if at.is_empty() {
                    "none".to_string()
                } else {
                    at.join("; ")
                }
            );
            if !shown && !never(o, i) {
                failures.push(format!(
                    "{}: output {} declares feedthrough from input {}, but setting it changed \
                     the output at none of the operating points ({})",
                    M::NAME,
                    vars[o].name,
                    vars[i].name,
                    points.iter().map(|p| p.what).collect::<Vec<_>>().join("; ")
                ));
            }
            if shown && never(o, i) {
                failures.push(format!(
                    "{}: {} <- {} is listed in NEVER_SHOWN but shows: remove it from the list",
                    M::NAME,
                    vars[o].name,
                    vars[i].name
                ));
            }
        }
    }
    for &(m, out, inp, _) in NEVER_SHOWN {
        if m == M::NAME && !vars[index::<M>(out)].feedthrough.contains(&inp) {
            failures.push(format!(
                "{m}: {out} no longer declares feedthrough from {inp}: remove it from NEVER_SHOWN"
            ));
        }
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
    use actuator_fmus::fmi2::model_description::initial_dependencies;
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
