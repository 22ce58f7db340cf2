//! The generated model descriptions: committed files are current, parse with
//! an independent FMI schema reader, and say what the declarations say.

use std::str::FromStr;

use actuator_fmus::fmi2::{Causality, FmuModel, Kind};
use actuator_fmus::model_description::{guid, model_description_xml};
use actuator_fmus::models::{
    ElectricActuator, ElectricTorqueController, HydraulicActuator, HydraulicForceController,
    ReferenceSignal, SeaImpedanceController, SeaPlant,
};
use actuator_fmus::packaging::all_fmus;
use fmi::fmi2::schema::Fmi2ModelDescription;

#[test]
fn committed_model_descriptions_are_current() {
    for fmu in all_fmus() {
        let path = format!(
            "{}/modelDescription/{}.xml",
            env!("CARGO_MANIFEST_DIR"),
            fmu.name
        );
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == (fmu.model_description)(),
            "{path} is stale: run `cargo run --release -- model-description` and commit it"
        );
    }
}

fn check_model<M: FmuModel>() {
    let xml = model_description_xml::<M>();
    let md = Fmi2ModelDescription::from_str(&xml).expect("rust-fmi's schema parses it");
    assert_eq!(md.guid, guid::<M>());
    assert_eq!(md.model_name, M::NAME);
    let cs = md.co_simulation.as_ref().expect("CoSimulation element");
    assert_eq!(cs.model_identifier, M::NAME);

    let vars = M::variables();
    // Value references unique per base type; names unique.
    let mut seen = std::collections::HashSet::new();
    for v in vars {
        assert!(
            seen.insert((v.base_type(), v.value_reference)),
            "duplicate vr {}",
            v.value_reference
        );
        assert!(!v.description.is_empty(), "{} has no description", v.name);
        if let Kind::Real {
            unit,
            display_unit,
            start,
            ..
        } = v.kind
        {
            if let Some(d) = display_unit {
                assert!(
                    unit.display_unit(d).is_some(),
                    "{}: display unit {d} not defined for {}",
                    v.name,
                    unit.name
                );
            }
            // Parameters and inputs need a start value; outputs must not have one.
            assert_eq!(
                start.is_some(),
                v.is_known_at_start(),
                "{} start value",
                v.name
            );
        }
    }
    let names: std::collections::HashSet<_> = vars.iter().map(|v| v.name).collect();
    assert_eq!(names.len(), vars.len());
    assert_eq!(md.model_variables.variables.len(), vars.len());
    // Every output is listed in <Outputs>, in order.
    let outputs: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].causality == Causality::Output)
        .map(|i| i + 1)
        .collect();
    assert!(xml.contains("<Outputs>"));
    for i in outputs {
        assert!(xml.contains(&format!("<Unknown index=\"{i}\" dependencies=\"\"/>")));
    }
}

#[test]
fn every_model_description_is_consistent() {
    check_model::<HydraulicActuator>();
    check_model::<ElectricActuator>();
    check_model::<HydraulicForceController>();
    check_model::<ElectricTorqueController>();
    check_model::<SeaPlant>();
    check_model::<SeaImpedanceController>();
    check_model::<ReferenceSignal>();
    assert_eq!(
        all_fmus().len(),
        7,
        "a new FMU needs a check_model line here"
    );
}

#[test]
fn hydraulic_actuator_description_is_consistent() {
    // SPEC names and units a master relies on.
    let xml = model_description_xml::<HydraulicActuator>();
    for (name, unit) in [
        ("valve_command", "1"),
        ("external_force", "N"),
        ("force", "N"),
        ("position", "m"),
        ("pressure_a", "Pa"),
        ("hydraulic_stiffness", "N/m"),
        ("nominal_flow", "m3/s"),
        ("load_damping", "N.s/m"),
    ] {
        let at = xml
            .find(&format!("name=\"{name}\""))
            .unwrap_or_else(|| panic!("{name} missing"));
        let rest = &xml[at..];
        let end = rest.find("</ScalarVariable>").unwrap();
        assert!(
            rest[..end].contains(&format!("unit=\"{unit}\"")),
            "{name} unit"
        );
    }
}

#[test]
fn initial_pressure_a_depends_on_what_alpha_and_pb_depend_on() {
    // pressure_a_start = alpha * pressure_b_start: diameters and p_b0 only.
    let vars = HydraulicActuator::variables();
    let idx = |n: &str| vars.iter().position(|v| v.name == n).unwrap();
    let deps = actuator_fmus::model_description::initial_dependencies::<HydraulicActuator>();
    let (_, d) = deps
        .iter()
        .find(|(i, _)| *i == idx("pressure_a_start"))
        .unwrap();
    let mut want = vec![
        idx("piston_diameter"),
        idx("rod_diameter"),
        idx("pressure_b_start"),
    ];
    want.sort();
    assert_eq!(d, &want);
    let (_, d) = deps.iter().find(|(i, _)| *i == idx("velocity")).unwrap();
    assert!(
        d.is_empty(),
        "the load starts at rest whatever the parameters"
    );
}
