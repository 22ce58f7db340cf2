//! SystemStructure.ssd from a checked [`SystemSpec`]: connectors with kind,
//! type and unit, inline parameter values (ssv), connections, units,
//! enumerations and the default experiment with the master's step.

use std::collections::{BTreeMap, HashMap};

use anyhow::Result;

use super::ssd_schema as x;
use super::ssp::{ComponentSpec, ParameterValue, PortType, SystemSpec};
use actuator_fmus::fmi2::{Causality, Enumeration};
use actuator_fmus::units::Unit;
use fmi2_export::format_real;

impl SystemSpec {
    /// The SystemStructure.ssd text.
    pub fn ssd_xml(&self) -> Result<String> {
        self.check()?;
        let units = self.connector_units()?;
        let mut used_units = BTreeMap::new();
        let mut used_enums = BTreeMap::new();
        let components = self
            .components
            .iter()
            .map(|c| component_xml(c, &units, &mut used_units, &mut used_enums))
            .collect();
        let connections = self
            .connections
            .iter()
            .map(|(from, to)| {
                let (a, b) = (split(from), split(to));
                x::Connection {
                    start_element: a.0.into(),
                    start_connector: a.1.into(),
                    end_element: b.0.into(),
                    end_connector: b.1.into(),
                }
            })
            .collect();
        let ssd = x::Ssd {
            ns_ssc: x::NS_SSC,
            ns_ssd: x::NS_SSD,
            ns_ssv: x::NS_SSV,
            version: "1.0",
            name: self.name.into(),
            description: self.description.into(),
            generation_tool: format!("actuator-fmus {}", env!("CARGO_PKG_VERSION")),
            system: x::System {
                name: self.name.into(),
                description: self.description.into(),
                elements: x::Elements {
                    component: components,
                },
                connections: x::Connections {
                    connection: connections,
                },
            },
            enumerations: (!used_enums.is_empty()).then(|| x::Enumerations {
                enumeration: used_enums.values().map(|e| enumeration_xml(e)).collect(),
            }),
            units: units_xml(used_units.values().copied()),
            default_experiment: x::DefaultExperiment {
                start_time: format_real(0.0),
                stop_time: format_real(self.stop_time),
                annotations: x::Annotations {
                    annotation: x::Annotation {
                        kind: x::MASTER_ANNOTATION,
                        master: x::FixedStepMaster {
                            step_size: format_real(self.step_size),
                            description: "fixed-step master; actuator-fmus run uses this step unless --step is given",
                        },
                    },
                },
            },
        };
        Ok(x::to_xml(&ssd))
    }
}

fn split(path: &str) -> (&str, &str) {
    path.split_once('.').unwrap_or((path, ""))
}

fn component_xml(
    c: &ComponentSpec,
    units: &HashMap<String, Option<&'static Unit>>,
    used_units: &mut BTreeMap<&'static str, &'static Unit>,
    used_enums: &mut BTreeMap<&'static str, &'static Enumeration>,
) -> x::Component {
    // Inputs and outputs are the connectors; parameters are set by bindings.
    let connector = c
        .ports
        .iter()
        .filter(|p| matches!(p.causality, Causality::Input | Causality::Output))
        .map(|p| {
            let mut k = x::Connector {
                name: p.name.into(),
                kind: if p.causality == Causality::Input {
                    "input"
                } else {
                    "output"
                },
                real: None,
                integer: None,
                boolean: None,
                enumeration: None,
            };
            match p.ty {
                PortType::Real(_) => {
                    let u = units
                        .get(&format!("{}.{}", c.name, p.name))
                        .copied()
                        .flatten();
                    if let Some(u) = u {
                        used_units.insert(u.name, u);
                    }
                    k.real = Some(x::RealType {
                        unit: u.map(|u| u.name.into()),
                    });
                }
                PortType::Integer => k.integer = Some(x::Empty {}),
                PortType::Boolean => k.boolean = Some(x::Empty {}),
                PortType::Enumeration(e) => {
                    used_enums.insert(e.name, e);
                    k.enumeration = Some(x::EnumerationType {
                        name: e.name.into(),
                    });
                }
            }
            k
        })
        .collect();
    x::Component {
        name: c.name.into(),
        kind: "application/x-fmu-sharedlibrary",
        source: format!("resources/{}.fmu", c.fmu),
        connectors: x::Connectors { connector },
        parameter_bindings: (!c.parameters.is_empty()).then(|| parameter_bindings(c)),
    }
}

fn parameter_bindings(c: &ComponentSpec) -> x::ParameterBindings {
    let mut units = BTreeMap::new();
    let parameter = c
        .parameters
        .iter()
        .map(|(name, value)| {
            let mut p = x::Parameter {
                name: (*name).into(),
                ..Default::default()
            };
            let text = |v: String| Some(x::Value { value: v });
            match *value {
                ParameterValue::Real(v) => {
                    let unit = c
                        .ports
                        .iter()
                        .find(|p| p.name == *name)
                        .and_then(|p| match p.ty {
                            PortType::Real(u) => u,
                            _ => None,
                        });
                    if let Some(u) = unit {
                        units.insert(u.name, u);
                    }
                    p.real = Some(x::RealValue {
                        // Shortest text that reads back as the same f64.
                        value: format_real(v),
                        unit: unit.map(|u| u.name.into()),
                    });
                }
                ParameterValue::Integer(v) => p.integer = text(v.to_string()),
                ParameterValue::Boolean(v) => p.boolean = text(v.to_string()),
                ParameterValue::Enumeration(v) => p.enumeration = text(v.to_string()),
            }
            p
        })
        .collect();
    x::ParameterBindings {
        binding: x::ParameterBinding {
            values: x::ParameterValues {
                set: x::ParameterSet {
                    version: "1.0",
                    name: c.name.into(),
                    parameters: x::Parameters { parameter },
                    units: units_xml(units.values().copied()),
                },
            },
        },
    }
}

fn units_xml<'a>(units: impl Iterator<Item = &'a Unit>) -> Option<x::Units> {
    let unit: Vec<x::Unit> = units
        .map(|u| {
            let e = |i: usize| (u.exponents[i] != 0).then_some(u.exponents[i]);
            x::Unit {
                name: u.name.into(),
                base_unit: x::BaseUnit {
                    kg: e(0),
                    m: e(1),
                    s: e(2),
                    a: e(3),
                    k: e(4),
                    mol: e(5),
                    cd: e(6),
                    rad: e(7),
                },
            }
        })
        .collect();
    (!unit.is_empty()).then_some(x::Units { unit })
}

fn enumeration_xml(e: &Enumeration) -> x::Enumeration {
    x::Enumeration {
        name: e.name.into(),
        item: e
            .items
            .iter()
            .map(|(name, value, _)| x::Item {
                name: (*name).into(),
                value: *value,
            })
            .collect(),
    }
}
