//! What the runner needs from an FMU's modelDescription.xml: variables with
//! their type, causality, unit and enumeration items, and the default
//! experiment; and, for `actuator-fmus info`, the rest a user reads
//! ([`Details`]: header, display units, start, min/max, descriptions).
//! Read with quick-xml here because the importer's schema leaves out Real
//! units and enumeration items.

use anyhow::{Context, Result};
use serde::Deserialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

#[derive(Debug, Clone)]
pub struct VarInfo {
    pub name: String,
    pub vr: u32,
    /// FMI 2.0 causality text: parameter, input, output, ...
    pub causality: String,
    pub variability: String,
    pub ty: VarType,
    /// Real unit, from the variable or its declared type.
    pub unit: Option<String>,
    /// The display units the unit's definition declares (values may be
    /// given in them, see `units`).
    pub display_units: Vec<DisplayUnit>,
    /// Enumeration items (name, value).
    pub items: Vec<(String, i32)>,
}

impl VarInfo {
    /// "a Real output [rad]", for messages.
    pub fn describe(&self) -> String {
        let unit = self
            .unit
            .as_ref()
            .map(|u| format!(" [{u}]"))
            .unwrap_or_default();
        let ty = format!("{:?}", self.ty);
        let article = if ty.starts_with(['E', 'I']) {
            "an"
        } else {
            "a"
        };
        format!("{article} {ty} {}{unit}", self.causality)
    }
}

/// A UnitDefinitions display unit: `display = factor * value + offset`,
/// kept as the file's decimal texts so that conversions are exact.
#[derive(Debug, Clone, PartialEq)]
pub struct DisplayUnit {
    pub name: String,
    pub factor: String,
    pub offset: String,
}

#[derive(Debug, Clone, Copy, Default)]
pub struct Experiment {
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
}

#[derive(Debug, Clone)]
pub struct ModelInfo {
    pub model_name: String,
    pub vars: Vec<VarInfo>,
    pub experiment: Experiment,
    /// CoSimulation canGetAndSetFMUstate: instances can save and restore
    /// their state (sweeps keep initialised states for reuse).
    pub can_get_and_set_state: bool,
    /// CoSimulation canSerializeFMUstate: a saved state can be copied out
    /// as bytes and loaded into another instance (sweep threads share
    /// initialised states this way).
    pub can_serialize_state: bool,
}

impl ModelInfo {
    pub fn var(&self, name: &str) -> Option<&VarInfo> {
        self.vars.iter().find(|v| v.name == name)
    }

    pub fn parse(xml: &str) -> Result<Self> {
        Ok(Self::parse_with_details(xml)?.0)
    }

    /// The runner's view and, in the same order of variables, what `info`
    /// shows besides.
    pub fn parse_with_details(xml: &str) -> Result<(Self, Details)> {
        let md: Md = quick_xml::de::from_str(xml).context("cannot read modelDescription.xml")?;
        let details = Details::of(&md);
        let types = md
            .type_definitions
            .map(|t| t.simple_type)
            .unwrap_or_default();
        let units = md.unit_definitions.map(|u| u.unit).unwrap_or_default();
        let display_units = |unit: &Option<String>| -> Vec<DisplayUnit> {
            let Some(def) = unit
                .as_ref()
                .and_then(|u| units.iter().find(|d| &d.name == u))
            else {
                return Vec::new();
            };
            def.display_unit
                .iter()
                .map(|d| DisplayUnit {
                    name: d.name.clone(),
                    factor: d.factor.clone().unwrap_or_else(|| "1".into()),
                    offset: d.offset.clone().unwrap_or_else(|| "0".into()),
                })
                .collect()
        };
        let simple = |name: &Option<String>| {
            name.as_ref()
                .and_then(|n| types.iter().find(|t| &t.name == n))
        };
        let vars = md
            .model_variables
            .scalar_variable
            .into_iter()
            .map(|sv| {
                let (ty, unit, items) = if let Some(r) = &sv.real {
                    let unit = r.unit.clone().or_else(|| {
                        simple(&r.declared_type).and_then(|t| t.real.as_ref()?.unit.clone())
                    });
                    (VarType::Real, unit, Vec::new())
                } else if let Some(e) = &sv.enumeration {
                    let items = simple(&e.declared_type)
                        .and_then(|t| t.enumeration.as_ref())
                        .map(|e| e.item.iter().map(|i| (i.name.clone(), i.value)).collect())
                        .unwrap_or_default();
                    (VarType::Enumeration, None, items)
                } else if sv.integer.is_some() {
                    (VarType::Integer, None, Vec::new())
                } else if sv.boolean.is_some() {
                    (VarType::Boolean, None, Vec::new())
                } else {
                    (VarType::String, None, Vec::new())
                };
                let unit = unit.filter(|u| !u.is_empty());
                VarInfo {
                    name: sv.name,
                    vr: sv.value_reference,
                    causality: sv.causality.unwrap_or_else(|| "local".into()),
                    variability: sv.variability.unwrap_or_else(|| "continuous".into()),
                    ty,
                    display_units: display_units(&unit),
                    unit,
                    items,
                }
            })
            .collect();
        let experiment = md
            .default_experiment
            .map(|e| Experiment {
                start: e.start_time,
                stop: e.stop_time,
                step: e.step_size,
            })
            .unwrap_or_default();
        let flag = |v: Option<String>| v.is_some_and(|v| v == "true" || v == "1");
        let (get_and_set, serialize) = md
            .co_simulation
            .map(|c| (c.can_get_and_set_state, c.can_serialize_state))
            .unwrap_or_default();
        let info = ModelInfo {
            model_name: md.model_name,
            vars,
            experiment,
            can_get_and_set_state: flag(get_and_set),
            can_serialize_state: flag(serialize),
        };
        Ok((info, details))
    }
}

/// What `actuator-fmus info` shows of an FMU beyond [`ModelInfo`]:
/// attribute values as the file writes them.
#[derive(Debug, Clone, Default)]
pub struct Details {
    /// Empty when the file gives none.
    pub fmi_version: String,
    pub guid: Option<String>,
    pub description: Option<String>,
    pub author: Option<String>,
    pub version: Option<String>,
    pub license: Option<String>,
    pub generation_tool: Option<String>,
    pub generation_date_and_time: Option<String>,
    /// "CoSimulation", "ModelExchange": the interfaces the file declares.
    pub interfaces: Vec<String>,
    pub tolerance: Option<f64>,
    pub units: Vec<UnitDef>,
    /// One per variable, in the order of [`ModelInfo::vars`].
    pub vars: Vec<VarDetails>,
}

#[derive(Debug, Clone, Default)]
pub struct UnitDef {
    pub name: String,
    /// (name, factor, offset): display = factor * value + offset.
    pub display_units: Vec<(String, f64, f64)>,
}

/// A variable's attributes as written, its declared type's filling in
/// what the variable leaves out (FMI 2.0 section 2.2.7).
#[derive(Debug, Clone, Default)]
pub struct VarDetails {
    pub description: Option<String>,
    pub initial: Option<String>,
    pub declared_type: Option<String>,
    pub quantity: Option<String>,
    pub display_unit: Option<String>,
    pub start: Option<String>,
    pub min: Option<String>,
    pub max: Option<String>,
    pub nominal: Option<String>,
    /// Enumeration items' descriptions, in the order of [`VarInfo::items`].
    pub item_descriptions: Vec<Option<String>>,
}

impl Details {
    fn of(md: &Md) -> Details {
        let types: &[SimpleType] = md.type_definitions.as_ref().map_or(&[], |t| &t.simple_type);
        let vars = md
            .model_variables
            .scalar_variable
            .iter()
            .map(|sv| {
                let own = sv.attrs();
                let ty = own
                    .and_then(|a| a.declared_type.as_ref())
                    .and_then(|n| types.iter().find(|t| &t.name == n));
                let inherited = ty.and_then(|t| t.real.as_ref().or(t.integer.as_ref()));
                let pick = |f: fn(&Attrs) -> &Option<String>| {
                    own.and_then(|a| f(a).clone())
                        .or_else(|| inherited.and_then(|a| f(a).clone()))
                };
                VarDetails {
                    description: sv.description.clone(),
                    initial: sv.initial.clone(),
                    declared_type: own.and_then(|a| a.declared_type.clone()),
                    quantity: pick(|a| &a.quantity)
                        .or_else(|| ty.and_then(|t| t.enumeration.as_ref()?.quantity.clone())),
                    display_unit: pick(|a| &a.display_unit),
                    start: own.and_then(|a| a.start.clone()),
                    min: pick(|a| &a.min),
                    max: pick(|a| &a.max),
                    nominal: pick(|a| &a.nominal),
                    item_descriptions: ty
                        .and_then(|t| t.enumeration.as_ref())
                        .map(|e| e.item.iter().map(|i| i.description.clone()).collect())
                        .unwrap_or_default(),
                }
            })
            .collect();
        let units = md
            .unit_definitions
            .as_ref()
            .map(|u| {
                u.unit
                    .iter()
                    .map(|u| UnitDef {
                        name: u.name.clone(),
                        display_units: u
                            .display_unit
                            .iter()
                            .map(|d| {
                                let number = |t: &Option<String>, default: f64| {
                                    t.as_deref()
                                        .and_then(|t| t.trim().parse().ok())
                                        .unwrap_or(default)
                                };
                                (
                                    d.name.clone(),
                                    number(&d.factor, 1.0),
                                    number(&d.offset, 0.0),
                                )
                            })
                            .collect(),
                    })
                    .collect()
            })
            .unwrap_or_default();
        let mut interfaces = Vec::new();
        if md.co_simulation.is_some() {
            interfaces.push("CoSimulation".to_string());
        }
        if md.model_exchange.is_some() {
            interfaces.push("ModelExchange".to_string());
        }
        Details {
            fmi_version: md.fmi_version.clone().unwrap_or_default(),
            guid: md.guid.clone(),
            description: md.description.clone(),
            author: md.author.clone(),
            version: md.version.clone(),
            license: md.license.clone(),
            generation_tool: md.generation_tool.clone(),
            generation_date_and_time: md.generation_date_and_time.clone(),
            interfaces,
            tolerance: md.default_experiment.as_ref().and_then(|e| e.tolerance),
            units,
            vars,
        }
    }

    /// The unit's display units, if the file defines the unit.
    pub fn display_units(&self, unit: &str) -> &[(String, f64, f64)] {
        self.units
            .iter()
            .find(|u| u.name == unit)
            .map_or(&[], |u| &u.display_units)
    }
}

#[derive(Deserialize)]
struct Md {
    #[serde(rename = "@fmiVersion")]
    fmi_version: Option<String>,
    #[serde(rename = "@modelName")]
    model_name: String,
    #[serde(rename = "@guid")]
    guid: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@author")]
    author: Option<String>,
    #[serde(rename = "@version")]
    version: Option<String>,
    #[serde(rename = "@license")]
    license: Option<String>,
    #[serde(rename = "@generationTool")]
    generation_tool: Option<String>,
    #[serde(rename = "@generationDateAndTime")]
    generation_date_and_time: Option<String>,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: Option<UnitDefinitions>,
    #[serde(rename = "TypeDefinitions")]
    type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: Option<DefaultExperiment>,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
    #[serde(rename = "CoSimulation")]
    co_simulation: Option<CoSimulationAttrs>,
    #[serde(rename = "ModelExchange")]
    model_exchange: Option<Ignored>,
}

#[derive(Deserialize)]
struct CoSimulationAttrs {
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_state: Option<String>,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_state: Option<String>,
}

#[derive(Deserialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    unit: Vec<UnitXml>,
}

#[derive(Deserialize)]
struct UnitXml {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "DisplayUnit", default)]
    display_unit: Vec<DisplayUnitAttrs>,
}

#[derive(Deserialize)]
struct DisplayUnitAttrs {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@factor")]
    factor: Option<String>,
    #[serde(rename = "@offset")]
    offset: Option<String>,
}

#[derive(Deserialize)]
struct TypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    simple_type: Vec<SimpleType>,
}

#[derive(Deserialize)]
struct SimpleType {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "Real")]
    real: Option<Attrs>,
    #[serde(rename = "Integer")]
    integer: Option<Attrs>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<Items>,
}

#[derive(Deserialize)]
struct Items {
    #[serde(rename = "@quantity")]
    quantity: Option<String>,
    #[serde(rename = "Item", default)]
    item: Vec<Item>,
}

#[derive(Deserialize)]
struct Item {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@value")]
    value: i32,
    #[serde(rename = "@description")]
    description: Option<String>,
}

#[derive(Deserialize)]
struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: Option<f64>,
    #[serde(rename = "@stopTime")]
    stop_time: Option<f64>,
    #[serde(rename = "@stepSize")]
    step_size: Option<f64>,
    #[serde(rename = "@tolerance")]
    tolerance: Option<f64>,
}

#[derive(Deserialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    scalar_variable: Vec<ScalarVariable>,
}

#[derive(Deserialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@causality")]
    causality: Option<String>,
    #[serde(rename = "@variability")]
    variability: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "Real")]
    real: Option<Attrs>,
    #[serde(rename = "Integer")]
    integer: Option<Attrs>,
    #[serde(rename = "Boolean")]
    boolean: Option<Attrs>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<Attrs>,
    #[serde(rename = "String")]
    string: Option<Attrs>,
}

impl ScalarVariable {
    fn attrs(&self) -> Option<&Attrs> {
        self.real
            .as_ref()
            .or(self.integer.as_ref())
            .or(self.boolean.as_ref())
            .or(self.enumeration.as_ref())
            .or(self.string.as_ref())
    }
}

/// The type element's attributes, of a variable or a SimpleType (those
/// that do not apply to a type are absent).
#[derive(Deserialize)]
struct Attrs {
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
    #[serde(rename = "@quantity")]
    quantity: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit")]
    display_unit: Option<String>,
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
    #[serde(rename = "@nominal")]
    nominal: Option<String>,
}

#[derive(Deserialize)]
struct Ignored {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_units_through_declared_types_and_enumeration_items() {
        let xml = fmi2_export::model_description::model_description_xml::<
            actuator_fmus::models::ReferenceSignal,
        >();
        let md = ModelInfo::parse(&xml).unwrap();
        assert_eq!(md.model_name, "ReferenceSignal");
        let shape = md.var("shape").unwrap();
        assert_eq!(shape.ty, VarType::Enumeration);
        assert_eq!(shape.items[4], ("impulse".to_string(), 5));
        assert_eq!(md.var("start_time").unwrap().unit.as_deref(), Some("s"));
        assert_eq!(md.var("signal").unwrap().unit, None);
        let ms = &md.var("start_time").unwrap().display_units;
        assert!(
            ms.iter().any(|d| d.name == "ms" && d.factor == "1000"),
            "{ms:?}"
        );
        assert_eq!(md.var("signal").unwrap().causality, "output");
        assert_eq!(md.experiment.step, Some(1e-4));
        assert!(md.can_get_and_set_state);
        assert!(md.can_serialize_state);
    }
}
