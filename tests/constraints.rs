//! What the model description declares and what the FMU enforces agree, for
//! every FMU of the registry. The declared ranges are read back from the
//! generated modelDescription.xml (the min and max a master sees), not from
//! the declarations in the code, and the enforcement is observed from
//! outside:
//!
//! * fmi2SetReal refuses every value just outside a declared min or max (the
//!   neighbouring double; for a positive min also 0 and negative values),
//!   naming the variable, and accepts the bounds themselves and 0, -1 and
//!   the start value wherever the declaration allows them;
//! * `validate()`, what fmi2ExitInitializationMode checks before
//!   initialising, refuses no value the declaration allows (the bounds, 0
//!   and -1 where allowed, each enumeration item) unless the refusal is a
//!   rule between parameters: giving the parameters its message names other
//!   declared values (up to three of them) makes it accept. A parameter
//!   declared `min = 0` whose zero `validate()` refuses on its own fails
//!   here, and so does `position_start = -1` refused as "within [0, stroke]"
//!   with no min declared. The smallest positive double, a positive min, is
//!   a bound rather than a value: there a refusal need only name another
//!   parameter (the rod must be thinner than such a piston);
//! * where a declaration allows 0, the FMU given that 0 (the rest at its
//!   defaults) initialises and steps with finite outputs, or initialisation
//!   refuses it naming another parameter: with the single-parameter checks
//!   gone from `validate()`, a declaration loosened beyond what the
//!   equations take (a zero mass, a zero sample period) fails here.

use std::panic::{catch_unwind, AssertUnwindSafe};

use actuator_fmus::fmi2::instance::{Simulation, Value};
use actuator_fmus::fmi2::{BaseType, Causality, FmuModel, Instance, Kind};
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

/// `validate()`, a panic counting as a refusal.
fn verdict<M: FmuModel>(m: &M) -> Result<(), String> {
    match catch_unwind(AssertUnwindSafe(|| m.validate())) {
        Ok(r) => r.map_err(|e| e.message),
        Err(_) => Err("validate() panics".into()),
    }
}

/// One way to change one parameter.
type Move<M> = Box<dyn Fn(&mut M)>;

/// For each parameter, values its declaration allows to try as a witness:
/// its bounds, 0, +-1, powers of ten and multiples of its start value; for
/// an Integer or Boolean, every value (every item of an enumeration).
fn witnesses<M: FmuModel>() -> Vec<(&'static str, Vec<Move<M>>)> {
    let declared = declared_reals::<M>();
    let mut out = Vec::new();
    for v in M::variables() {
        if v.causality != Causality::Parameter {
            continue;
        }
        let moves: Vec<Move<M>> = match v.kind {
            Kind::Real { set: Some(set), .. } => {
                let d = declared
                    .iter()
                    .find(|d| d.name == v.name)
                    .expect("declared");
                let start = d.start.unwrap_or(1.0);
                let mut xs = vec![0.0, 1.0, -1.0];
                xs.extend(d.min.into_iter().chain(d.max));
                for k in (-12..=12).step_by(3) {
                    let f = 10f64.powi(k);
                    xs.extend([f, -f, start * f, -start * f]);
                }
                xs.into_iter()
                    .filter(|&x| d.allows(x))
                    .map(|x| Box::new(move |m: &mut M| set(m, x)) as Move<M>)
                    .collect()
            }
            Kind::Integer {
                set: Some(set),
                min,
                max,
                enumeration,
                ..
            } => {
                let values: Vec<i32> = match enumeration {
                    Some(e) => e.items.iter().map(|i| i.1).collect(),
                    None => (min.unwrap_or(-2)..=max.unwrap_or(2)).take(100).collect(),
                };
                values
                    .into_iter()
                    .map(|x| Box::new(move |m: &mut M| set(m, x)) as Move<M>)
                    .collect()
            }
            Kind::Boolean { set: Some(set), .. } => [false, true]
                .into_iter()
                .map(|x| Box::new(move |m: &mut M| set(m, x)) as Move<M>)
                .collect(),
            _ => continue,
        };
        out.push((v.name, moves));
    }
    out
}

/// Whether `m`, refused by `validate()`, is accepted once up to `depth`
/// parameters the refusals name (never those in `fixed`) take other
/// declared values: then the refusal is a rule between parameters.
fn explained<M: FmuModel>(
    m: &M,
    fixed: &mut Vec<&'static str>,
    depth: usize,
    moves: &[(&'static str, Vec<Move<M>>)],
) -> bool {
    let message = match verdict(m) {
        Ok(()) => return true,
        Err(e) => e,
    };
    if depth == 0 || message == "validate() panics" {
        return false;
    }
    let named = words(&message);
    for (q, ways) in moves {
        if fixed.contains(q) || !named.contains(q) {
            continue;
        }
        fixed.push(q);
        for change in ways {
            let mut changed = m.clone();
            change(&mut changed);
            if explained(&changed, fixed, depth - 1, moves) {
                fixed.pop();
                return true;
            }
        }
        fixed.pop();
    }
    false
}

fn validate_refuses_nothing_the_declaration_allows<M: FmuModel>(failures: &mut Vec<String>) {
    let vars = M::variables();
    let moves = witnesses::<M>();
    let start = Simulation::<M>::with_start_values().model;
    if let Err(e) = verdict(&start) {
        failures.push(format!(
            "{}: the start values fail validate(): {e}",
            M::NAME
        ));
        return;
    }
    let mut cases = 0;
    let mut between = 0;
    // The values to try: for a Real, its declared bounds and 0 and -1 where
    // the declaration allows them; for an enumeration, each item.
    let mut tries: Vec<(&'static str, String, bool, Move<M>)> = Vec::new();
    for d in declared_reals::<M>() {
        if d.causality != "parameter" {
            continue;
        }
        let var = vars.iter().find(|v| v.name == d.name).expect("declared");
        let Kind::Real { set: Some(set), .. } = var.kind else {
            panic!("{}: parameter {} has no setter", M::NAME, d.name)
        };
        let mut xs: Vec<f64> = [d.min, d.max, Some(0.0), Some(-1.0)]
            .into_iter()
            .flatten()
            .filter(|&x| d.allows(x))
            .collect();
        xs.dedup();
        for x in xs {
            // The smallest positive double is a bound, not a value meaningful
            // on its own: another parameter may have to be smaller still
            // (the rod within the piston), so naming it is explanation enough.
            let tiny = x > 0.0 && x < 1e-300;
            tries.push((
                var.name,
                format!("{x:e}"),
                tiny,
                Box::new(move |m: &mut M| set(m, x)),
            ));
        }
    }
    for v in vars {
        if let Kind::Integer {
            set: Some(set),
            enumeration: Some(e),
            ..
        } = v.kind
        {
            for &(item, value, _) in e.items {
                tries.push((
                    v.name,
                    format!("{value} ({item})"),
                    false,
                    Box::new(move |m: &mut M| set(m, value)),
                ));
            }
        }
    }
    for (name, value, tiny, apply) in tries {
        cases += 1;
        let mut m = start.clone();
        apply(&mut m);
        let Err(e) = verdict(&m) else { continue };
        between += 1;
        let ok = if tiny {
            e != "validate() panics"
                && words(&e)
                    .iter()
                    .any(|w| *w != name && moves.iter().any(|(q, _)| q == w))
        } else {
            explained(&m, &mut vec![name], 3, &moves)
        };
        if !ok {
            failures.push(format!(
                "{}: {name} = {value} is allowed by its declaration, but validate() refuses \
                 it whatever the other parameters it names: {e}",
                M::NAME,
            ));
        }
    }
    println!(
        "{}: {cases} declared values validated, {between} refused by a rule between parameters",
        M::NAME
    );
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
    let parameters: Vec<&str> = M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(|v| v.name)
        .collect();
    let mut cases = 0;
    for d in declared_reals::<M>() {
        if d.causality != "parameter" || !d.allows(0.0) || d.start == Some(0.0) {
            continue;
        }
        cases += 1;
        let mut inst = fresh::<M>("zero");
        set_real(&mut inst, d.vr, 0.0).unwrap();
        // Refused at initialisation by a rule between parameters (its
        // message names another one) is a clean answer too.
        if let Err(e) = inst.exit_initialization_mode() {
            if !words(&e.message)
                .iter()
                .any(|w| *w != d.name && parameters.contains(w))
            {
                failures.push(format!(
                    "{}: {} = 0 is allowed by its declaration, but initialisation refuses it \
                     without naming another parameter: {}",
                    M::NAME,
                    d.name,
                    e.message
                ));
            }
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
