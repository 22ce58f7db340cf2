//! `actuator-fmus info` on the packaged files (dist/, from scripts/build.sh):
//! its JSON against each archive's modelDescription.xml and
//! SystemStructure.ssd read here, independently, event by event with
//! quick-xml's reader (not the tool's serde structs); every variable and
//! attribute. The text names every variable; errors are one line.

mod common;

use std::collections::HashMap;
use std::io::Read;
use std::path::Path;

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use serde_json::Value;

use common::{command, dist, ok};

type Attrs = HashMap<String, String>;
/// An enumeration item: name, value, description.
type ItemAttrs = (String, i64, Option<String>);

fn attrs(e: &BytesStart) -> Attrs {
    e.attributes()
        .map(|a| {
            let a = a.unwrap();
            (
                String::from_utf8(a.key.as_ref().to_vec()).unwrap(),
                a.unescape_value().unwrap().into_owned(),
            )
        })
        .collect()
}

/// Every element of a document as (path of element names, attributes), in
/// document order.
fn elements(xml: &str) -> Vec<(Vec<String>, Attrs)> {
    let mut reader = Reader::from_str(xml);
    let mut path: Vec<String> = Vec::new();
    let mut out = Vec::new();
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) => {
                path.push(String::from_utf8(e.name().as_ref().to_vec()).unwrap());
                out.push((path.clone(), attrs(&e)));
            }
            Event::Empty(e) => {
                let mut p = path.clone();
                p.push(String::from_utf8(e.name().as_ref().to_vec()).unwrap());
                out.push((p, attrs(&e)));
            }
            Event::End(_) => {
                path.pop();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    out
}

fn zip_member(bytes: &[u8], name: &str) -> Vec<u8> {
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut out = Vec::new();
    zip.by_name(name).unwrap().read_to_end(&mut out).unwrap();
    out
}

/// An attribute's text against the JSON value of the variable's type.
fn same_value(ty: &str, text: Option<&String>, json: &Value, what: &str) {
    let Some(text) = text else {
        assert!(json.is_null(), "{what}: {json} where the file has none");
        return;
    };
    match ty {
        "Real" => assert_eq!(
            json.as_f64(),
            Some(text.parse::<f64>().unwrap()),
            "{what}: {json} vs {text}"
        ),
        "Integer" | "Enumeration" => assert_eq!(
            json.as_i64(),
            Some(text.parse::<i64>().unwrap()),
            "{what}: {json} vs {text}"
        ),
        "Boolean" => assert_eq!(json.as_bool(), Some(text == "true"), "{what}"),
        _ => assert_eq!(json.as_str(), Some(text.as_str()), "{what}"),
    }
}

fn same_text(text: Option<&String>, json: &Value, what: &str) {
    assert_eq!(json.as_str(), text.map(String::as_str), "{what}");
}

/// `info --json` of an FMU (`report`) against the archive's bytes.
fn check_fmu(report: &Value, fmu: &[u8]) {
    let xml = String::from_utf8(zip_member(fmu, "modelDescription.xml")).unwrap();
    let els = elements(&xml);
    let at = |name: &str| -> Vec<&Attrs> {
        els.iter()
            .filter(|(p, _)| p.last().is_some_and(|n| n == name))
            .map(|(_, a)| a)
            .collect()
    };
    let root = at("fmiModelDescription")[0];
    let name = root["modelName"].clone();
    for (key, attr) in [
        ("model_name", "modelName"),
        ("description", "description"),
        ("fmi_version", "fmiVersion"),
        ("guid", "guid"),
        ("author", "author"),
        ("version", "version"),
        ("license", "license"),
        ("generation_tool", "generationTool"),
        ("generation_date_and_time", "generationDateAndTime"),
    ] {
        same_text(root.get(attr), &report[key], &format!("{name} {attr}"));
    }
    let mut interfaces = Vec::new();
    for i in ["CoSimulation", "ModelExchange"] {
        if !at(i).is_empty() {
            interfaces.push(i);
        }
    }
    assert_eq!(report["interfaces"], serde_json::json!(interfaces));
    let experiment = at("DefaultExperiment")[0];
    for (key, attr) in [
        ("start_time", "startTime"),
        ("stop_time", "stopTime"),
        ("step_size", "stepSize"),
        ("tolerance", "tolerance"),
    ] {
        same_value(
            "Real",
            experiment.get(attr),
            &report["default_experiment"][key],
            &format!("{name} DefaultExperiment {attr}"),
        );
    }
    // Platforms: the binaries/ folders holding a file.
    let zip = zip::ZipArchive::new(std::io::Cursor::new(fmu)).unwrap();
    let mut platforms: Vec<String> = zip
        .file_names()
        .filter(|n| n.starts_with("binaries/") && !n.ends_with('/'))
        .map(|n| n.split('/').nth(1).unwrap().to_string())
        .collect();
    platforms.sort();
    platforms.dedup();
    assert!(platforms.contains(&"linux64".to_string()));
    assert_eq!(report["platforms"], serde_json::json!(platforms));

    // Unit definitions and simple types, for what a variable inherits.
    let mut display_units: HashMap<String, Vec<Value>> = HashMap::new();
    let mut types: HashMap<String, (&Attrs, Vec<ItemAttrs>)> = HashMap::new();
    for (i, (p, a)) in els.iter().enumerate() {
        let parent = |k: usize| {
            &els[..i]
                .iter()
                .rev()
                .find(|(q, _)| q.len() == p.len() - k)
                .unwrap()
                .1
        };
        match p.last().unwrap().as_str() {
            "DisplayUnit" => display_units
                .entry(parent(1)["name"].clone())
                .or_default()
                .push(serde_json::json!({
                    "name": a["name"],
                    "factor": a.get("factor").map_or(1.0, |f| f.parse::<f64>().unwrap()),
                    "offset": a.get("offset").map_or(0.0, |f| f.parse::<f64>().unwrap()),
                })),
            "Real" | "Integer" | "Enumeration" if p.len() == 4 && p[1] == "TypeDefinitions" => {
                types.insert(parent(1)["name"].clone(), (a, Vec::new()));
            }
            "Item" => {
                let t = types.get_mut(&parent(2)["name"]).unwrap();
                t.1.push((
                    a["name"].clone(),
                    a["value"].parse().unwrap(),
                    a.get("description").cloned(),
                ));
            }
            _ => {}
        }
    }

    let scalars: Vec<usize> = (0..els.len())
        .filter(|&i| els[i].0.last().unwrap() == "ScalarVariable")
        .collect();
    let vars = report["variables"].as_array().unwrap();
    assert_eq!(vars.len(), scalars.len(), "{name}: number of variables");
    let mut checked = 0;
    for (v, &i) in vars.iter().zip(&scalars) {
        let sv = &els[i].1;
        let (tp, t) = &els[i + 1];
        assert_eq!(
            tp.len(),
            els[i].0.len() + 1,
            "type element of {}",
            sv["name"]
        );
        let ty = tp.last().unwrap().as_str();
        let what = format!("{name}.{}", sv["name"]);
        assert_eq!(v["name"], sv["name"].as_str());
        assert_eq!(
            v["value_reference"].as_u64(),
            Some(sv["valueReference"].parse().unwrap())
        );
        let or = |k: &str, d: &str| sv.get(k).cloned().unwrap_or_else(|| d.to_string());
        assert_eq!(v["causality"], or("causality", "local").as_str(), "{what}");
        assert_eq!(
            v["variability"],
            or("variability", "continuous").as_str(),
            "{what}"
        );
        same_text(sv.get("initial"), &v["initial"], &format!("{what} initial"));
        same_text(
            sv.get("description"),
            &v["description"],
            &format!("{what} description"),
        );
        assert_eq!(v["type"], ty, "{what}");
        same_text(
            t.get("declaredType"),
            &v["declared_type"],
            &format!("{what} declaredType"),
        );
        let declared = t.get("declaredType").map(|d| &types[d]);
        let inherited = |k: &str| t.get(k).or_else(|| declared.and_then(|d| d.0.get(k)));
        for (key, attr) in [
            ("quantity", "quantity"),
            ("unit", "unit"),
            ("display_unit", "displayUnit"),
        ] {
            same_text(inherited(attr), &v[key], &format!("{what} {attr}"));
        }
        for attr in ["min", "max", "nominal"] {
            same_value(ty, inherited(attr), &v[attr], &format!("{what} {attr}"));
        }
        same_value(ty, t.get("start"), &v["start"], &format!("{what} start"));
        let units = inherited("unit")
            .and_then(|u| display_units.get(u))
            .cloned();
        assert_eq!(
            v["display_units"],
            Value::Array(units.unwrap_or_default()),
            "{what} display units"
        );
        if ty == "Enumeration" {
            let items: Vec<Value> = declared
                .unwrap()
                .1
                .iter()
                .map(|(n, val, d)| serde_json::json!({"name": n, "value": val, "description": d}))
                .collect();
            assert!(!items.is_empty());
            assert_eq!(v["items"], Value::Array(items), "{what} items");
        } else {
            assert!(v.get("items").is_none(), "{what}");
        }
        checked += 1;
    }
    assert_eq!(checked, scalars.len());
}

fn json(file: &Path, extra: &[&str]) -> Value {
    let mut args = vec![file.to_str().unwrap(), "--json"];
    args.extend(extra);
    serde_json::from_str(&ok("info", &args)).unwrap()
}

#[test]
fn json_of_every_packaged_fmu_matches_its_model_description() {
    // The registry, not a list kept here, says which FMUs there are.
    let names = actuator_fmus::models::fmu_names();
    assert!(!names.is_empty());
    for name in names {
        let path = dist(&format!("{name}.fmu"));
        let report = json(&path, &[]);
        assert_eq!(report["model_name"], name);
        check_fmu(&report, &std::fs::read(&path).unwrap());
    }
}

#[test]
fn text_names_every_variable_and_keeps_to_100_columns() {
    for name in actuator_fmus::models::fmu_names() {
        let path = dist(&format!("{name}.fmu"));
        let text = ok("info", &[path.to_str().unwrap()]);
        let report = json(&path, &[]);
        for v in report["variables"].as_array().unwrap() {
            let n = v["name"].as_str().unwrap();
            assert!(
                text.lines().any(|l| l.split_whitespace().next() == Some(n)),
                "{name}: no row for {n}"
            );
        }
        for l in text.lines() {
            assert!(
                l.chars().count() <= 100,
                "{name}: {} columns: {l}",
                l.chars().count()
            );
        }
        assert!(text.contains(report["guid"].as_str().unwrap()));
    }
}

/// `info --json` of an SSP against its SystemStructure.ssd and the FMUs it
/// carries.
fn check_ssp(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    let report = json(path, &[]);
    let ssd = String::from_utf8(zip_member(&bytes, "SystemStructure.ssd")).unwrap();
    let els = elements(&ssd);
    let root = &els[0].1;
    assert_eq!(report["system"], root["name"].as_str());
    let components: Vec<&Attrs> = els
        .iter()
        .filter(|(p, _)| p.last().unwrap() == "ssd:Component")
        .map(|(_, a)| a)
        .collect();
    let listed = report["components"].as_array().unwrap();
    assert_eq!(listed.len(), components.len());
    for (c, a) in listed.iter().zip(&components) {
        assert_eq!(c["name"], a["name"].as_str());
        assert_eq!(c["source"], a["source"].as_str());
        check_fmu(&c["fmu"], &zip_member(&bytes, &a["source"]));
        // --component: that component's FMU alone.
        let one = json(path, &["--component", a["name"].as_str()]);
        assert_eq!(one, c["fmu"]);
    }
    let connections: Vec<Value> = els
        .iter()
        .filter(|(p, _)| p.last().unwrap() == "ssd:Connection")
        .map(|(_, a)| {
            serde_json::json!({
                "from_component": a["startElement"], "from_variable": a["startConnector"],
                "to_component": a["endElement"], "to_variable": a["endConnector"],
            })
        })
        .collect();
    assert!(!connections.is_empty());
    assert_eq!(report["connections"], Value::Array(connections));
    // Inline parameter values, each under its component.
    let mut bindings = Vec::new();
    let mut component = String::new();
    for (i, (p, a)) in els.iter().enumerate() {
        match p.last().unwrap().as_str() {
            "ssd:Component" => component = a["name"].clone(),
            "ssv:Parameter" => {
                let (tp, t) = &els[i + 1];
                let value = match tp.last().unwrap().as_str() {
                    "ssv:Real" => serde_json::json!(t["value"].parse::<f64>().unwrap()),
                    "ssv:Integer" => serde_json::json!(t["value"].parse::<i64>().unwrap()),
                    "ssv:Boolean" => serde_json::json!(t["value"] == "true"),
                    _ => serde_json::json!(t["value"]),
                };
                bindings.push((
                    component.clone(),
                    a["name"].clone(),
                    value,
                    t.get("unit").cloned(),
                ));
            }
            _ => {}
        }
    }
    let listed = report["parameter_bindings"].as_array().unwrap();
    assert_eq!(listed.len(), bindings.len());
    for (b, (c, n, value, unit)) in listed.iter().zip(&bindings) {
        assert_eq!(
            (b["component"].as_str(), b["variable"].as_str()),
            (Some(c.as_str()), Some(n.as_str()))
        );
        assert_eq!(&b["value"], value, "{c}.{n}");
        same_text(unit.as_ref(), &b["unit"], &format!("{c}.{n} unit"));
        // The FMU start value shown beside it is the component's own.
        let fmu = &report["components"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["name"] == c.as_str())
            .unwrap()["fmu"];
        let var = fmu["variables"]
            .as_array()
            .unwrap()
            .iter()
            .find(|v| v["name"] == n.as_str())
            .unwrap();
        assert_eq!(b["fmu_start"], var["start"]);
    }
    let text = ok("info", &[path.to_str().unwrap()]);
    for c in &components {
        assert!(text.contains(&format!("== component {} (", c["name"])));
    }
    for (c, n, _, _) in &bindings {
        assert!(
            text.lines().any(|l| {
                let w: Vec<&str> = l.split_whitespace().collect();
                w.len() >= 2 && w[0] == c && w[1] == n
            }),
            "no binding row {c} {n}"
        );
    }
}

#[test]
fn json_of_every_packaged_ssp_matches_its_system_structure() {
    for system in actuator_fmus_tools::packaging::systems::all_systems() {
        check_ssp(&dist(&format!("{}.ssp", system.name)));
    }
}

#[test]
fn errors_are_one_line() {
    let ssp = dist("HydraulicForceLoop.ssp");
    let fmu = dist("LoadMass.fmu");
    for (args, says) in [
        (vec!["no/such.fmu"], "cannot open no/such.fmu"),
        (
            vec![ssp.to_str().unwrap(), "--component", "nope"],
            "has no such component",
        ),
        (
            vec![fmu.to_str().unwrap(), "--component", "plant"],
            "applies to .ssp files",
        ),
        (vec!["Cargo.toml"], "expected a .fmu or .ssp file"),
    ] {
        let o = command("info", &args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(o.stdout.is_empty());
    }
    let dir = tempfile::tempdir().unwrap();
    let fake = dir.path().join("fake.fmu");
    std::fs::write(&fake, "not a zip").unwrap();
    let o = command("info", &[fake.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("not a zip archive") && err.trim_end().lines().count() == 1,
        "{err}"
    );
}

#[test]
fn a_reader_that_stops_early_ends_it_quietly() {
    use std::io::BufRead;
    let fmu = dist("HydraulicActuator.fmu");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_actuator-fmus"))
        .args(["info", fmu.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    std::io::BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    // The pipe closes here, as `| head -1` closes it.
    let o = child.wait_with_output().unwrap();
    assert_eq!(first.trim(), "HydraulicActuator (FMI 2.0)");
    assert!(o.status.success(), "{:?}", o.status);
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
