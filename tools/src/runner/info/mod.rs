//! `actuator-fmus info FILE.fmu|FILE.ssp`: what a file holds, read from the
//! archive in memory (nothing is unpacked). An FMU: its header, default
//! experiment, platforms and every variable with its attributes; an SSP:
//! its components, connections and parameter bindings, then each
//! component's FMU. Text for people, `--json` for scripts.

use std::collections::HashMap;
use std::io::{Read, Write};
use std::path::PathBuf;

use anyhow::{anyhow, bail, Context, Result};
use serde::Serialize;
use serde_json::Value as Json;

use super::model_info::{Details, ModelInfo, VarType};
use super::ssd::{self, SsvValue};

mod text;

#[derive(clap::Args, Debug)]
pub struct InfoArgs {
    /// An FMU (.fmu) or an SSP system (.ssp).
    pub file: PathBuf,
    /// JSON for scripts instead of text.
    #[arg(long)]
    pub json: bool,
    /// Of an SSP: only this component's FMU.
    #[arg(long, value_name = "NAME")]
    pub component: Option<String>,
}

pub fn info(args: &InfoArgs) -> Result<()> {
    let path = &args.file;
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let bytes = std::fs::read(path).with_context(|| format!("cannot open {}", path.display()))?;
    let shown = path.display().to_string();
    let text = match ext.to_ascii_lowercase().as_str() {
        "fmu" => {
            if args.component.is_some() {
                bail!("--component applies to .ssp files; {shown} is an FMU");
            }
            let fmu = FmuReport::read(bytes, &shown)?;
            if args.json {
                json(&fmu)?
            } else {
                fmu.text()
            }
        }
        "ssp" => {
            let ssp = SspReport::read(bytes, &shown)?;
            match &args.component {
                Some(name) => {
                    let c = ssp.component(name)?;
                    if args.json {
                        json(&c.fmu)?
                    } else {
                        c.fmu.text()
                    }
                }
                None if args.json => json(&ssp)?,
                None => ssp.text(),
            }
        }
        _ => bail!("{shown}: expected a .fmu or .ssp file"),
    };
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        // A reader that stopped early (`| head`) is not an error.
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

fn json(value: &impl Serialize) -> Result<String> {
    Ok(serde_json::to_string_pretty(value)? + "\n")
}

/// One archive member, read in memory.
fn member(zip: &mut zip::ZipArchive<std::io::Cursor<Vec<u8>>>, name: &str) -> Result<Vec<u8>> {
    let mut entry = zip
        .by_name(name)
        .map_err(|e| anyhow!("no {name} in the archive ({e})"))?;
    let mut out = Vec::new();
    entry.read_to_end(&mut out)?;
    Ok(out)
}

fn open_zip(bytes: Vec<u8>) -> Result<zip::ZipArchive<std::io::Cursor<Vec<u8>>>> {
    zip::ZipArchive::new(std::io::Cursor::new(bytes)).context("not a zip archive")
}

#[derive(Serialize, Debug)]
pub struct Experiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub step_size: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
}

#[derive(Serialize, Debug)]
pub struct DisplayUnit {
    pub name: String,
    pub factor: f64,
    pub offset: f64,
}

#[derive(Serialize, Debug)]
pub struct Item {
    pub name: String,
    pub value: i32,
    pub description: Option<String>,
}

/// A variable as `info` shows it; attribute values typed as the variable is
/// (Real and Integer numbers, Boolean true/false); absent ones null.
#[derive(Serialize, Debug)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub causality: String,
    pub variability: String,
    pub initial: Option<String>,
    #[serde(rename = "type")]
    pub ty: &'static str,
    pub declared_type: Option<String>,
    pub quantity: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    /// Every display unit the variable's unit defines.
    pub display_units: Vec<DisplayUnit>,
    pub start: Option<Json>,
    pub min: Option<Json>,
    pub max: Option<Json>,
    pub nominal: Option<Json>,
    pub description: Option<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub items: Vec<Item>,
}

#[derive(Serialize, Debug)]
pub struct FmuReport {
    pub model_name: String,
    pub description: Option<String>,
    pub fmi_version: String,
    pub guid: Option<String>,
    pub author: Option<String>,
    pub version: Option<String>,
    pub license: Option<String>,
    pub generation_tool: Option<String>,
    pub generation_date_and_time: Option<String>,
    pub interfaces: Vec<String>,
    pub default_experiment: Experiment,
    /// The binaries/ folders that hold a file.
    pub platforms: Vec<String>,
    pub variables: Vec<Variable>,
}

fn type_name(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
        VarType::Enumeration => "Enumeration",
    }
}

/// An attribute's text as the JSON value of the variable's type (the text
/// itself where it does not parse, so nothing is lost).
fn typed(ty: VarType, text: &str) -> Json {
    let t = text.trim();
    let parsed = match ty {
        VarType::Real => t
            .parse::<f64>()
            .ok()
            .and_then(serde_json::Number::from_f64)
            .map(Json::Number),
        VarType::Integer | VarType::Enumeration => t.parse::<i64>().ok().map(Json::from),
        VarType::Boolean => match t {
            "true" | "1" => Some(Json::Bool(true)),
            "false" | "0" => Some(Json::Bool(false)),
            _ => None,
        },
        VarType::String => None,
    };
    parsed.unwrap_or_else(|| Json::String(text.to_string()))
}

impl FmuReport {
    pub fn read(bytes: Vec<u8>, shown: &str) -> Result<FmuReport> {
        let mut zip = open_zip(bytes).with_context(|| shown.to_string())?;
        let xml = String::from_utf8(member(&mut zip, "modelDescription.xml")?)
            .map_err(|_| anyhow!("{shown}: modelDescription.xml is not UTF-8"))?;
        let mut platforms: Vec<String> = zip
            .file_names()
            .filter_map(|n| {
                let rest = n.strip_prefix("binaries/")?;
                let (platform, file) = rest.split_once('/')?;
                (!file.is_empty()).then(|| platform.to_string())
            })
            .collect();
        platforms.sort();
        platforms.dedup();
        let (md, details) =
            ModelInfo::parse_with_details(&xml).with_context(|| shown.to_string())?;
        if !details.fmi_version.starts_with("2.") {
            bail!(
                "{shown}: fmiVersion {:?}; info reads FMI 2.0 model descriptions",
                details.fmi_version
            );
        }
        Ok(FmuReport::new(md, details, platforms))
    }

    fn new(md: ModelInfo, d: Details, platforms: Vec<String>) -> FmuReport {
        let variables = md
            .vars
            .iter()
            .zip(&d.vars)
            .map(|(v, x)| {
                let attr = |a: &Option<String>| a.as_deref().map(|t| typed(v.ty, t));
                Variable {
                    name: v.name.clone(),
                    value_reference: v.vr,
                    causality: v.causality.clone(),
                    variability: v.variability.clone(),
                    initial: x.initial.clone(),
                    ty: type_name(v.ty),
                    declared_type: x.declared_type.clone(),
                    quantity: x.quantity.clone(),
                    unit: v.unit.clone(),
                    display_unit: x.display_unit.clone(),
                    display_units: v
                        .unit
                        .as_deref()
                        .map(|u| d.display_units(u))
                        .unwrap_or_default()
                        .iter()
                        .map(|(name, factor, offset)| DisplayUnit {
                            name: name.clone(),
                            factor: *factor,
                            offset: *offset,
                        })
                        .collect(),
                    start: attr(&x.start),
                    min: attr(&x.min),
                    max: attr(&x.max),
                    nominal: attr(&x.nominal),
                    description: x.description.clone(),
                    items: v
                        .items
                        .iter()
                        .enumerate()
                        .map(|(i, (name, value))| Item {
                            name: name.clone(),
                            value: *value,
                            description: x.item_descriptions.get(i).cloned().flatten(),
                        })
                        .collect(),
                }
            })
            .collect();
        FmuReport {
            model_name: md.model_name,
            description: d.description,
            fmi_version: d.fmi_version,
            guid: d.guid,
            author: d.author,
            version: d.version,
            license: d.license,
            generation_tool: d.generation_tool,
            generation_date_and_time: d.generation_date_and_time,
            interfaces: d.interfaces,
            default_experiment: Experiment {
                start_time: md.experiment.start,
                stop_time: md.experiment.stop,
                step_size: md.experiment.step,
                tolerance: d.tolerance,
            },
            platforms,
            variables,
        }
    }

    fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

#[derive(Serialize, Debug)]
pub struct Component {
    pub name: String,
    /// The FMU's path inside the SSP archive.
    pub source: String,
    pub fmu: FmuReport,
}

#[derive(Serialize, Debug)]
pub struct Connection {
    pub from_component: String,
    pub from_variable: String,
    pub to_component: String,
    pub to_variable: String,
}

#[derive(Serialize, Debug)]
pub struct Binding {
    pub component: String,
    pub variable: String,
    /// As the SSD writes it: a number, true/false, or an item's name.
    pub value: Json,
    pub unit: Option<String>,
    /// The FMU's start value of the variable, which the binding replaces.
    pub fmu_start: Option<Json>,
}

#[derive(Serialize, Debug)]
pub struct SspReport {
    pub system: String,
    pub default_experiment: Experiment,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub parameter_bindings: Vec<Binding>,
}

fn ssv_json(v: &SsvValue) -> (Json, Option<String>) {
    match v {
        SsvValue::Real(x, unit) => (
            serde_json::Number::from_f64(*x).map_or(Json::Null, Json::Number),
            unit.clone(),
        ),
        SsvValue::Integer(i) => (Json::from(*i), None),
        SsvValue::Boolean(b) => (Json::Bool(*b), None),
        SsvValue::Enumeration(s) => (Json::String(s.clone()), None),
    }
}

impl SspReport {
    pub fn read(bytes: Vec<u8>, shown: &str) -> Result<SspReport> {
        let mut zip = open_zip(bytes).with_context(|| format!("{shown} is not an SSP"))?;
        let xml =
            String::from_utf8(member(&mut zip, "SystemStructure.ssd").context(shown.to_string())?)
                .map_err(|_| anyhow!("{shown}: SystemStructure.ssd is not UTF-8"))?;
        let decl = ssd::parse(&xml).with_context(|| shown.to_string())?;
        let mut fmus: HashMap<String, Vec<u8>> = HashMap::new();
        let mut components = Vec::new();
        let mut parameter_bindings = Vec::new();
        for c in &decl.components {
            if !fmus.contains_key(&c.source) {
                let bytes = member(&mut zip, &c.source)
                    .with_context(|| format!("{shown}: component {}", c.name))?;
                fmus.insert(c.source.clone(), bytes);
            }
            let fmu = FmuReport::read(fmus[&c.source].clone(), &format!("{shown}:{}", c.source))?;
            for (name, value) in &c.parameters {
                let (value, unit) = ssv_json(value);
                parameter_bindings.push(Binding {
                    component: c.name.clone(),
                    variable: name.clone(),
                    value,
                    unit,
                    fmu_start: fmu.variable(name).and_then(|v| v.start.clone()),
                });
            }
            components.push(Component {
                name: c.name.clone(),
                source: c.source.clone(),
                fmu,
            });
        }
        let connections = decl
            .connections
            .iter()
            .map(|k| Connection {
                from_component: k.from.0.clone(),
                from_variable: k.from.1.clone(),
                to_component: k.to.0.clone(),
                to_variable: k.to.1.clone(),
            })
            .collect();
        Ok(SspReport {
            system: decl.name,
            default_experiment: Experiment {
                start_time: decl.start_time,
                stop_time: decl.stop_time,
                step_size: decl.step_size,
                tolerance: None,
            },
            components,
            connections,
            parameter_bindings,
        })
    }

    fn component(&self, name: &str) -> Result<&Component> {
        self.components
            .iter()
            .find(|c| c.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self.components.iter().map(|c| c.name.as_str()).collect();
                anyhow!(
                    "--component {name}: {} has no such component (components: {})",
                    self.system,
                    names.join(", ")
                )
            })
    }
}
