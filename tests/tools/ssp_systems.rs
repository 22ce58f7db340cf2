//! Every shipped system (dist/*.ssp, from scripts/build.sh), read as a
//! foreign loader reads it and checked against the FMUs' own
//! modelDescription.xml: each component's ParameterSet carries the
//! system's name, no binding repeats an FMU start value, and every
//! controller parameter that has a plant variable's name (a parameter or
//! an unconnected input) is tied to it, with equal values.

mod common;

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::io::Read;
use std::path::Path;

use quick_xml::events::{BytesStart, Event};

/// The plant FMUs whose parameters controllers copy (from the models'
/// documentation: the controllers' model parameters have the plant's names).
const PLANTS: &[&str] = &[
    "HydraulicActuator",
    "ElectricActuator",
    "SeaPlant",
    "HydraulicCylinder",
    "LoadMass",
];

fn attr(e: &BytesStart, name: &str) -> Option<String> {
    e.attributes()
        .flatten()
        .find(|a| a.key.as_ref() == name.as_bytes())
        .map(|a| a.unescape_value().unwrap().into_owned())
}

fn local(e: &BytesStart) -> String {
    String::from_utf8(e.local_name().as_ref().to_vec()).unwrap()
}

#[derive(Debug, Clone)]
struct Var {
    causality: String,
    unit: Option<String>,
    start: Option<String>,
}

/// name -> causality, unit and start of an FMU's modelDescription.xml.
fn model_variables(fmu: &str) -> HashMap<String, Var> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../modelDescription")
        .join(format!("{fmu}.xml"));
    let xml = std::fs::read_to_string(&path).unwrap();
    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut out = HashMap::new();
    let mut current: Option<(String, String)> = None;
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) | Event::Empty(e) => match local(&e).as_str() {
                "ScalarVariable" => {
                    current = Some((
                        attr(&e, "name").unwrap(),
                        attr(&e, "causality").unwrap_or("local".into()),
                    ))
                }
                "Real" | "Integer" | "Boolean" | "Enumeration" => {
                    if let Some((name, causality)) = current.take() {
                        out.insert(
                            name,
                            Var {
                                causality,
                                unit: attr(&e, "unit").or_else(|| attr(&e, "declaredType")),
                                start: attr(&e, "start"),
                            },
                        );
                    }
                }
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    out
}

#[derive(Default)]
struct Ssd {
    name: String,
    /// component -> FMU model name
    components: BTreeMap<String, String>,
    /// (component, ParameterSet name, parameter, value text)
    bindings: Vec<(String, String, String, String)>,
    connected_inputs: BTreeSet<String>,
    /// (plant "component.variable", copy)
    ties: Vec<(String, String)>,
}

fn read_ssd(ssp: &Path) -> Ssd {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(ssp).unwrap()).unwrap();
    let mut xml = String::new();
    zip.by_name("SystemStructure.ssd")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut ssd = Ssd::default();
    let (mut component, mut set, mut parameter) = (String::new(), String::new(), String::new());
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) | Event::Empty(e) => match local(&e).as_str() {
                "SystemStructureDescription" => ssd.name = attr(&e, "name").unwrap(),
                "Component" => {
                    component = attr(&e, "name").unwrap();
                    let source = attr(&e, "source").unwrap();
                    let fmu = source
                        .trim_start_matches("resources/")
                        .trim_end_matches(".fmu");
                    ssd.components.insert(component.clone(), fmu.into());
                }
                "ParameterSet" => set = attr(&e, "name").unwrap(),
                "Parameter" => parameter = attr(&e, "name").unwrap(),
                "Real" | "Integer" | "Boolean" | "Enumeration" if !parameter.is_empty() => {
                    let value = attr(&e, "value").unwrap();
                    ssd.bindings.push((
                        component.clone(),
                        set.clone(),
                        std::mem::take(&mut parameter),
                        value,
                    ));
                }
                "Connection" => {
                    ssd.connected_inputs.insert(format!(
                        "{}.{}",
                        attr(&e, "endElement").unwrap(),
                        attr(&e, "endConnector").unwrap()
                    ));
                }
                "Tie" => ssd
                    .ties
                    .push((attr(&e, "parameter").unwrap(), attr(&e, "copy").unwrap())),
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    ssd
}

fn shipped_systems() -> Vec<std::path::PathBuf> {
    let dir = common::dist("");
    let mut out: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ssp"))
        .collect();
    out.sort();
    assert!(out.len() >= 5, "{out:?}");
    out
}

fn same_value(a: &str, b: &str) -> bool {
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

#[test]
fn every_parameter_set_is_named_after_its_system_and_binds_no_default() {
    for ssp in shipped_systems() {
        let ssd = read_ssd(&ssp);
        let mut vars = HashMap::new();
        for (c, fmu) in &ssd.components {
            vars.insert(c.clone(), model_variables(fmu));
        }
        for (c, set, p, value) in &ssd.bindings {
            assert_eq!(set, &ssd.name, "{}: {c}'s ParameterSet", ssd.name);
            let start = vars[c][p].start.as_deref().unwrap_or("");
            assert!(
                !same_value(value, start),
                "{}: {c}.{p} = {value} repeats the FMU's start value",
                ssd.name
            );
        }
    }
}

#[test]
fn every_controller_copy_of_a_plant_variable_is_tied_to_it_with_an_equal_value() {
    for ssp in shipped_systems() {
        let ssd = read_ssd(&ssp);
        let vars: HashMap<String, HashMap<String, Var>> = ssd
            .components
            .iter()
            .map(|(c, fmu)| (c.clone(), model_variables(fmu)))
            .collect();
        let value = |path: &str| -> String {
            let (c, p) = path.split_once('.').unwrap();
            ssd.bindings
                .iter()
                .find(|(bc, _, bp, _)| bc == c && bp == p)
                .map(|b| b.3.clone())
                .or_else(|| vars[c][p].start.clone())
                .unwrap()
        };
        let ties: BTreeSet<(String, String)> = ssd.ties.iter().cloned().collect();
        let mut expected = BTreeSet::new();
        for (ctrl, fmu) in &ssd.components {
            if !fmu.ends_with("Controller") {
                continue;
            }
            for (name, v) in &vars[ctrl] {
                if v.causality != "parameter" {
                    continue;
                }
                for (plant, pfmu) in &ssd.components {
                    if !PLANTS.contains(&pfmu.as_str()) {
                        continue;
                    }
                    let Some(pv) = vars[plant].get(name) else {
                        continue;
                    };
                    let path = format!("{plant}.{name}");
                    let free_input =
                        pv.causality == "input" && !ssd.connected_inputs.contains(&path);
                    if (pv.causality == "parameter" || free_input) && pv.unit == v.unit {
                        expected.insert((path, format!("{ctrl}.{name}")));
                    }
                }
            }
        }
        let missing: Vec<_> = expected.difference(&ties).collect();
        assert!(
            missing.is_empty(),
            "{}: untied copies {missing:?}",
            ssd.name
        );
        assert!(!ties.is_empty(), "{}: no ties", ssd.name);
        for (parameter, copy) in &ties {
            assert!(
                same_value(&value(parameter), &value(copy)),
                "{}: {copy} = {} but {parameter} = {}",
                ssd.name,
                value(copy),
                value(parameter)
            );
        }
    }
}
