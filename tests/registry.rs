//! The registry (`actuator_fmus::models::for_each_fmu`) is the one list of
//! FMUs. Packaging, model-description generation, the tests that run a
//! check for every FMU, the fuzz targets and the benchmarks iterate over it,
//! so they cannot miss one; what cannot iterate over it - the cdylib crates
//! under fmus/ and the committed modelDescription/ files - is checked here
//! against it.

use std::collections::BTreeSet;
use std::path::Path;

use actuator_fmus::models::fmu_names;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn registered() -> BTreeSet<String> {
    fmu_names().into_iter().map(String::from).collect()
}

/// The `[lib] name` of a cdylib crate's Cargo.toml.
fn lib_name(manifest: &str) -> Option<String> {
    let lib = manifest.split("[lib]").nth(1)?;
    let line = lib.lines().find(|l| l.trim_start().starts_with("name"))?;
    Some(line.split('"').nth(1)?.to_string())
}

#[test]
fn every_registered_fmu_has_its_cdylib_crate_and_no_other_exists() {
    let mut crates = BTreeSet::new();
    for entry in std::fs::read_dir(root().join("fmus")).unwrap() {
        let dir = entry.unwrap().path();
        let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap();
        let name =
            lib_name(&manifest).unwrap_or_else(|| panic!("{}: no [lib] name", dir.display()));
        assert!(
            manifest.contains("crate-type = [\"cdylib\"]"),
            "{}: not a cdylib",
            dir.display()
        );
        let lib = std::fs::read_to_string(dir.join("src/lib.rs")).unwrap();
        let export = format!("export_fmu!(actuator_fmus::models::{name})");
        assert!(
            lib.contains(&export),
            "{}/src/lib.rs does not {export}",
            dir.display()
        );
        crates.insert(name);
    }
    assert_eq!(crates, registered(), "fmus/*/ against the registry");
}

#[test]
fn every_registered_fmu_has_a_committed_model_description_and_no_other_exists() {
    let committed: BTreeSet<String> = std::fs::read_dir(root().join("modelDescription"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        committed,
        registered(),
        "modelDescription/*.xml against the registry"
    );
}

#[test]
fn registered_names_are_unique() {
    let names = fmu_names();
    assert_eq!(names.len(), registered().len(), "{names:?}");
}
