//! SystemStructure.ssd from a checked [`SystemSpec`]: connectors with kind,
//! type and unit, inline parameter values (ssv), connections, units,
//! enumerations and the default experiment with the master's step; and the
//! same parameter values as one stand-alone SSV parameter set.
//!
//! Written so that every master we know loads the file unchanged (each
//! choice keeps the meaning of the plain SSP 1.0 construct it replaces):
//!
//! * Enumeration parameter values are written as `ssv:Integer` with the
//!   item's value (its name in the parameter's description): FMI 2.0 sets
//!   an enumeration through fmi2SetInteger with that value, so a master
//!   that sets it does exactly what `ssv:Enumeration` asks; libcosim's SSP
//!   parser aborts the process on `ssv:Enumeration` (and on
//!   `ssc:Enumeration` connectors). libcosim ignores FMI 2.0 enumeration
//!   variables altogether (it warns and skips the binding), so in libcosim
//!   an enumeration keeps its start value: our systems bind enumerations
//!   to their start values only.
//! * The step is an `osp:FixedStepAlgorithm` annotation of the default
//!   experiment, where libcosim reads it (our runner reads it too).
//! * Each component's ParameterSet carries the system's name, and binds
//!   only values that differ from the FMU's start value (some loaders
//!   apply parameter sets by name, one at a time).
//! * Controllers' copies of plant parameters are listed in an
//!   [`x::COPIES_ANNOTATION`] annotation of the root (see there).
//! * Connectors are the outputs and the connected inputs: fmpy's
//!   `simulate_ssp` wires an unconnected input connector to the previous
//!   connector's source (its connection lookup keeps the last match), so a
//!   declared but unconnected input would be driven there. An unconnected
//!   input keeps its start value, or a parameter binding's, either way.

use std::collections::{BTreeMap, HashMap, HashSet};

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
        let connected: HashSet<&str> = self.connections.iter().map(|(_, to)| *to).collect();
        let components = self
            .components
            .iter()
            .map(|c| {
                component_xml(
                    self.name,
                    c,
                    &units,
                    &connected,
                    &mut used_units,
                    &mut used_enums,
                )
            })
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
        let ties = self.ties()?;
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
                        kind: x::OSP_ANNOTATION,
                        ns_osp: x::NS_OSP,
                        algorithm: x::Algorithm {
                            fixed_step: x::FixedStepAlgorithm {
                                base_step_size: format_real(self.step_size),
                            },
                        },
                    },
                },
            },
            annotations: (!ties.is_empty()).then(|| x::SystemAnnotations {
                annotation: x::CopiesAnnotation {
                    kind: x::COPIES_ANNOTATION,
                    ns: x::NS_COPIES,
                    copies: x::ParameterCopies {
                        tie: ties
                            .into_iter()
                            .map(|t| x::Tie {
                                parameter: t.parameter,
                                copy: t.copy,
                            })
                            .collect(),
                    },
                },
            }),
        };
        Ok(x::to_xml(&ssd))
    }

    /// Every component's parameter values as one SSV parameter set, named
    /// component.variable (the archive's resources/parameters.ssv).
    pub fn ssv_xml(&self) -> Result<String> {
        self.check()?;
        let mut units = BTreeMap::new();
        let parameter = self
            .components
            .iter()
            .flat_map(|c| {
                c.parameters
                    .iter()
                    .map(|(name, value)| parameter_xml(c, name, value, true, &mut units))
                    .collect::<Vec<_>>()
            })
            .collect();
        let ssv = x::SsvFile {
            ns_ssc: x::NS_SSC,
            ns_ssv: x::NS_SSV,
            version: "1.0",
            name: self.name.into(),
            description: format!(
                "Parameter values of {} (the same as its inline parameter bindings), named component.variable",
                self.name
            ),
            generation_tool: format!("actuator-fmus {}", env!("CARGO_PKG_VERSION")),
            parameters: x::Parameters { parameter },
            units: units_xml(units.values().copied()),
        };
        Ok(x::to_xml(&ssv))
    }
}

fn split(path: &str) -> (&str, &str) {
    path.split_once('.').unwrap_or((path, ""))
}

fn component_xml(
    system: &str,
    c: &ComponentSpec,
    units: &HashMap<String, Option<&'static Unit>>,
    connected: &HashSet<&str>,
    used_units: &mut BTreeMap<&'static str, &'static Unit>,
    used_enums: &mut BTreeMap<&'static str, &'static Enumeration>,
) -> x::Component {
    // Outputs and connected inputs are the connectors; parameters are set
    // by bindings.
    let connector = c
        .ports
        .iter()
        .filter(|p| match p.causality {
            Causality::Output => true,
            Causality::Input => connected.contains(format!("{}.{}", c.name, p.name).as_str()),
            _ => false,
        })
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
        parameter_bindings: (!c.parameters.is_empty()).then(|| parameter_bindings(system, c)),
    }
}

/// One parameter value; `qualified`: named component.variable (SSV file).
fn parameter_xml(
    c: &ComponentSpec,
    name: &str,
    value: &ParameterValue,
    qualified: bool,
    units: &mut BTreeMap<&'static str, &'static Unit>,
) -> x::Parameter {
    let port = c.ports.iter().find(|p| p.name == name);
    let mut p = x::Parameter {
        name: if qualified {
            format!("{}.{name}", c.name)
        } else {
            name.into()
        },
        ..Default::default()
    };
    let text = |v: String| Some(x::Value { value: v });
    match *value {
        ParameterValue::Real(v) => {
            let unit = port.and_then(|p| match p.ty {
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
        ParameterValue::Enumeration(item) => {
            // The item's value, as fmi2SetInteger takes it (see the module doc).
            let e = port.and_then(|p| match p.ty {
                PortType::Enumeration(e) => Some(e),
                _ => None,
            });
            let found = e.and_then(|e| e.items.iter().find(|i| i.0 == item).map(|i| (e, i.1)));
            if let Some((e, v)) = found {
                p.integer = text(v.to_string());
                p.description = Some(format!("{} item {item}", e.name));
            }
        }
    }
    p
}

/// The component's bindings as a parameter set named after the system:
/// one name for the whole system, as loaders that apply sets by name
/// expect (they then apply every component's part of it).
fn parameter_bindings(system: &str, c: &ComponentSpec) -> x::ParameterBindings {
    let mut units = BTreeMap::new();
    let parameter = c
        .parameters
        .iter()
        .map(|(name, value)| parameter_xml(c, name, value, false, &mut units))
        .collect();
    x::ParameterBindings {
        binding: x::ParameterBinding {
            values: x::ParameterValues {
                set: x::ParameterSet {
                    version: "1.0",
                    name: system.into(),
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
