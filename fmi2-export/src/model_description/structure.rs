//! `<ModelStructure>`. An output depends directly on the inputs its
//! declaration names with [`crate::Variable::feedthrough`] (a flow a getter
//! computes from an input pressure) and on no other: every other output is
//! computed from the state in doStep or at initialisation.
//! Initial unknowns' dependencies are found by perturbing each known
//! (parameter or input) and re-running the model's initialisation, so they
//! cannot drift from the equations, together with the output's declared
//! feedthrough. Values chosen by a search
//! ([`crate::Variable::searched`]) depend on every parameter.

use super::schema::{ModelStructure, Unknown, Unknowns};
use crate::instance::Simulation;
use crate::{Causality, FmuModel, Kind, Variable};

fn initial_values<M: FmuModel>(model: &M, unknowns: &[usize]) -> Option<Vec<f64>> {
    let mut m = model.clone();
    m.validate().ok()?;
    m.initialize().ok()?;
    let vars = M::variables();
    Some(unknowns.iter().map(|&i| value_of(&vars[i], &m)).collect())
}

fn value_of<M>(v: &Variable<M>, m: &M) -> f64 {
    match v.kind {
        Kind::Real { get, .. } => get(m),
        Kind::Integer { get, .. } => get(m) as f64,
        Kind::Boolean { get, .. } => get(m) as i32 as f64,
    }
}

/// Perturbed copies of the model for one known; first valid one is used.
fn perturbed<M: FmuModel>(base: &M, v: &Variable<M>) -> Vec<M> {
    let mut out = Vec::new();
    match v.kind {
        Kind::Real {
            get,
            set: Some(set),
            ..
        } => {
            let x = get(base);
            for dx in [1e-3 * x.abs().max(1e-6), -1e-3 * x.abs().max(1e-6)] {
                let mut m = base.clone();
                set(&mut m, x + dx);
                out.push(m);
            }
        }
        Kind::Integer {
            get,
            set: Some(set),
            ..
        } => {
            for d in [1, -1] {
                let mut m = base.clone();
                set(&mut m, get(base) + d);
                out.push(m);
            }
        }
        Kind::Boolean {
            get,
            set: Some(set),
            ..
        } => {
            let mut m = base.clone();
            set(&mut m, !get(base));
            out.push(m);
        }
        _ => {}
    }
    out
}

/// Every Real known (or only the inputs) moved off its start value by a
/// different amount (zeros become small, distinct values), so differences
/// of knowns are not zero.
fn generic_point<M: FmuModel>(start: &M, inputs_only: bool) -> M {
    let mut m = start.clone();
    for (k, v) in M::variables().iter().enumerate() {
        if !v.is_known_at_start() || (inputs_only && v.causality != Causality::Input) {
            continue;
        }
        if let Kind::Real {
            get,
            set: Some(set),
            ..
        } = v.kind
        {
            let x = get(&m);
            let f = 1.0 + 0.01 * (k % 7 + 1) as f64;
            set(&mut m, if x == 0.0 { 1e-3 * f } else { x * f });
        }
    }
    m
}

/// For each initial unknown (by variable index), the indices of the knowns it depends on.
pub fn initial_dependencies<M: FmuModel>() -> Vec<(usize, Vec<usize>)> {
    let vars = M::variables();
    let unknowns: Vec<usize> = (0..vars.len())
        .filter(|&i| {
            matches!(
                vars[i].causality,
                Causality::Output | Causality::CalculatedParameter
            )
        })
        .collect();
    let start = Simulation::<M>::with_start_values().model;
    let mut deps = vec![Vec::new(); unknowns.len()];
    // A dependency can vanish at one point (a spring torque at zero
    // deflection does not change with the stiffness); a second, generic
    // point catches those. Where moving every parameter makes a model
    // refuse to initialise (an auto-tune that finds no design for a tiny
    // load spring), moving only the inputs still gives a generic point.
    let initialised = |m: M| initial_values(&m, &unknowns).map(|r| (m, r));
    let second = initialised(generic_point(&start, false))
        .or_else(|| initialised(generic_point(&start, true)));
    for (base, reference) in initialised(start.clone()).into_iter().chain(second) {
        for (k, known) in vars.iter().enumerate() {
            if !known.is_known_at_start() {
                continue;
            }
            let changed = perturbed(&base, known)
                .iter()
                .find_map(|m| initial_values(m, &unknowns));
            if let Some(values) = changed {
                for (u, (a, b)) in values.iter().zip(&reference).enumerate() {
                    if a != b && !deps[u].contains(&k) {
                        deps[u].push(k);
                    }
                }
            }
        }
    }
    for (d, &u) in deps.iter_mut().zip(&unknowns) {
        // An output that depends directly on an input at every
        // communication point does so at initialisation too, also where the
        // two perturbed points do not show it (a rod-port force that only an
        // end stop makes depend on the rod position).
        for k in feedthrough_indices(vars, u) {
            if !d.contains(&k) {
                d.push(k);
            }
        }
        if vars[u].searched {
            *d = (0..vars.len())
                .filter(|&k| vars[k].causality == Causality::Parameter)
                .collect();
        }
        d.sort_unstable();
    }
    unknowns.into_iter().zip(deps).collect()
}

/// Indices of the inputs output `i` declares as direct feedthrough, sorted.
/// A name that is not an input of the model is a declaration error.
pub fn feedthrough_indices<M>(vars: &[Variable<M>], i: usize) -> Vec<usize> {
    let mut ks: Vec<usize> = vars[i]
        .feedthrough
        .iter()
        .map(|name| {
            vars.iter()
                .position(|v| v.name == *name && v.causality == Causality::Input)
                .unwrap_or_else(|| {
                    panic!(
                        "output {} declares feedthrough from {name}, which is not an input",
                        vars[i].name
                    )
                })
        })
        .collect();
    ks.sort_unstable();
    ks
}

pub fn model_structure<M: FmuModel>() -> ModelStructure {
    let vars = M::variables();
    let join = |ks: &[usize]| {
        ks.iter()
            .map(|k| (k + 1).to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    ModelStructure {
        outputs: Unknowns {
            unknown: (0..vars.len())
                .filter(|&i| vars[i].causality == Causality::Output)
                .map(|i| Unknown {
                    index: i + 1,
                    dependencies: join(&feedthrough_indices(vars, i)),
                })
                .collect(),
        },
        initial_unknowns: Unknowns {
            unknown: initial_dependencies::<M>()
                .into_iter()
                .map(|(i, ks)| Unknown {
                    index: i + 1,
                    dependencies: join(&ks),
                })
                .collect(),
        },
    }
}
