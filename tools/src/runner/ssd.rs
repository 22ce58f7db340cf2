//! Reading SystemStructure.ssd (SSP 1.0) with quick-xml: components with
//! their FMU source, connectors, inline parameter values, connections, and
//! the default experiment. What the runner cannot honour (nested systems,
//! external parameter files, system-level connectors) is refused by name
//! rather than ignored.

use crate::packaging::ssp::{COPIES_ANNOTATION, MASTER_ANNOTATION, OSP_ANNOTATION};
use anyhow::{bail, Context, Result};
use serde::Deserialize;

/// A parameter value as SSV writes it.
#[derive(Debug, Clone, PartialEq)]
pub enum SsvValue {
    Real(f64, Option<String>),
    Integer(i32),
    Boolean(bool),
    Enumeration(String),
}

#[derive(Debug, Clone)]
pub struct ConnectorDecl {
    pub name: String,
    pub kind: String,
    /// Unit of a Real connector (None: no unit given).
    pub unit: Option<String>,
}

#[derive(Debug, Clone)]
pub struct ComponentDecl {
    pub name: String,
    pub source: String,
    pub connectors: Vec<ConnectorDecl>,
    pub parameters: Vec<(String, SsvValue)>,
}

#[derive(Debug, Clone)]
pub struct ConnectionDecl {
    pub from: (String, String),
    pub to: (String, String),
}

#[derive(Debug, Clone)]
pub struct SystemDecl {
    pub name: String,
    pub components: Vec<ComponentDecl>,
    pub connections: Vec<ConnectionDecl>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    /// From the default experiment's osp:FixedStepAlgorithm baseStepSize
    /// (or the FixedStepMaster annotation of earlier files), if present.
    pub step_size: Option<f64>,
    /// Tied parameters of our ParameterCopies annotation: (the plant's
    /// "component.variable", the controller's copy).
    pub ties: Vec<(String, String)>,
}

pub fn parse(xml: &str) -> Result<SystemDecl> {
    let ssd: Ssd = quick_xml::de::from_str(xml).context("cannot read SystemStructure.ssd")?;
    let system = ssd.system;
    let elements = system.elements.unwrap_or_default();
    if !elements.system.is_empty() {
        bail!("nested systems are not supported");
    }
    let mut components = Vec::new();
    for c in elements.component {
        if c.kind
            .as_deref()
            .is_some_and(|k| k != "application/x-fmu-sharedlibrary")
        {
            bail!("component {}: type {:?} is not an FMU", c.name, c.kind);
        }
        let mut parameters = Vec::new();
        for b in c.parameter_bindings.map(|b| b.binding).unwrap_or_default() {
            if let Some(src) = b.source {
                bail!(
                    "component {}: parameter file {src} is not supported (only inline values)",
                    c.name
                );
            }
            if b.prefix.as_deref().is_some_and(|p| !p.is_empty()) {
                bail!(
                    "component {}: parameter binding prefixes are not supported",
                    c.name
                );
            }
            for set in b.values.map(|v| v.set).unwrap_or_default() {
                for p in set.parameters.parameter {
                    let value = p
                        .value()
                        .with_context(|| format!("component {}: parameter {}", c.name, p.name))?;
                    parameters.push((p.name, value));
                }
            }
        }
        let connectors = c
            .connectors
            .map(|k| k.connector)
            .unwrap_or_default()
            .into_iter()
            .map(|k| ConnectorDecl {
                name: k.name,
                kind: k.kind,
                unit: k.real.and_then(|r| r.unit),
            })
            .collect();
        components.push(ComponentDecl {
            name: c.name,
            source: c.source,
            connectors,
            parameters,
        });
    }
    let mut connections = Vec::new();
    for c in system.connections.map(|c| c.connection).unwrap_or_default() {
        let (Some(a), Some(b)) = (c.start_element, c.end_element) else {
            bail!(
                "connection {} -> {}: connections to the system's own connectors are not supported",
                c.start_connector,
                c.end_connector
            );
        };
        connections.push(ConnectionDecl {
            from: (a, c.start_connector),
            to: (b, c.end_connector),
        });
    }
    let experiment = ssd.default_experiment;
    let annotations = || {
        experiment
            .as_ref()
            .and_then(|e| e.annotations.as_ref())
            .into_iter()
            .flat_map(|a| &a.annotation)
    };
    let step_size = annotations()
        .filter(|a| a.kind == OSP_ANNOTATION)
        .find_map(|a| a.algorithm.as_ref()?.fixed_step.as_ref()?.base_step_size)
        .or_else(|| {
            annotations()
                .filter(|a| a.kind == MASTER_ANNOTATION)
                .find_map(|a| a.master.as_ref()?.step_size)
        });
    let ties = ssd
        .annotations
        .iter()
        .flat_map(|a| &a.annotation)
        .filter(|a| a.kind == COPIES_ANNOTATION)
        .flat_map(|a| &a.copies)
        .flat_map(|c| &c.tie)
        .map(|t| (t.parameter.clone(), t.copy.clone()))
        .collect();
    Ok(SystemDecl {
        ties,
        name: ssd.name,
        components,
        connections,
        start_time: experiment.as_ref().and_then(|e| e.start_time),
        stop_time: experiment.as_ref().and_then(|e| e.stop_time),
        step_size,
    })
}

#[derive(Deserialize)]
struct Ssd {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "System")]
    system: System,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: Option<DefaultExperiment>,
    #[serde(rename = "Annotations")]
    annotations: Option<Annotations>,
}

#[derive(Deserialize)]
struct System {
    #[serde(rename = "Elements")]
    elements: Option<Elements>,
    #[serde(rename = "Connections")]
    connections: Option<Connections>,
}

#[derive(Deserialize, Default)]
struct Elements {
    #[serde(rename = "Component", default)]
    component: Vec<Component>,
    #[serde(rename = "System", default)]
    system: Vec<Ignored>,
}

#[derive(Deserialize)]
struct Ignored {}

#[derive(Deserialize)]
struct Component {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@type")]
    kind: Option<String>,
    #[serde(rename = "@source")]
    source: String,
    #[serde(rename = "Connectors")]
    connectors: Option<Connectors>,
    #[serde(rename = "ParameterBindings")]
    parameter_bindings: Option<ParameterBindings>,
}

#[derive(Deserialize)]
struct Connectors {
    #[serde(rename = "Connector", default)]
    connector: Vec<Connector>,
}

#[derive(Deserialize)]
struct Connector {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@kind")]
    kind: String,
    #[serde(rename = "Real")]
    real: Option<UnitAttr>,
}

#[derive(Deserialize)]
struct UnitAttr {
    #[serde(rename = "@unit")]
    unit: Option<String>,
}

#[derive(Deserialize)]
struct ParameterBindings {
    #[serde(rename = "ParameterBinding", default)]
    binding: Vec<ParameterBinding>,
}

#[derive(Deserialize)]
struct ParameterBinding {
    #[serde(rename = "@source")]
    source: Option<String>,
    #[serde(rename = "@prefix")]
    prefix: Option<String>,
    #[serde(rename = "ParameterValues")]
    values: Option<ParameterValues>,
}

#[derive(Deserialize)]
struct ParameterValues {
    #[serde(rename = "ParameterSet", default)]
    set: Vec<ParameterSet>,
}

#[derive(Deserialize)]
struct ParameterSet {
    #[serde(rename = "Parameters")]
    parameters: Parameters,
}

#[derive(Deserialize)]
struct Parameters {
    #[serde(rename = "Parameter", default)]
    parameter: Vec<Parameter>,
}

#[derive(Deserialize)]
struct Parameter {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "Real")]
    real: Option<ValueAttr>,
    #[serde(rename = "Integer")]
    integer: Option<ValueAttr>,
    #[serde(rename = "Boolean")]
    boolean: Option<ValueAttr>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<ValueAttr>,
}

impl Parameter {
    fn value(&self) -> Result<SsvValue> {
        let bad = |v: &str, ty: &str| anyhow::anyhow!("{v:?} is not a valid {ty}");
        if let Some(r) = &self.real {
            let v: f64 = r.value.trim().parse().map_err(|_| bad(&r.value, "Real"))?;
            return Ok(SsvValue::Real(v, r.unit.clone()));
        }
        if let Some(i) = &self.integer {
            let v = i
                .value
                .trim()
                .parse()
                .map_err(|_| bad(&i.value, "Integer"))?;
            return Ok(SsvValue::Integer(v));
        }
        if let Some(b) = &self.boolean {
            return match b.value.trim() {
                "true" | "1" => Ok(SsvValue::Boolean(true)),
                "false" | "0" => Ok(SsvValue::Boolean(false)),
                other => Err(bad(other, "Boolean")),
            };
        }
        if let Some(e) = &self.enumeration {
            return Ok(SsvValue::Enumeration(e.value.trim().to_string()));
        }
        bail!(
            "no Real, Integer, Boolean or Enumeration value (String and Binary are not supported)"
        )
    }
}

#[derive(Deserialize)]
struct ValueAttr {
    #[serde(rename = "@value")]
    value: String,
    #[serde(rename = "@unit")]
    unit: Option<String>,
}

#[derive(Deserialize)]
struct Connections {
    #[serde(rename = "Connection", default)]
    connection: Vec<Connection>,
}

#[derive(Deserialize)]
struct Connection {
    #[serde(rename = "@startElement")]
    start_element: Option<String>,
    #[serde(rename = "@startConnector")]
    start_connector: String,
    #[serde(rename = "@endElement")]
    end_element: Option<String>,
    #[serde(rename = "@endConnector")]
    end_connector: String,
}

#[derive(Deserialize)]
struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: Option<f64>,
    #[serde(rename = "@stopTime")]
    stop_time: Option<f64>,
    #[serde(rename = "Annotations")]
    annotations: Option<Annotations>,
}

#[derive(Deserialize)]
struct Annotations {
    #[serde(rename = "Annotation", default)]
    annotation: Vec<Annotation>,
}

#[derive(Deserialize)]
struct Annotation {
    #[serde(rename = "@type")]
    kind: String,
    #[serde(rename = "FixedStepMaster")]
    master: Option<FixedStepMaster>,
    #[serde(rename = "Algorithm")]
    algorithm: Option<Algorithm>,
    #[serde(rename = "ParameterCopies")]
    copies: Option<ParameterCopies>,
}

#[derive(Deserialize)]
struct ParameterCopies {
    #[serde(rename = "Tie", default)]
    tie: Vec<TieAttrs>,
}

#[derive(Deserialize)]
struct TieAttrs {
    #[serde(rename = "@parameter")]
    parameter: String,
    #[serde(rename = "@copy")]
    copy: String,
}

#[derive(Deserialize)]
struct Algorithm {
    #[serde(rename = "FixedStepAlgorithm")]
    fixed_step: Option<FixedStepAlgorithm>,
}

#[derive(Deserialize)]
struct FixedStepAlgorithm {
    #[serde(rename = "@baseStepSize")]
    base_step_size: Option<f64>,
}

#[derive(Deserialize)]
struct FixedStepMaster {
    #[serde(rename = "@stepSize")]
    step_size: Option<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_what_packaging_writes() {
        let xml = crate::packaging::systems::sea_impedance_loop()
            .ssd_xml()
            .unwrap();
        let s = parse(&xml).unwrap();
        assert_eq!(s.name, "SeaImpedanceLoop");
        let names: Vec<_> = s.components.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["reference", "ctrl", "plant"]);
        assert_eq!(s.components[0].source, "resources/ReferenceSignal.fmu");
        // Only values that differ from the start values are bound.
        assert_eq!(
            s.components[0].parameters[0],
            ("amplitude".to_string(), SsvValue::Real(0.1, None))
        );
        assert!(s.components[1].parameters.is_empty());
        // The controller's SEA model is tied to the plant's.
        assert!(s.ties.contains(&(
            "plant.spring_stiffness".into(),
            "ctrl.spring_stiffness".into()
        )));
        assert_eq!(s.components[0].connectors[0].unit.as_deref(), Some("rad"));
        assert_eq!(s.connections.len(), 4);
        assert_eq!(s.stop_time, Some(0.5));
        assert_eq!(s.step_size, Some(1e-4));
        // Only connected inputs are connectors.
        let ctrl: Vec<_> = s.components[1]
            .connectors
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        assert!(ctrl.contains(&"joint_angle_reference") && ctrl.contains(&"motor_current"));
        let plant: Vec<_> = s.components[2]
            .connectors
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        assert!(!plant.contains(&"external_torque") && plant.contains(&"motor_current"));
    }

    #[test]
    fn reads_the_step_of_earlier_files() {
        let xml = crate::packaging::systems::sea_impedance_loop()
            .ssd_xml()
            .unwrap();
        let start = xml.find("<ssc:Annotation").unwrap();
        let end = xml.find("</ssd:Annotations>").unwrap();
        let old = format!(
            "{}<ssc:Annotation type=\"{MASTER_ANNOTATION}\"><FixedStepMaster stepSize=\"2e-4\"/></ssc:Annotation>{}",
            &xml[..start],
            &xml[end..]
        );
        assert_eq!(parse(&old).unwrap().step_size, Some(2e-4));
    }
}
