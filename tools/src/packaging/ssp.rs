//! SSP 1.0 system files: a closed loop of this project's FMUs described once
//! as a Rust value ([`SystemSpec`]: components with their FMU and parameter
//! values, connections), checked against the FMUs' declarations, and written
//! as `<System>.ssp` = SystemStructure.ssd + resources/<Fmu>.fmu, plus the
//! parameter values as one SSV set, resources/parameters.ssv.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

pub use super::ssd_schema::{COPIES_ANNOTATION, MASTER_ANNOTATION, OSP_ANNOTATION, SSV_PATH};
use actuator_fmus::fmi2::{Causality, Enumeration, FmuModel, Kind};
use actuator_fmus::units::Unit;

use super::{write_zip, Member};

/// A parameter value in a system description (SSV types).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParameterValue {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    /// An Enumeration item, by name as SSV writes it.
    Enumeration(&'static str),
}

/// FMI type of a variable as a connector sees it.
#[derive(Debug, Clone, Copy)]
pub enum PortType {
    Real(Option<&'static Unit>),
    Integer,
    Boolean,
    Enumeration(&'static Enumeration),
}

impl PortType {
    fn name(&self) -> &'static str {
        match self {
            PortType::Real(_) => "Real",
            PortType::Integer => "Integer",
            PortType::Boolean => "Boolean",
            PortType::Enumeration(_) => "Enumeration",
        }
    }
}

/// One variable of an FMU, as the system description needs it.
#[derive(Debug, Clone, Copy)]
pub struct Port {
    pub name: &'static str,
    pub causality: Causality,
    pub ty: PortType,
    /// The declared start value, if any.
    pub start: Option<ParameterValue>,
}

/// The variables of model `M`.
pub fn ports<M: FmuModel>() -> Vec<Port> {
    M::variables()
        .iter()
        .map(|v| Port {
            name: v.name,
            causality: v.causality,
            start: match v.kind {
                Kind::Real { start, .. } => start.map(ParameterValue::Real),
                Kind::Integer {
                    start: Some(s),
                    enumeration: Some(e),
                    ..
                } => e.item(s).map(ParameterValue::Enumeration),
                Kind::Integer { start, .. } => start.map(ParameterValue::Integer),
                Kind::Boolean { start, .. } => start.map(ParameterValue::Boolean),
            },
            ty: match v.kind {
                Kind::Real { .. } => PortType::Real(v.unit()),
                Kind::Integer {
                    enumeration: Some(e),
                    ..
                } => PortType::Enumeration(e),
                Kind::Integer { .. } => PortType::Integer,
                Kind::Boolean { .. } => PortType::Boolean,
            },
        })
        .collect()
}

pub struct ComponentSpec {
    pub name: &'static str,
    /// modelIdentifier of the FMU: resources/<fmu>.fmu.
    pub fmu: &'static str,
    pub ports: Vec<Port>,
    pub parameters: Vec<(&'static str, ParameterValue)>,
}

/// A closed loop: components (their order is the Gauss–Seidel order), and
/// connections "component.output" -> "component.input".
pub struct SystemSpec {
    pub name: &'static str,
    pub description: &'static str,
    pub components: Vec<ComponentSpec>,
    pub connections: Vec<(&'static str, &'static str)>,
    pub stop_time: f64,
    pub step_size: f64,
    /// (controller, plant components): the controller's parameters that
    /// have a plant parameter's (or unconnected input's) name copy it.
    pub models: Vec<(&'static str, Vec<&'static str>)>,
    /// Copies under another name: (plant "component.variable", copy).
    pub renamed_copies: Vec<(&'static str, &'static str)>,
}

/// A controller parameter that copies a plant's: "component.variable" of
/// the plant's value and of the copy, which should be equal.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tie {
    pub parameter: String,
    pub copy: String,
}

impl SystemSpec {
    pub fn new(name: &'static str, description: &'static str) -> Self {
        SystemSpec {
            name,
            description,
            components: Vec::new(),
            connections: Vec::new(),
            stop_time: 1.0,
            step_size: 1e-4,
            models: Vec::new(),
            renamed_copies: Vec::new(),
        }
    }

    /// Component `controller` carries a model of `plants`: each of its
    /// parameters named as a plant parameter (or unconnected input) of the
    /// same type and unit is a copy of it, tied in the system file.
    pub fn copies_of(mut self, controller: &'static str, plants: &[&'static str]) -> Self {
        self.models.push((controller, plants.to_vec()));
        self
    }

    /// `copy` (component.variable) copies `parameter` under another name.
    pub fn renamed_copy(mut self, parameter: &'static str, copy: &'static str) -> Self {
        self.renamed_copies.push((parameter, copy));
        self
    }

    /// Every tied pair: the same-named copies of [`Self::copies_of`], then
    /// the renamed ones, each copy tied to one plant variable.
    pub fn ties(&self) -> Result<Vec<Tie>> {
        let connected: std::collections::HashSet<&str> =
            self.connections.iter().map(|(_, to)| *to).collect();
        // A plant variable a copy can follow: a parameter, or an input
        // no connection drives (HydraulicActuator's supply_pressure).
        let plant_value = |c: &ComponentSpec, p: &Port| match p.causality {
            Causality::Parameter => true,
            Causality::Input => !connected.contains(format!("{}.{}", c.name, p.name).as_str()),
            _ => false,
        };
        let mut ties = Vec::new();
        for (ctrl, plants) in &self.models {
            let Some(c) = self.components.iter().find(|c| c.name == *ctrl) else {
                bail!("{}: copies_of: no component {ctrl:?}", self.name);
            };
            for p in c
                .ports
                .iter()
                .filter(|p| p.causality == Causality::Parameter)
            {
                for plant in plants {
                    let Some(q) = self.components.iter().find(|c| c.name == *plant) else {
                        bail!("{}: copies_of: no component {plant:?}", self.name);
                    };
                    let Some(source) = q.ports.iter().find(|s| s.name == p.name) else {
                        continue;
                    };
                    if plant_value(q, source) && describe(&source.ty) == describe(&p.ty) {
                        ties.push(Tie {
                            parameter: format!("{plant}.{}", p.name),
                            copy: format!("{ctrl}.{}", p.name),
                        });
                    }
                }
            }
        }
        for (parameter, copy) in &self.renamed_copies {
            let (qc, q) = self.port(parameter)?;
            let (_, p) = self.port(copy)?;
            if !plant_value(qc, q) || p.causality != Causality::Parameter {
                bail!("{}: {copy} cannot copy {parameter}: a copy is a parameter, its original a parameter or unconnected input", self.name);
            }
            if describe(&q.ty) != describe(&p.ty) {
                bail!(
                    "{}: {copy} ({}) cannot copy {parameter} ({})",
                    self.name,
                    describe(&p.ty),
                    describe(&q.ty)
                );
            }
            ties.push(Tie {
                parameter: parameter.to_string(),
                copy: copy.to_string(),
            });
        }
        let mut seen = std::collections::HashSet::new();
        for t in &ties {
            if !seen.insert(&t.copy) {
                bail!(
                    "{}: {} copies more than one plant variable",
                    self.name,
                    t.copy
                );
            }
        }
        Ok(ties)
    }

    /// The value `path` (component.variable) has in this system: its
    /// binding, else the FMU's start value.
    fn value_of(&self, path: &str) -> Result<Option<ParameterValue>> {
        let (c, p) = self.port(path)?;
        Ok(c.parameters
            .iter()
            .find(|(n, _)| *n == p.name)
            .map(|(_, v)| *v)
            .or(p.start))
    }

    pub fn experiment(mut self, stop_time: f64, step_size: f64) -> Self {
        self.stop_time = stop_time;
        self.step_size = step_size;
        self
    }

    pub fn component<M: FmuModel>(
        mut self,
        name: &'static str,
        parameters: &[(&'static str, ParameterValue)],
    ) -> Self {
        self.components.push(ComponentSpec {
            name,
            fmu: M::NAME,
            ports: ports::<M>(),
            parameters: parameters.to_vec(),
        });
        self
    }

    /// Apply a group of connections (or components) shared by systems.
    pub fn wired(self, wiring: fn(Self) -> Self) -> Self {
        wiring(self)
    }

    pub fn connect(mut self, from: &'static str, to: &'static str) -> Self {
        self.connections.push((from, to));
        self
    }

    fn port(&self, path: &str) -> Result<(&ComponentSpec, &Port)> {
        let Some((comp, var)) = path.split_once('.') else {
            bail!(
                "{}: connection end {path:?} is not component.variable",
                self.name
            );
        };
        let Some(c) = self.components.iter().find(|c| c.name == comp) else {
            bail!("{}: {path}: no component {comp:?}", self.name);
        };
        let Some(p) = c.ports.iter().find(|p| p.name == var) else {
            bail!("{}: {path}: {} has no variable {var:?}", self.name, c.fmu);
        };
        Ok((c, p))
    }

    /// Every name resolves, parameters have the FMU's types, connections go
    /// output -> input with equal types and units (a unit-less end adopts
    /// the other's), and no input is driven twice.
    pub fn check(&self) -> Result<()> {
        let mut names = std::collections::HashSet::new();
        for c in &self.components {
            if c.name.is_empty() || c.name.contains('.') || !names.insert(c.name) {
                bail!(
                    "{}: component name {:?} must be non-empty, unique and without '.'",
                    self.name,
                    c.name
                );
            }
            for (i, (name, value)) in c.parameters.iter().enumerate() {
                check_parameter(c, name, value)
                    .with_context(|| format!("{}: parameter {}.{name}", self.name, c.name))?;
                if c.parameters[..i].iter().any(|(n, _)| n == name) {
                    bail!("{}: parameter {}.{name} is bound twice", self.name, c.name);
                }
            }
        }
        if !(self.stop_time > 0.0 && self.step_size > 0.0 && self.step_size <= self.stop_time) {
            bail!(
                "{}: stop time {} and step {} must be positive, step <= stop",
                self.name,
                self.stop_time,
                self.step_size
            );
        }
        let mut driven = HashMap::new();
        for (from, to) in &self.connections {
            let (_, a) = self.port(from)?;
            let (_, b) = self.port(to)?;
            if a.causality != Causality::Output || b.causality != Causality::Input {
                bail!(
                    "{}: {from} -> {to} must connect an output to an input (it is {:?} -> {:?})",
                    self.name,
                    a.causality,
                    b.causality
                );
            }
            let units_ok = match (a.ty, b.ty) {
                (PortType::Real(ua), PortType::Real(ub)) => match (ua, ub) {
                    (Some(ua), Some(ub)) => ua.name == ub.name,
                    _ => true,
                },
                (PortType::Enumeration(ea), PortType::Enumeration(eb)) => ea.name == eb.name,
                (ta, tb) => ta.name() == tb.name(),
            };
            if a.ty.name() != b.ty.name() || !units_ok {
                bail!(
                    "{}: {from} -> {to}: {} and {} do not match",
                    self.name,
                    describe(&a.ty),
                    describe(&b.ty)
                );
            }
            if let Some(other) = driven.insert(*to, *from) {
                bail!("{}: {to} is driven by both {other} and {from}", self.name);
            }
        }
        self.connector_units()?;
        for t in self.ties()? {
            let (a, b) = (self.value_of(&t.parameter)?, self.value_of(&t.copy)?);
            if a != b {
                bail!(
                    "{}: {} = {b:?} but the plant's {} = {a:?}: a tied copy must equal its original",
                    self.name,
                    t.copy,
                    t.parameter
                );
            }
        }
        Ok(())
    }

    /// Unit of each connector "component.variable" in this system: the
    /// FMU's, or for a unit-less Real the unit of what it is connected to.
    pub(super) fn connector_units(&self) -> Result<HashMap<String, Option<&'static Unit>>> {
        let mut out = HashMap::new();
        for c in &self.components {
            for p in &c.ports {
                if let PortType::Real(u) = p.ty {
                    out.insert(format!("{}.{}", c.name, p.name), u);
                }
            }
        }
        let mut adopted: HashMap<String, &'static Unit> = HashMap::new();
        for (from, to) in &self.connections {
            for (end, other) in [(from, to), (to, from)] {
                let (Some(None), Some(Some(u))) = (out.get(*end), out.get(*other)) else {
                    continue;
                };
                let u = *u;
                if let Some(prev) = adopted.insert(end.to_string(), u) {
                    if prev.name != u.name {
                        bail!(
                            "{}: unit-less {end} is connected to both {} and {}",
                            self.name,
                            prev.name,
                            u.name
                        );
                    }
                }
            }
        }
        for (end, u) in adopted {
            out.insert(end, Some(u));
        }
        Ok(out)
    }
}

fn describe(t: &PortType) -> String {
    match t {
        PortType::Real(Some(u)) => format!("Real [{}]", u.name),
        PortType::Real(None) => "Real (no unit)".into(),
        PortType::Enumeration(e) => format!("Enumeration {}", e.name),
        other => other.name().into(),
    }
}

fn check_parameter(c: &ComponentSpec, name: &str, value: &ParameterValue) -> Result<()> {
    let Some(p) = c.ports.iter().find(|p| p.name == name) else {
        bail!("{} has no variable {name:?}", c.fmu);
    };
    if !matches!(p.causality, Causality::Parameter | Causality::Input) {
        bail!("{name} is a {:?}, not a parameter or input", p.causality);
    }
    let ok = match (p.ty, value) {
        (PortType::Real(_), ParameterValue::Real(v)) => v.is_finite(),
        (PortType::Integer, ParameterValue::Integer(_)) => true,
        (PortType::Boolean, ParameterValue::Boolean(_)) => true,
        (PortType::Enumeration(e), ParameterValue::Enumeration(item)) => {
            e.items.iter().any(|i| i.0 == *item)
        }
        _ => false,
    };
    if !ok {
        bail!("{value:?} does not fit {}", describe(&p.ty));
    }
    // Some SSP loaders apply parameter sets one at a time, by name: a
    // binding that repeats the start value only adds a way to go wrong.
    if p.start == Some(*value) {
        bail!("{value:?} is the FMU's start value: leave the binding out");
    }
    Ok(())
}

/// Write `<out_dir>/<System>.ssp` from the FMUs already in `fmu_dir`.
pub fn write_ssp(spec: &SystemSpec, fmu_dir: &Path, out_dir: &Path) -> Result<PathBuf> {
    let ssd = spec.ssd_xml()?;
    let ssv = spec.ssv_xml()?;
    let path = out_dir.join(format!("{}.ssp", spec.name));
    let mut members = vec![
        Member::deflated("SystemStructure.ssd", ssd),
        Member::deflated(SSV_PATH, ssv),
    ];
    let mut fmus: Vec<&str> = spec.components.iter().map(|c| c.fmu).collect();
    fmus.sort_unstable();
    fmus.dedup();
    for fmu in fmus {
        let src = fmu_dir.join(format!("{fmu}.fmu"));
        let bytes = std::fs::read(&src)
            .with_context(|| format!("cannot read {} (package the FMUs first)", src.display()))?;
        // Already deflated inside: storing it again saves the time.
        members.push(Member::stored(format!("resources/{fmu}.fmu"), bytes));
    }
    write_zip(&path, members)?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use actuator_fmus::models::{ReferenceSignal, SeaImpedanceController, SeaPlant};
    use ParameterValue::*;

    fn base() -> SystemSpec {
        SystemSpec::new("T", "test")
            .component::<ReferenceSignal>("reference", &[])
            .component::<SeaImpedanceController>("ctrl", &[])
            .component::<SeaPlant>("plant", &[])
    }

    fn error(spec: SystemSpec) -> String {
        format!("{:#}", spec.check().unwrap_err())
    }

    #[test]
    fn bad_descriptions_are_refused_with_the_reason() {
        let e = error(base().connect("plant.joint_angle", "ctrl.spring_torque_measured"));
        assert!(e.contains("Real [rad] and Real [N.m]"), "{e}");
        let e = error(base().connect("ctrl.joint_angle_measured", "plant.motor_current"));
        assert!(e.contains("output to an input"), "{e}");
        let e = error(base().connect("plant.nothing", "ctrl.joint_angle_measured"));
        assert!(e.contains("no variable \"nothing\""), "{e}");
        let e = error(
            base()
                .connect("plant.joint_angle", "ctrl.joint_angle_measured")
                .connect("reference.signal", "ctrl.joint_angle_measured"),
        );
        assert!(e.contains("driven by both"), "{e}");
        let e = error(base().component::<SeaPlant>("plant", &[]));
        assert!(e.contains("unique"), "{e}");
        let e = error(
            SystemSpec::new("T", "").component::<ReferenceSignal>("r", &[("shape", Real(1.0))]),
        );
        assert!(e.contains("Enumeration SignalShape"), "{e}");
        let e = error(
            SystemSpec::new("T", "")
                .component::<ReferenceSignal>("r", &[("shape", Enumeration("square"))]),
        );
        assert!(e.contains("square"), "{e}");
    }

    #[test]
    fn a_unit_less_output_takes_the_unit_of_its_input_but_only_one() {
        let spec = base().connect("reference.signal", "ctrl.joint_angle_reference");
        let units = spec.connector_units().unwrap();
        assert_eq!(units["reference.signal"].unwrap().name, "rad");
        let spec = base()
            .connect("reference.signal", "ctrl.joint_angle_reference")
            .connect("reference.signal", "plant.external_torque");
        assert!(error(spec).contains("unit-less reference.signal"));
    }
}
