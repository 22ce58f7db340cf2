//! modelDescription.xml generated from a model's declaration (serde +
//! quick-xml). The GUID is derived from the declaration's content, so it
//! changes exactly when a master's view of the variables changes.

mod schema;
mod structure;

use std::collections::BTreeSet;

use crate::logger::CATEGORIES;
use crate::units::Unit;
use crate::variables::format_real;
use crate::{Causality, FmuModel, Kind, Variability, Variable};
use schema::*;

pub use structure::{feedthrough_indices, initial_dependencies};

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial<M>(v: &Variable<M>) -> Option<&'static str> {
    match v.causality {
        Causality::Parameter => Some("exact"),
        Causality::CalculatedParameter | Causality::Output => Some("calculated"),
        Causality::Input => None,
    }
}

fn scalar_variable<M>(v: &Variable<M>) -> ScalarVariable {
    let mut sv = ScalarVariable {
        name: v.name.into(),
        value_reference: v.value_reference,
        description: (!v.description.is_empty()).then(|| v.description.into()),
        causality: causality(v.causality),
        variability: variability(v.variability),
        initial: initial(v),
        real: None,
        integer: None,
        boolean: None,
        enumeration: None,
    };
    let unit = v.unit();
    match v.kind {
        Kind::Real {
            display_unit,
            start,
            min,
            max,
            ..
        } => {
            sv.real = Some(RealAttrs {
                declared_type: unit.map(|u| u.quantity.into()),
                unit: unit.map(|u| u.name.into()),
                display_unit: display_unit.map(Into::into),
                start: start.map(format_real),
                min: min.map(format_real),
                max: max.map(format_real),
            })
        }
        // An Enumeration is read and written with fmi2Get/SetInteger, but
        // declared as such so masters show (and SSP files name) its items.
        Kind::Integer {
            start,
            enumeration: Some(e),
            ..
        } => {
            sv.enumeration = Some(EnumerationAttrs {
                declared_type: e.name.into(),
                start: start.map(|x| x.to_string()),
            })
        }
        Kind::Integer {
            start, min, max, ..
        } => {
            sv.integer = Some(IntegerAttrs {
                start: start.map(|x| x.to_string()),
                min: min.map(|x| x.to_string()),
                max: max.map(|x| x.to_string()),
            })
        }
        Kind::Boolean { start, .. } => {
            sv.boolean = Some(BooleanAttrs {
                start: start.map(|x| x.to_string()),
            })
        }
    }
    sv
}

fn units_used<M>(vars: &[Variable<M>]) -> Vec<&'static Unit> {
    let mut seen = BTreeSet::new();
    let mut out = Vec::new();
    for v in vars {
        if let Some(u) = v.unit() {
            if seen.insert(u.name) {
                out.push(u);
            }
        }
    }
    out.sort_by_key(|u| u.name);
    out
}

fn unit_definitions(units: &[&Unit]) -> UnitDefinitions {
    const NAMES: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
    UnitDefinitions {
        unit: units
            .iter()
            .map(|u| {
                let mut base = BaseUnit::default();
                for (name, &e) in NAMES.iter().zip(u.exponents.iter()) {
                    let slot = match *name {
                        "kg" => &mut base.kg,
                        "m" => &mut base.m,
                        "s" => &mut base.s,
                        "A" => &mut base.a,
                        "K" => &mut base.k,
                        "mol" => &mut base.mol,
                        "cd" => &mut base.cd,
                        _ => &mut base.rad,
                    };
                    *slot = (e != 0).then_some(e);
                }
                UnitDef {
                    name: u.name.into(),
                    base_unit: base,
                    display_unit: u
                        .display
                        .iter()
                        .map(|d| DisplayUnitDef {
                            name: d.name.into(),
                            factor: format_real(d.factor),
                            offset: (d.offset != 0.0).then(|| format_real(d.offset)),
                        })
                        .collect(),
                }
            })
            .collect(),
    }
}

fn type_definitions<M>(units: &[&Unit], vars: &[Variable<M>]) -> TypeDefinitions {
    let mut simple_type: Vec<SimpleType> = units
        .iter()
        .map(|u| SimpleType {
            name: u.quantity.into(),
            description: None,
            real: Some(SimpleReal {
                quantity: u.quantity.into(),
                unit: u.name.into(),
            }),
            enumeration: None,
        })
        .collect();
    let mut seen = BTreeSet::new();
    for v in vars {
        if let Kind::Integer {
            enumeration: Some(e),
            ..
        } = v.kind
        {
            if seen.insert(e.name) {
                simple_type.push(SimpleType {
                    name: e.name.into(),
                    description: None,
                    real: None,
                    enumeration: Some(SimpleEnumeration {
                        item: e
                            .items
                            .iter()
                            .map(|(name, value, description)| EnumerationItem {
                                name: (*name).into(),
                                value: *value,
                                description: (*description).into(),
                            })
                            .collect(),
                    }),
                });
            }
        }
    }
    TypeDefinitions { simple_type }
}

/// Everything but the GUID and the model structure.
fn description_without_guid<M: FmuModel>() -> FmiModelDescription {
    let vars = M::variables();
    let units = units_used(vars);
    let e = M::DEFAULT_EXPERIMENT;
    FmiModelDescription {
        fmi_version: "2.0",
        model_name: M::NAME.into(),
        guid: String::new(),
        description: M::DESCRIPTION.into(),
        author: M::PROVENANCE.author.into(),
        version: M::PROVENANCE.version.into(),
        license: M::PROVENANCE.license.into(),
        generation_tool: M::PROVENANCE.generation_tool.into(),
        variable_naming_convention: "flat",
        number_of_event_indicators: 0,
        co_simulation: CoSimulation {
            model_identifier: M::NAME.into(),
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
        },
        unit_definitions: unit_definitions(&units),
        type_definitions: type_definitions(&units, vars),
        log_categories: LogCategories {
            category: CATEGORIES
                .iter()
                .map(|(name, description)| Category {
                    name: (*name).into(),
                    description: (*description).into(),
                })
                .collect(),
        },
        default_experiment: DefaultExperimentXml {
            start_time: format_real(e.start_time),
            stop_time: format_real(e.stop_time),
            tolerance: format_real(e.tolerance),
            step_size: format_real(e.step_size),
        },
        model_variables: ModelVariables {
            scalar_variable: vars.iter().map(scalar_variable).collect(),
        },
        model_structure: ModelStructure::default(),
    }
}

/// The GUID the declaration implies: a name-based UUID of everything in
/// the model description but the GUID and the model structure, so it
/// changes exactly when a master's view of the variables changes. The
/// model carries it as the constant [`FmuModel::GUID`], written by the tool
/// that generates the model description; [`guid_is_current`] checks it.
pub fn guid<M: FmuModel>() -> String {
    let xml = schema::to_xml(&description_without_guid::<M>());
    format!(
        "{{{}}}",
        uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, xml.as_bytes())
    )
}

/// Whether the model's [`FmuModel::GUID`] constant is the one its
/// declaration implies.
pub fn guid_is_current<M: FmuModel>() -> bool {
    M::GUID == guid::<M>()
}

/// The complete modelDescription.xml text.
pub fn model_description_xml<M: FmuModel>() -> String {
    let mut md = description_without_guid::<M>();
    md.guid = guid::<M>();
    md.model_structure = structure::model_structure::<M>();
    schema::to_xml(&md)
}
