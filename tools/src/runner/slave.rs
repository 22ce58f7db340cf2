//! One FMU instance of a co-simulation, loaded with the `fmi` crate's
//! importer. Every call that fails becomes an error naming the instance,
//! its model, the FMI function, the time, and what the FMU logged.

use std::io::Read;
use std::rc::Rc;

use anyhow::{anyhow, bail, Context, Result};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, FmuState, InstanceCS};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::FmiImport;

use super::fmu_log;
use super::interrupt::{self, Tracked};
use super::model_info::{ModelInfo, VarInfo, VarType};
use super::values::{self, Value};

/// An imported FMU archive; instances of one FMU share it.
pub struct Fmu {
    pub import: Fmi2Import,
    pub info: ModelInfo,
    /// The unpacked folder, removed on a signal too.
    _unpacked: Tracked,
}

impl Fmu {
    /// Import an FMU from its bytes; `origin` names it in errors.
    pub fn load(bytes: Vec<u8>, origin: &str) -> Result<Rc<Fmu>> {
        let ((dir, xml), unpacked) = interrupt::creating(|| unpack(&bytes), |(dir, _)| dir.path())
            .with_context(|| format!("cannot import {origin}"))?;
        let info = ModelInfo::parse(&xml).with_context(|| origin.to_string())?;
        let import =
            Fmi2Import::new(dir, &xml).map_err(|e| anyhow!("cannot import {origin}: {e}"))?;
        if import.model_description().co_simulation.is_none() {
            bail!("{origin} does not support FMI 2.0 Co-Simulation");
        }
        Ok(Rc::new(Fmu {
            import,
            info,
            _unpacked: unpacked,
        }))
    }
}

/// The `binaries/` folder of the platform this program runs on.
const HOST_PLATFORM: &str = if cfg!(target_os = "windows") {
    "binaries/win64/"
} else if cfg!(target_arch = "aarch64") {
    "binaries/aarch64-linux/"
} else {
    "binaries/linux64/"
};

/// What an instance may use: the model description, this platform's
/// binaries and the resources. Documentation, sources and other platforms'
/// binaries stay in the archive (a three-platform archive took 25-31 ms to
/// load when everything was unpacked, instead of 11-18).
fn needed(name: &str) -> bool {
    name == "modelDescription.xml"
        || name.starts_with(HOST_PLATFORM)
        || name.starts_with("resources/")
}

/// The needed entries of an FMU archive unpacked into a new temporary
/// folder (prefix "fmi-rs", as the importer names its own), and the text
/// of its modelDescription.xml, read once from the archive.
fn unpack(bytes: &[u8]) -> Result<(tempfile::TempDir, String)> {
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes)).context("not a zip archive")?;
    let dir = tempfile::Builder::new()
        .prefix("fmi-rs")
        .tempdir()
        .context("cannot create a temporary folder")?;
    let mut xml = None;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i)?;
        if !needed(entry.name()) {
            continue;
        }
        let Some(relative) = entry.enclosed_name() else {
            bail!("the archive's entry {:?} points outside it", entry.name());
        };
        let path = dir.path().join(relative);
        if entry.is_dir() {
            std::fs::create_dir_all(&path)?;
            continue;
        }
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)?;
        }
        let what = || format!("cannot unpack {}", entry_name(&path, dir.path()));
        if entry.name() == "modelDescription.xml" {
            let mut text = String::new();
            entry
                .read_to_string(&mut text)
                .context("cannot read modelDescription.xml")?;
            std::fs::write(&path, &text).with_context(what)?;
            xml = Some(text);
        } else {
            let mut file = std::fs::File::create(&path).with_context(what)?;
            std::io::copy(&mut entry, &mut file).with_context(what)?;
        }
    }
    let xml = xml.ok_or_else(|| anyhow!("the archive has no modelDescription.xml"))?;
    Ok((dir, xml))
}

/// `path` relative to the unpacked folder, for errors.
fn entry_name(path: &std::path::Path, dir: &std::path::Path) -> String {
    path.strip_prefix(dir).unwrap_or(path).display().to_string()
}

pub struct Slave {
    pub name: String,
    // Declared before `fmu` so the instance is freed before the archive's
    // extracted files go.
    inst: InstanceCS,
    pub fmu: Rc<Fmu>,
}

fn instantiate(name: &str, fmu: &Fmu) -> Result<InstanceCS> {
    fmu.import.instantiate_cs(name, false, false).map_err(|e| {
        anyhow!(
            "{name} ({}): fmi2Instantiate failed: {e}{}",
            fmu.info.model_name,
            said(name)
        )
    })
}

impl Slave {
    pub fn new(name: &str, fmu: Rc<Fmu>) -> Result<Slave> {
        let inst = instantiate(name, &fmu)?;
        Ok(Slave {
            name: name.to_string(),
            inst,
            fmu,
        })
    }

    /// fmi2Reset: back to the instantiated state with the start values.
    pub fn reset(&mut self) -> Result<()> {
        let r = self.inst.reset();
        self.check("fmi2Reset", 0.0, r)
    }

    /// A new instance of the same (already loaded) FMU in place of this one.
    pub fn reinstantiate(&mut self) -> Result<()> {
        let inst = instantiate(&self.name, &self.fmu)?;
        // The old instance is freed here, after the new one exists.
        self.inst = inst;
        Ok(())
    }

    /// fmi2GetFMUstate: a saved copy of the instance's state (kept, and
    /// freed, by the instance).
    pub fn save_state(&mut self, time: f64) -> Result<FmuState> {
        self.inst.get_fmu_state().map_err(|e| {
            anyhow!(
                "{}: fmi2GetFMUstate at t = {time} s failed ({e}){}",
                self.label(),
                said(&self.name)
            )
        })
    }

    /// fmi2SetFMUstate with a state this instance saved.
    pub fn restore_state(&mut self, state: &FmuState, time: f64) -> Result<()> {
        let r: Result<Fmi2Res, Fmi2Error> = self.inst.set_fmu_state(state).into();
        self.check("fmi2SetFMUstate", time, r)
    }

    /// fmi2SerializeFMUstate of a state this instance saved: bytes that any
    /// instance of the same FMU can load.
    pub fn serialize_state(&mut self, state: &FmuState, time: f64) -> Result<Vec<u8>> {
        self.inst.serialize_fmu_state(state).map_err(|e| {
            anyhow!(
                "{}: fmi2SerializeFMUstate at t = {time} s failed ({e}){}",
                self.label(),
                said(&self.name)
            )
        })
    }

    /// fmi2DeSerializeFMUstate: a state of this instance from serialised bytes.
    pub fn deserialize_state(&mut self, bytes: &[u8], time: f64) -> Result<FmuState> {
        self.inst.deserialize_fmu_state(bytes).map_err(|e| {
            anyhow!(
                "{}: fmi2DeSerializeFMUstate at t = {time} s failed ({e}){}",
                self.label(),
                said(&self.name)
            )
        })
    }

    pub fn info(&self) -> &ModelInfo {
        &self.fmu.info
    }

    /// "ctrl (SeaImpedanceController)".
    pub fn label(&self) -> String {
        format!("{} ({})", self.name, self.fmu.info.model_name)
    }

    /// The variable `name`, or an error that suggests a close name.
    pub fn var(&self, name: &str) -> Result<&VarInfo> {
        self.info().var(name).ok_or_else(|| {
            let hint = values::suggestion(name, self.info().vars.iter().map(|v| v.name.as_str()))
                .map(|s| format!(" (did you mean {s}?)"))
                .unwrap_or_default();
            anyhow!("{} has no variable {name:?}{hint}", self.label())
        })
    }

    fn check(&self, function: &str, time: f64, r: Result<Fmi2Res, Fmi2Error>) -> Result<()> {
        match r {
            Ok(Fmi2Res::OK | Fmi2Res::Warning) => Ok(()),
            Ok(Fmi2Res::Pending) => bail!(
                "{}: {function} at t = {time} s returned Pending (asynchronous steps are not supported)",
                self.label()
            ),
            Err(e) => bail!(
                "{}: {function} at t = {time} s failed ({e}){}",
                self.label(),
                said(&self.name)
            ),
        }
    }

    pub fn setup(&mut self, start: f64, stop: f64) -> Result<()> {
        let r = self.inst.setup_experiment(None, start, Some(stop));
        self.check("fmi2SetupExperiment", start, r)?;
        let r = self.inst.enter_initialization_mode();
        self.check("fmi2EnterInitializationMode", start, r)
    }

    pub fn exit_initialization(&mut self, time: f64) -> Result<()> {
        let r = self.inst.exit_initialization_mode();
        self.check("fmi2ExitInitializationMode", time, r)
    }

    pub fn do_step(&mut self, time: f64, step: f64) -> Result<()> {
        let r = self.inst.do_step(time, step, true);
        self.check("fmi2DoStep", time, r)
    }

    pub fn terminate(&mut self, time: f64) -> Result<()> {
        let r = self.inst.terminate();
        self.check("fmi2Terminate", time, r)
    }

    pub fn set(&mut self, var: &VarInfo, value: Value, time: f64) -> Result<()> {
        let vr = [var.vr];
        let (function, r) = match value {
            Value::Real(v) => ("fmi2SetReal", self.inst.set_real(&vr, &[v])),
            Value::Integer(v) => ("fmi2SetInteger", self.inst.set_integer(&vr, &[v])),
            Value::Boolean(v) => ("fmi2SetBoolean", self.inst.set_boolean(&vr, &[v as i32])),
        };
        self.check(function, time, r)
            .with_context(|| format!("setting {}.{}", self.name, var.name))
    }

    /// fmi2GetReal of several variables at once.
    pub fn get_reals(&mut self, vrs: &[u32], out: &mut [f64], time: f64) -> Result<()> {
        let r = self.inst.get_real(vrs, out);
        self.check("fmi2GetReal", time, r)
    }

    /// fmi2SetReal of several variables at once; `names` for the error.
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64], time: f64, names: &str) -> Result<()> {
        let r = self.inst.set_real(vrs, values);
        self.check("fmi2SetReal", time, r)
            .with_context(|| format!("setting {names}"))
    }

    pub fn get(&mut self, var: &VarInfo, time: f64) -> Result<Value> {
        let vr = [var.vr];
        match var.ty {
            VarType::Real => {
                let mut v = [0.0];
                let r = self.inst.get_real(&vr, &mut v);
                self.check("fmi2GetReal", time, r)?;
                Ok(Value::Real(v[0]))
            }
            VarType::Integer | VarType::Enumeration => {
                let mut v = [0];
                let r = self.inst.get_integer(&vr, &mut v);
                self.check("fmi2GetInteger", time, r)?;
                Ok(Value::Integer(v[0]))
            }
            VarType::Boolean => {
                let mut v = [0];
                let r = self.inst.get_boolean(&vr, &mut v);
                self.check("fmi2GetBoolean", time, r)?;
                Ok(Value::Boolean(v[0] != 0))
            }
            VarType::String => bail!(
                "{}.{}: String variables are not supported",
                self.name,
                var.name
            ),
        }
    }
}

/// ": <what the FMU logged>", or nothing if it logged nothing.
fn said(instance: &str) -> String {
    let messages = fmu_log::take(instance);
    if messages.is_empty() {
        String::new()
    } else {
        format!(": {}", messages.join("; "))
    }
}
