//! The subset of the SSP 1.0 SystemStructure.ssd schema we write, as serde
//! types (element order follows SystemStructureDescription.xsd).

use serde::Serialize;

pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// The Open Simulation Platform's annotations: libcosim takes the master's
/// step from `osp:Algorithm/osp:FixedStepAlgorithm@baseStepSize` of the
/// DefaultExperiment (SSP 1.0 has no element for it).
pub const OSP_ANNOTATION: &str = "com.opensimulationplatform";
pub const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// The annotation type earlier versions of this project wrote the step in
/// (`<FixedStepMaster stepSize=...>`); still read by the runner.
pub const MASTER_ANNOTATION: &str = "actuator_fmus.FixedStepMaster";

/// Our annotation of the system's tied parameters: each
/// `<Tie parameter="plant.x" copy="ctrl.x"/>` says that the controller's
/// `x` is its model of the plant's `x`. SSP 1.0 would connect both to a
/// system-level parameter connector, which neither fmpy's simulate_ssp nor
/// libcosim's loader reads; an annotation of a type they do not know
/// leaves the file loading in both, with the values bound as before.
pub const COPIES_ANNOTATION: &str = "actuator_fmus.ParameterCopies";
/// The namespace of its elements (the SSD schema takes an annotation's
/// content from other namespaces only).
pub const NS_COPIES: &str = "urn:actuator-fmus:ssp:parameter-copies";

/// Where the archive carries the system's parameter values as one SSV
/// parameter set (names component.variable), for masters that take a
/// parameter set rather than the inline bindings (fmpy's simulate_ssp).
pub const SSV_PATH: &str = "resources/parameters.ssv";

#[derive(Serialize)]
#[serde(rename = "ssd:SystemStructureDescription")]
pub struct Ssd {
    #[serde(rename = "@xmlns:ssc")]
    pub ns_ssc: &'static str,
    #[serde(rename = "@xmlns:ssd")]
    pub ns_ssd: &'static str,
    #[serde(rename = "@xmlns:ssv")]
    pub ns_ssv: &'static str,
    #[serde(rename = "@version")]
    pub version: &'static str,
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description")]
    pub description: String,
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    #[serde(rename = "ssd:System")]
    pub system: System,
    #[serde(rename = "ssd:Enumerations", skip_serializing_if = "Option::is_none")]
    pub enumerations: Option<Enumerations>,
    #[serde(rename = "ssd:Units", skip_serializing_if = "Option::is_none")]
    pub units: Option<Units>,
    #[serde(rename = "ssd:DefaultExperiment")]
    pub default_experiment: DefaultExperiment,
    #[serde(rename = "ssd:Annotations", skip_serializing_if = "Option::is_none")]
    pub annotations: Option<SystemAnnotations>,
}

#[derive(Serialize)]
pub struct SystemAnnotations {
    #[serde(rename = "ssc:Annotation")]
    pub annotation: CopiesAnnotation,
}

#[derive(Serialize)]
pub struct CopiesAnnotation {
    #[serde(rename = "@type")]
    pub kind: &'static str,
    #[serde(rename = "@xmlns:copies")]
    pub ns: &'static str,
    /// One element: the SSD schema allows one child per annotation.
    #[serde(rename = "copies:ParameterCopies")]
    pub copies: ParameterCopies,
}

#[derive(Serialize)]
pub struct ParameterCopies {
    #[serde(rename = "copies:Tie")]
    pub tie: Vec<Tie>,
}

#[derive(Serialize)]
pub struct Tie {
    #[serde(rename = "@parameter")]
    pub parameter: String,
    #[serde(rename = "@copy")]
    pub copy: String,
}

#[derive(Serialize)]
pub struct System {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description")]
    pub description: String,
    #[serde(rename = "ssd:Elements")]
    pub elements: Elements,
    #[serde(
        rename = "ssd:Connections",
        skip_serializing_if = "Connections::is_empty"
    )]
    pub connections: Connections,
}

#[derive(Serialize)]
pub struct Elements {
    #[serde(rename = "ssd:Component")]
    pub component: Vec<Component>,
}

#[derive(Serialize)]
pub struct Component {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@type")]
    pub kind: &'static str,
    #[serde(rename = "@source")]
    pub source: String,
    #[serde(
        rename = "ssd:Connectors",
        skip_serializing_if = "Connectors::is_empty"
    )]
    pub connectors: Connectors,
    #[serde(
        rename = "ssd:ParameterBindings",
        skip_serializing_if = "Option::is_none"
    )]
    pub parameter_bindings: Option<ParameterBindings>,
}

#[derive(Serialize, Default)]
pub struct Connectors {
    #[serde(rename = "ssd:Connector")]
    pub connector: Vec<Connector>,
}

impl Connectors {
    fn is_empty(&self) -> bool {
        self.connector.is_empty()
    }
}

#[derive(Serialize)]
pub struct Connector {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@kind")]
    pub kind: &'static str,
    #[serde(rename = "ssc:Real", skip_serializing_if = "Option::is_none")]
    pub real: Option<RealType>,
    #[serde(rename = "ssc:Integer", skip_serializing_if = "Option::is_none")]
    pub integer: Option<Empty>,
    #[serde(rename = "ssc:Boolean", skip_serializing_if = "Option::is_none")]
    pub boolean: Option<Empty>,
    #[serde(rename = "ssc:Enumeration", skip_serializing_if = "Option::is_none")]
    pub enumeration: Option<EnumerationType>,
}

#[derive(Serialize)]
pub struct RealType {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
}

#[derive(Serialize)]
pub struct Empty {}

#[derive(Serialize)]
pub struct EnumerationType {
    #[serde(rename = "@name")]
    pub name: String,
}

#[derive(Serialize)]
pub struct ParameterBindings {
    #[serde(rename = "ssd:ParameterBinding")]
    pub binding: ParameterBinding,
}

#[derive(Serialize)]
pub struct ParameterBinding {
    #[serde(rename = "ssd:ParameterValues")]
    pub values: ParameterValues,
}

#[derive(Serialize)]
pub struct ParameterValues {
    #[serde(rename = "ssv:ParameterSet")]
    pub set: ParameterSet,
}

#[derive(Serialize)]
pub struct ParameterSet {
    #[serde(rename = "@version")]
    pub version: &'static str,
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "ssv:Parameters")]
    pub parameters: Parameters,
    #[serde(rename = "ssv:Units", skip_serializing_if = "Option::is_none")]
    pub units: Option<Units>,
}

#[derive(Serialize)]
pub struct Parameters {
    #[serde(rename = "ssv:Parameter")]
    pub parameter: Vec<Parameter>,
}

#[derive(Serialize, Default)]
pub struct Parameter {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    #[serde(rename = "ssv:Real", skip_serializing_if = "Option::is_none")]
    pub real: Option<RealValue>,
    #[serde(rename = "ssv:Integer", skip_serializing_if = "Option::is_none")]
    pub integer: Option<Value>,
    #[serde(rename = "ssv:Boolean", skip_serializing_if = "Option::is_none")]
    pub boolean: Option<Value>,
    #[serde(rename = "ssv:Enumeration", skip_serializing_if = "Option::is_none")]
    pub enumeration: Option<Value>,
}

#[derive(Serialize)]
pub struct RealValue {
    #[serde(rename = "@value")]
    pub value: String,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
}

#[derive(Serialize)]
pub struct Value {
    #[serde(rename = "@value")]
    pub value: String,
}

#[derive(Serialize)]
pub struct Units {
    #[serde(rename = "ssc:Unit")]
    pub unit: Vec<Unit>,
}

#[derive(Serialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "ssc:BaseUnit")]
    pub base_unit: BaseUnit,
}

#[derive(Serialize, Default)]
pub struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "Option::is_none")]
    pub kg: Option<i8>,
    #[serde(rename = "@m", skip_serializing_if = "Option::is_none")]
    pub m: Option<i8>,
    #[serde(rename = "@s", skip_serializing_if = "Option::is_none")]
    pub s: Option<i8>,
    #[serde(rename = "@A", skip_serializing_if = "Option::is_none")]
    pub a: Option<i8>,
    #[serde(rename = "@K", skip_serializing_if = "Option::is_none")]
    pub k: Option<i8>,
    #[serde(rename = "@mol", skip_serializing_if = "Option::is_none")]
    pub mol: Option<i8>,
    #[serde(rename = "@cd", skip_serializing_if = "Option::is_none")]
    pub cd: Option<i8>,
    #[serde(rename = "@rad", skip_serializing_if = "Option::is_none")]
    pub rad: Option<i8>,
}

#[derive(Serialize)]
pub struct Enumerations {
    #[serde(rename = "ssc:Enumeration")]
    pub enumeration: Vec<Enumeration>,
}

#[derive(Serialize)]
pub struct Enumeration {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "ssc:Item")]
    pub item: Vec<Item>,
}

#[derive(Serialize)]
pub struct Item {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@value")]
    pub value: i32,
}

#[derive(Serialize, Default)]
pub struct Connections {
    #[serde(rename = "ssd:Connection")]
    pub connection: Vec<Connection>,
}

impl Connections {
    fn is_empty(&self) -> bool {
        self.connection.is_empty()
    }
}

#[derive(Serialize)]
pub struct Connection {
    #[serde(rename = "@startElement")]
    pub start_element: String,
    #[serde(rename = "@startConnector")]
    pub start_connector: String,
    #[serde(rename = "@endElement")]
    pub end_element: String,
    #[serde(rename = "@endConnector")]
    pub end_connector: String,
}

#[derive(Serialize)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    pub start_time: String,
    #[serde(rename = "@stopTime")]
    pub stop_time: String,
    #[serde(rename = "ssd:Annotations")]
    pub annotations: Annotations,
}

#[derive(Serialize)]
pub struct Annotations {
    #[serde(rename = "ssc:Annotation")]
    pub annotation: Annotation,
}

#[derive(Serialize)]
pub struct Annotation {
    #[serde(rename = "@type")]
    pub kind: &'static str,
    /// Declared here, not on the root: libcosim reads every attribute of
    /// the root as is and the annotation's children by their prefix.
    #[serde(rename = "@xmlns:osp")]
    pub ns_osp: &'static str,
    #[serde(rename = "osp:Algorithm")]
    pub algorithm: Algorithm,
}

#[derive(Serialize)]
pub struct Algorithm {
    #[serde(rename = "osp:FixedStepAlgorithm")]
    pub fixed_step: FixedStepAlgorithm,
}

#[derive(Serialize)]
pub struct FixedStepAlgorithm {
    #[serde(rename = "@baseStepSize")]
    pub base_step_size: String,
}

/// A stand-alone SSV file: one parameter set.
#[derive(Serialize)]
#[serde(rename = "ssv:ParameterSet")]
pub struct SsvFile {
    #[serde(rename = "@xmlns:ssc")]
    pub ns_ssc: &'static str,
    #[serde(rename = "@xmlns:ssv")]
    pub ns_ssv: &'static str,
    #[serde(rename = "@version")]
    pub version: &'static str,
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description")]
    pub description: String,
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    #[serde(rename = "ssv:Parameters")]
    pub parameters: Parameters,
    #[serde(rename = "ssv:Units", skip_serializing_if = "Option::is_none")]
    pub units: Option<Units>,
}

pub fn to_xml<T: Serialize>(value: &T) -> String {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    value
        .serialize(ser)
        .expect("system structure types always serialise");
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}
