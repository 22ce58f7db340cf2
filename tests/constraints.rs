//! What the model description declares and what the FMU enforces agree, for
//! every FMU of the registry. The declared ranges are read back from the
//! generated modelDescription.xml (the min and max a master sees), not from
//! the declarations in the code, and the enforcement is observed from
//! outside:
//!
//! * fmi2SetReal refuses every value just outside a declared min or max (the
//!   neighbouring double; for a positive min also 0 and a negative value)
//!   and accepts the bounds themselves and every other value inside them;
//! * `validate()`, what fmi2ExitInitializationMode checks before
//!   initialising, refuses no value the declaration allows (the bounds, and
//!   0 and -1 where the declaration allows them) unless the refusal names
//!   another parameter too (a rule between parameters: rod thinner than the
//!   piston, start position within the stroke, ...). A parameter declared
//!   `min = 0` whose zero `validate()` then refuses on its own fails here;
//! * where a declaration allows 0, the FMU initialised with that 0 (the rest
//!   at its defaults) steps with finite outputs, or initialisation refuses
//!   it: a declaration loosened beyond what the equations can take fails.

use actuator_fmus::fmi2::instance::{Simulation, Value};
use std::panic::{catch_unwind, AssertUnwindSafe};

use actuator_fmus::fmi2::{BaseType, Causality, FmuModel, Instance, Kind, ModelError};
use fmi2_export::model_description::model_description_xml;

/// A Real variable as the model description declares it.
#[derive(Debug)]
struct Declared {
    name: String,
    vr: u32,
    causality: String,
    start: Option<f64>,
    min: Option<f64>,
    max: Option<f64>,
}

impl Declared {
    fn allows(&self, x: f64) -> bool {
        self.min.is_none_or(|lo| x >= lo) && self.max.is_none_or(|hi| x <= hi)
    }
}

/// `key="value"` of an XML element's text, unescaped numbers and names only.
fn attribute<'a>(element: &'a str, key: &str) -> Option<&'a str> {
    let pat = format!(" {key}=\"");
    let at = element.find(&pat)? + pat.len();
    let len = element[at..].find('"')?;
    Some(&element[at..at + len])
}

fn number(element: &str, key: &str) -> Option<f64> {
    attribute(element, key).map(|s| {
        s.parse()
            .unwrap_or_else(|e| panic!("{key}=\"{s}\" is not a number: {e}"))
    })
}

/// Every Real parameter and input of M's model description.
fn declared_reals<M: FmuModel>() -> Vec<Declared> {
    let xml = model_description_xml::<M>();
    let mut out = Vec::new();
    for chunk in xml.split("<ScalarVariable ").skip(1) {
        let chunk = &chunk[..chunk.find("</ScalarVariable>").expect("closed")];
        let open = &chunk[..chunk.find('>').expect("tag")];
        let open = format!(" {open}");
        let Some(real) = chunk.find("<Real").map(|i| &chunk[i..]) else {
            continue;
        };
        let real = &real[..real.find("/>").expect("empty Real element")];
        let causality = attribute(&open, "causality").unwrap_or("local").to_string();
        if causality != "parameter" && causality != "input" {
            continue;
        }
        out.push(Declared {
            name: attribute(&open, "name").expect("name").to_string(),
            vr: attribute(&open, "valueReference")
                .expect("valueReference")
                .parse()
                .expect("vr"),
            causality,
            start: number(real, "start"),
            min: number(real, "min"),
            max: number(real, "max"),
        });
    }
    assert!(
        out.iter().any(|d| d.causality == "parameter"),
        "{}: no Real parameter found in its model description",
        M::NAME
    );
    out
}

/// The neighbouring doubles of x.
fn just_below(x: f64) -> f64 {
    if x > 0.0 {
        f64::from_bits(x.to_bits() - 1)
    } else if x == 0.0 {
        -f64::from_bits(1)
    } else {
        f64::from_bits(x.to_bits() + 1)
    }
}

fn just_above(x: f64) -> f64 {
    -just_below(-x)
}

fn set_real<M: FmuModel>(inst: &mut Instance<M>, vr: u32, x: f64) -> Result<(), String> {
    inst.set(BaseType::Real, &[vr], |_| Value::Real(x))
        .map_err(|e| e.message)
}

fn fresh<M: FmuModel>(name: &str) -> Box<Instance<M>> {
    let mut inst = Instance::<M>::in_process(name);
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst
}

fn set_refuses_exactly_outside_the_declared_range<M: FmuModel>(failures: &mut Vec<String>) {
    let mut inst = fresh::<M>("constraints");
    let mut cases = 0;
    for d in declared_reals::<M>() {
        let mut outside = Vec::new();
        if let Some(lo) = d.min {
            outside.push(just_below(lo));
            if lo > 0.0 {
                outside.extend([0.0, -1.0, -lo]);
            }
        }
        if let Some(hi) = d.max {
            outside.push(just_above(hi));
        }
        for x in outside {
            cases += 1;
            match set_real(&mut inst, d.vr, x) {
                Ok(()) => failures.push(format!(
                    "{}: {} = {x:e} is outside the declared [{:?}, {:?}] but fmi2SetReal accepted it",
                    M::NAME,
                    d.name,
                    d.min,
                    d.max
                )),
                Err(msg) if !msg.contains(&d.name) => failures.push(format!(
                    "{}: {} = {x:e} refused without naming it: {msg}",
                    M::NAME,
                    d.name
                )),
                Err(_) => {}
            }
        }
        // Inside: the bounds themselves, and 0, -1 and the start value
        // where the declaration allows them.
        let inside = [d.min, d.max, Some(0.0), Some(-1.0), d.start];
        for x in inside.into_iter().flatten().filter(|&x| d.allows(x)) {
            cases += 1;
            if let Err(msg) = set_real(&mut inst, d.vr, x) {
                failures.push(format!(
                    "{}: {} = {x:e} is inside the declared [{:?}, {:?}] but fmi2SetReal refused it: {msg}",
                    M::NAME,
                    d.name,
                    d.min,
                    d.max
                ));
            }
        }
        if let Some(start) = d.start {
            set_real(&mut inst, d.vr, start).unwrap();
        }
    }
    println!("{}: {cases} values set", M::NAME);
}

/// Whole identifiers of a message.
fn words(message: &str) -> Vec<&str> {
    message
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
        .collect()
}

fn validate_refuses_nothing_the_declaration_allows<M: FmuModel>(failures: &mut Vec<String>) {
    let vars = M::variables();
    let parameters: Vec<&str> = vars
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(|v| v.name)
        .collect();
    let start = Simulation::<M>::with_start_values().model;
    if let Err(e) = start.validate() {
        failures.push(format!(
            "{}: the start values fail validate(): {e}",
            M::NAME
        ));
        return;
    }
    let mut cases = 0;
    for d in declared_reals::<M>() {
        if d.causality != "parameter" {
            continue;
        }
        let var = vars.iter().find(|v| v.name == d.name).expect("declared");
        let Kind::Real { set: Some(set), .. } = var.kind else {
            panic!("{}: parameter {} has no setter", M::NAME, d.name)
        };
        let candidates = [d.min, d.max, Some(0.0), Some(-1.0)];
        for x in candidates.into_iter().flatten().filter(|&x| d.allows(x)) {
            cases += 1;
            let mut m = start.clone();
            set(&mut m, x);
            let e = match catch_unwind(AssertUnwindSafe(|| m.validate())) {
                Ok(Ok(())) => continue,
                Ok(Err(e)) => e,
                Err(_) => {
                    failures.push(format!(
                        "{}: {} = {x:e} is allowed by its declaration but validate() panics",
                        M::NAME,
                        d.name
                    ));
                    continue;
                }
            };
            let named = words(&e.message);
            let other = parameters
                .iter()
                .find(|&&p| p != d.name && named.contains(&p));
            if other.is_none() {
                failures.push(format!(
                    "{}: {} = {x:e} is allowed by its declaration [{:?}, {:?}] but validate() \
                     refuses it on its own: {e}",
                    M::NAME,
                    d.name,
                    d.min,
                    d.max
                ));
            }
        }
    }
    // Every item of a declared enumeration is valid on its own, too.
    for v in vars {
        if let Kind::Integer {
            set: Some(set),
            enumeration: Some(e),
            ..
        } = v.kind
        {
            for &(item, value, _) in e.items {
                cases += 1;
                let mut m = start.clone();
                set(&mut m, value);
                let verdict = catch_unwind(AssertUnwindSafe(|| m.validate()))
                    .unwrap_or_else(|_| Err(ModelError::new("validate() panics")));
                if let Err(err) = verdict {
                    failures.push(format!(
                        "{}: {} = {value} ({item}) is an item of {} but validate() refuses it: {err}",
                        M::NAME,
                        v.name,
                        e.name
                    ));
                }
            }
        }
    }
    println!("{}: {cases} allowed values validated", M::NAME);
}

fn real_outputs<M: FmuModel>(inst: &mut Instance<M>) -> Vec<(&'static str, f64)> {
    let mut out = Vec::new();
    for v in M::variables() {
        if v.causality == Causality::Output && matches!(v.kind, Kind::Real { .. }) {
            inst.get(BaseType::Real, &[v.value_reference], |_, x| {
                if let Value::Real(x) = x {
                    out.push((v.name, x));
                }
            })
            .unwrap();
        }
    }
    out
}

fn an_allowed_zero_initialises_and_steps<M: FmuModel>(failures: &mut Vec<String>) {
    let mut cases = 0;
    for d in declared_reals::<M>() {
        if d.causality != "parameter" || !d.allows(0.0) || d.start == Some(0.0) {
            continue;
        }
        cases += 1;
        let mut inst = fresh::<M>("zero");
        set_real(&mut inst, d.vr, 0.0).unwrap();
        // Refused at initialisation (a rule between parameters, or a
        // controller that cannot tune for it) is a clean answer too.
        if inst.exit_initialization_mode().is_err() {
            continue;
        }
        let h = M::DEFAULT_EXPERIMENT.step_size;
        for k in 0..10 {
            if let Err(e) = inst.do_step(k as f64 * h, h) {
                failures.push(format!(
                    "{}: {} = 0 is allowed by its declaration and initialises, but step {k} fails: {}",
                    M::NAME,
                    d.name,
                    e.message
                ));
                break;
            }
            let bad: Vec<_> = real_outputs(&mut inst)
                .into_iter()
                .filter(|(_, y)| !y.is_finite())
                .collect();
            if !bad.is_empty() {
                failures.push(format!(
                    "{}: {} = 0 is allowed by its declaration, but after step {k}: {bad:?}",
                    M::NAME,
                    d.name
                ));
                break;
            }
        }
    }
    println!("{}: {cases} zeros stepped", M::NAME);
}

thread_local! {
    /// What disagrees, for the test running on this thread.
    static FAILURES: std::cell::RefCell<Vec<String>> = const { std::cell::RefCell::new(Vec::new()) };
}

fn record(failures: Vec<String>) {
    FAILURES.with(|f| f.borrow_mut().extend(failures));
}

/// After `each_fmu!`: fail with every disagreement of every FMU at once.
fn assert_no_failures() {
    let failures = FAILURES.with(|f| std::mem::take(&mut *f.borrow_mut()));
    assert!(
        failures.is_empty(),
        "{} disagreements:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

fn check_set<M: FmuModel>() {
    let mut failures = Vec::new();
    set_refuses_exactly_outside_the_declared_range::<M>(&mut failures);
    record(failures);
}

fn check_validate<M: FmuModel>() {
    let mut failures = Vec::new();
    validate_refuses_nothing_the_declaration_allows::<M>(&mut failures);
    record(failures);
}

fn check_zero<M: FmuModel>() {
    let mut failures = Vec::new();
    an_allowed_zero_initialises_and_steps::<M>(&mut failures);
    record(failures);
}

#[test]
fn declared_min_max_are_exactly_what_fmi2_set_real_enforces() {
    actuator_fmus::each_fmu!(check_set);
    assert_no_failures();
}

#[test]
fn validate_refuses_no_declared_value_unless_a_rule_between_parameters_does() {
    actuator_fmus::each_fmu!(check_validate);
    assert_no_failures();
}

#[test]
fn a_zero_the_declaration_allows_initialises_and_steps_or_is_refused() {
    actuator_fmus::each_fmu!(check_zero);
    assert_no_failures();
}
