//! Writing `<Name>.fmu` archives: modelDescription.xml, the shared library
//! and documentation/index.html, all generated from the model declaration;
//! and `<System>.ssp` files of closed loops ([`systems`]).

mod docs;
mod ssd_build;
mod ssd_schema;
pub mod ssp;
pub mod systems;

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::fmi2::FmuModel;
use crate::models::ElectricActuator;
use crate::models::ElectricTorqueController;
use crate::models::HydraulicActuator;
use crate::models::HydraulicForceController;
use crate::models::ReferenceSignal;
use crate::models::SeaImpedanceController;
use crate::models::SeaPlant;

pub use docs::documentation_html;

/// One FMU of the project: its name and generators.
pub struct FmuEntry {
    pub name: &'static str,
    pub model_description: fn() -> String,
    pub documentation: fn() -> String,
}

fn entry<M: FmuModel>() -> FmuEntry {
    FmuEntry {
        name: M::NAME,
        model_description: crate::model_description::model_description_xml::<M>,
        documentation: documentation_html::<M>,
    }
}

/// Every FMU the project builds.
pub fn all_fmus() -> Vec<FmuEntry> {
    vec![
        entry::<HydraulicActuator>(),
        entry::<ElectricActuator>(),
        entry::<HydraulicForceController>(),
        entry::<ElectricTorqueController>(),
        entry::<SeaPlant>(),
        entry::<SeaImpedanceController>(),
        entry::<ReferenceSignal>(),
    ]
}

/// The cdylib cargo builds for an FMU (its [lib] name is the model identifier).
pub fn library_path(lib_dir: &Path, name: &str) -> PathBuf {
    lib_dir.join(format!("lib{name}.so"))
}

/// Write `<out_dir>/<name>.fmu`; returns its path.
pub fn write_fmu(entry: &FmuEntry, lib_dir: &Path, out_dir: &Path) -> Result<PathBuf> {
    let lib = library_path(lib_dir, entry.name);
    let binary = std::fs::read(&lib).with_context(|| {
        format!(
            "cannot read {} (build it first: cargo build --release --workspace)",
            lib.display()
        )
    })?;
    std::fs::create_dir_all(out_dir)
        .with_context(|| format!("cannot create {}", out_dir.display()))?;
    let path = out_dir.join(format!("{}.fmu", entry.name));
    let file = std::fs::File::create(&path)
        .with_context(|| format!("cannot create {}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let files: [(String, Vec<u8>); 3] = [
        (
            "modelDescription.xml".into(),
            (entry.model_description)().into_bytes(),
        ),
        (format!("binaries/linux64/{}.so", entry.name), binary),
        (
            "documentation/index.html".into(),
            (entry.documentation)().into_bytes(),
        ),
    ];
    for (name, data) in files {
        zip.start_file(name.as_str(), opts)?;
        zip.write_all(&data)?;
    }
    zip.finish()?;
    Ok(path)
}
