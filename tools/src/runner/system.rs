//! A co-simulation set up from a .ssp (components, connections, parameter
//! values of SystemStructure.ssd) or from one .fmu, with every name
//! resolved and every connection checked before anything runs.

use std::collections::HashMap;
use std::io::Read;
use std::path::Path;
use std::rc::Rc;

use anyhow::{anyhow, bail, Context, Result};

use super::model_info::{Experiment, VarInfo, VarType};
use super::slave::{Fmu, Slave};
use super::ssd;
use super::values::{self, Value};

/// output (slave, variable) -> input (slave, variable).
pub struct Link {
    pub from: (usize, VarInfo),
    pub to: (usize, VarInfo),
}

pub struct System {
    pub name: String,
    /// In the file's order, which is the Gauss–Seidel order.
    pub slaves: Vec<Slave>,
    pub links: Vec<Link>,
    /// Start values applied in initialisation mode, in order (later wins).
    pub parameters: Vec<(usize, VarInfo, Value)>,
    pub experiment: Experiment,
    /// Controllers' copies of plant parameters, from the system file.
    pub ties: Vec<Tie>,
    /// `--model-error`: each value set goes only where it is named, and
    /// copies that differ from the plant are not reported.
    pub model_error: bool,
    /// A single FMU: variables may be named without the instance prefix.
    single: bool,
}

/// A controller parameter (`copy`) that models a plant's (`parameter`).
pub struct Tie {
    pub parameter: (usize, VarInfo),
    pub copy: (usize, VarInfo),
}

pub fn load(path: &Path) -> Result<System> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let bytes = |p: &Path| std::fs::read(p).with_context(|| format!("cannot open {}", p.display()));
    match ext.to_ascii_lowercase().as_str() {
        "ssp" => load_ssp(path, bytes(path)?),
        "fmu" => {
            let fmu = Fmu::load(bytes(path)?, &path.display().to_string())?;
            let name = fmu.info.model_name.clone();
            let experiment = fmu.info.experiment;
            Ok(System {
                slaves: vec![Slave::new(&name, fmu)?],
                name,
                links: Vec::new(),
                parameters: Vec::new(),
                experiment,
                ties: Vec::new(),
                model_error: false,
                single: true,
            })
        }
        _ => bail!("{}: expected a .ssp or .fmu file", path.display()),
    }
}

fn load_ssp(path: &Path, bytes: Vec<u8>) -> Result<System> {
    let shown = path.display().to_string();
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes))
        .with_context(|| format!("{shown} is not an SSP (zip) archive"))?;
    let mut read = |name: &str| -> Result<Vec<u8>> {
        let mut entry = zip
            .by_name(name)
            .map_err(|e| anyhow!("{shown}: no {name} in the archive ({e})"))?;
        let mut out = Vec::new();
        entry.read_to_end(&mut out)?;
        Ok(out)
    };
    let xml = String::from_utf8(read("SystemStructure.ssd")?)
        .with_context(|| format!("{shown}: SystemStructure.ssd is not UTF-8"))?;
    let decl = ssd::parse(&xml).with_context(|| shown.clone())?;
    let mut fmus: HashMap<String, Rc<Fmu>> = HashMap::new();
    let mut slaves = Vec::new();
    for c in &decl.components {
        if slaves.iter().any(|s: &Slave| s.name == c.name) || c.name.is_empty() {
            bail!("{shown}: component name {:?} is empty or repeated", c.name);
        }
        let fmu = match fmus.get(&c.source) {
            Some(f) => f.clone(),
            None => {
                let f = Fmu::load(read(&c.source)?, &format!("{shown}:{}", c.source))?;
                fmus.insert(c.source.clone(), f.clone());
                f
            }
        };
        slaves.push(Slave::new(&c.name, fmu)?);
    }
    let mut system = System {
        name: decl.name.clone(),
        slaves,
        links: Vec::new(),
        parameters: Vec::new(),
        experiment: Experiment {
            start: decl.start_time,
            stop: decl.stop_time,
            step: decl.step_size,
        },
        ties: Vec::new(),
        model_error: false,
        single: false,
    };
    for (i, c) in decl.components.iter().enumerate() {
        for (name, value) in &c.parameters {
            let s = &system.slaves[i];
            let var = s
                .var(name)
                .with_context(|| format!("{shown}: parameter binding"))?;
            values::check_settable(var)?;
            let v = values::from_ssv(var, value)
                .with_context(|| format!("{shown}: parameter {}.{name}", c.name))?;
            system.parameters.push((i, var.clone(), v));
        }
    }
    for k in &decl.connections {
        let link = system.link(&decl, k).with_context(|| {
            format!(
                "{shown}: connection {}.{} -> {}.{}",
                k.from.0, k.from.1, k.to.0, k.to.1
            )
        })?;
        system.links.push(link);
    }
    for (parameter, copy) in &decl.ties {
        let end = |path: &str| -> Result<(usize, VarInfo)> {
            let (i, var) = system
                .resolve(path)
                .with_context(|| format!("{shown}: tied parameters {parameter} and {copy}"))?;
            Ok((i, var.clone()))
        };
        let tie = Tie {
            parameter: end(parameter)?,
            copy: end(copy)?,
        };
        system.ties.push(tie);
    }
    Ok(system)
}

impl System {
    pub fn slave_index(&self, name: &str) -> Result<usize> {
        self.slaves
            .iter()
            .position(|s| s.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self.slaves.iter().map(|s| s.name.as_str()).collect();
                anyhow!(
                    "{} has no component {name:?} (components: {})",
                    self.name,
                    names.join(", ")
                )
            })
    }

    /// "component.variable" (or "variable" when running one FMU).
    pub fn resolve(&self, path: &str) -> Result<(usize, &VarInfo)> {
        if self.single {
            let s = &self.slaves[0];
            let name = path
                .strip_prefix(&format!("{}.", s.name))
                .filter(|_| s.info().var(path).is_none())
                .unwrap_or(path);
            return Ok((0, s.var(name)?));
        }
        let Some((comp, var)) = path.split_once('.') else {
            bail!("{path:?} is not component.variable");
        };
        let i = self.slave_index(comp)?;
        Ok((i, self.slaves[i].var(var)?))
    }

    /// The connection into input `(slave, vr)`, if any.
    pub fn driver_of(&self, slave: usize, vr: u32) -> Option<&Link> {
        self.links
            .iter()
            .find(|l| l.to.0 == slave && l.to.1.vr == vr)
    }

    fn link(&self, decl: &ssd::SystemDecl, k: &ssd::ConnectionDecl) -> Result<Link> {
        let end = |(comp, conn): &(String, String),
                   kind: &str|
         -> Result<(usize, VarInfo, Option<String>)> {
            let i = self.slave_index(comp)?;
            let var = self.slaves[i].var(conn)?.clone();
            if var.causality != kind {
                bail!(
                    "{comp}.{conn} is {}, the connection needs an {kind}",
                    var.describe()
                );
            }
            let declared = decl.components[i]
                .connectors
                .iter()
                .find(|c| c.name == *conn)
                .ok_or_else(|| anyhow!("{comp} declares no connector {conn:?}"))?;
            if declared.kind != kind {
                bail!(
                    "connector {comp}.{conn} has kind {:?}, the FMU variable is an {kind}",
                    declared.kind
                );
            }
            // A unit-less FMU variable takes the connector's unit; one with
            // a unit must agree with it (the runner converts nothing).
            let unit = match (&declared.unit, &var.unit) {
                (Some(c), Some(f)) if c != f => {
                    bail!("connector {comp}.{conn} is in {c} but the FMU variable is in {f}")
                }
                (c, f) => c.clone().or_else(|| f.clone()),
            };
            Ok((i, var, unit))
        };
        let (a, va, ua) = end(&k.from, "output")?;
        let (b, vb, ub) = end(&k.to, "input")?;
        let kind = |t: VarType| {
            if t == VarType::Enumeration {
                VarType::Integer
            } else {
                t
            }
        };
        if kind(va.ty) != kind(vb.ty) {
            bail!("a {:?} output cannot drive a {:?} input", va.ty, vb.ty);
        }
        if let (Some(ua), Some(ub)) = (&ua, &ub) {
            if ua != ub {
                bail!("units differ: {ua} -> {ub}");
            }
        }
        if self.driver_of(b, vb.vr).is_some() {
            bail!(
                "{}.{} is already driven by another connection",
                k.to.0,
                k.to.1
            );
        }
        Ok(Link {
            from: (a, va),
            to: (b, vb),
        })
    }

    /// A variable the master may give a value: a parameter or an input that
    /// no connection drives (a driven input's value would be overwritten).
    pub fn settable(&self, path: &str) -> Result<(usize, VarInfo)> {
        let (i, var) = self.resolve(path.trim())?;
        let var = var.clone();
        values::check_settable(&var)?;
        if let Some(l) = self.driver_of(i, var.vr) {
            let from = &self.slaves[l.from.0].name;
            bail!(
                "{}.{} is driven by {from}.{}; a value set here would be overwritten",
                self.slaves[i].name,
                var.name,
                l.from.1.name
            );
        }
        Ok((i, var))
    }

    /// `text` as a value of `var` of slave `i`, with an error naming both.
    pub fn parse_value(&self, i: usize, var: &VarInfo, text: &str) -> Result<Value> {
        values::parse(var, text).with_context(|| {
            format!(
                "{} is {} of {}",
                var.name,
                var.describe(),
                self.slaves[i].label()
            )
        })
    }

    /// Apply a `--set path=value` override after the file's own values.
    pub fn add_override(&mut self, text: &str) -> Result<()> {
        let (path, value) = text
            .split_once('=')
            .ok_or_else(|| anyhow!("--set {text}: expected component.variable=value"))?;
        let context = || format!("--set {text}");
        let (i, var) = self.settable(path).with_context(context)?;
        let v = self.parse_value(i, &var, value).with_context(context)?;
        self.parameters.push((i, var, v));
        Ok(())
    }
}
