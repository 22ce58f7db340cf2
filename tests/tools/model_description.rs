//! The generated model descriptions: committed files are current, parse with
//! an independent FMI schema reader, and say what the declarations say.

use std::str::FromStr;

use actuator_fmus::fmi2::{Causality, FmuModel, Kind};
use actuator_fmus::models::{
    AngleSensor, ElectricActuator, ElectricTorqueController, ForceSensor, HydraulicActuator,
    HydraulicCylinder, HydraulicForceController, HydraulicPowerUnit, LoadMass, PositionSensor,
    PressureSensor, ReferenceSignal, RotationalLoad, SeaImpedanceController, SeaPlant,
    TorqueSensor,
};
use actuator_fmus_tools::packaging::all_fmus;
use fmi::fmi2::schema::Fmi2ModelDescription;
use fmi2_export::model_description::{guid, model_description_xml};

#[test]
fn committed_model_descriptions_are_current() {
    for fmu in all_fmus() {
        let path = format!(
            "{}/../modelDescription/{}.xml",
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
    // Every output is listed in <Outputs>, in order, depending directly on
    // the inputs it declares as feedthrough (most on none).
    let outputs: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].causality == Causality::Output)
        .collect();
    assert!(xml.contains("<Outputs>"));
    for i in outputs {
        let deps: Vec<String> = fmi2_export::model_description::feedthrough_indices(vars, i)
            .iter()
            .map(|k| (k + 1).to_string())
            .collect();
        assert!(xml.contains(&format!(
            "<Unknown index=\"{}\" dependencies=\"{}\"/>",
            i + 1,
            deps.join(" ")
        )));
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
    check_model::<HydraulicCylinder>();
    check_model::<LoadMass>();
    check_model::<HydraulicPowerUnit>();
    check_model::<RotationalLoad>();
    check_model::<AngleSensor>();
    check_model::<PositionSensor>();
    check_model::<ForceSensor>();
    check_model::<TorqueSensor>();
    check_model::<PressureSensor>();
    assert_eq!(
        all_fmus().len(),
        16,
        "a new FMU needs a check_model line here"
    );
}

#[test]
fn hydraulic_actuator_description_is_consistent() {
    // The documented names and units a master relies on.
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
    // pressure_a_start = alpha * pressure_b_start: diameters and p_b0, and
    // start_in_equilibrium, which replaces it by (A_b p_b0 - F_ext(0)) / A_a
    // (seen at the generic point, where external_force is not 0).
    let vars = HydraulicActuator::variables();
    let idx = |n: &str| vars.iter().position(|v| v.name == n).unwrap();
    let deps = fmi2_export::model_description::initial_dependencies::<HydraulicActuator>();
    let (_, d) = deps
        .iter()
        .find(|(i, _)| *i == idx("pressure_a_start"))
        .unwrap();
    let mut want = vec![
        idx("piston_diameter"),
        idx("rod_diameter"),
        idx("pressure_b_start"),
        idx("start_in_equilibrium"),
    ];
    want.sort();
    assert_eq!(d, &want);
    let (_, d) = deps.iter().find(|(i, _)| *i == idx("velocity")).unwrap();
    assert!(
        d.is_empty(),
        "the load starts at rest whatever the parameters"
    );
}

/// A start-valued HydraulicForceController with `reals` set, initialised:
/// K_p in use, or None when initialisation fails.
fn force_controller_kp(reals: &[(&str, f64)], auto_tune: bool) -> Option<f64> {
    type M = HydraulicForceController;
    let vars = M::variables();
    let var = |n: &str| vars.iter().find(|v| v.name == n).unwrap();
    let mut m = actuator_fmus::fmi2::instance::Simulation::<M>::with_start_values().model;
    for &(name, x) in reals {
        let Kind::Real { set: Some(set), .. } = var(name).kind else {
            panic!("{name} is not a settable Real")
        };
        set(&mut m, x);
    }
    let Kind::Boolean { set: Some(set), .. } = var("auto_tune").kind else {
        panic!("auto_tune")
    };
    set(&mut m, auto_tune);
    m.validate().ok()?;
    m.initialize().ok()?;
    let Kind::Real { get, .. } = var("proportional_gain_used").kind else {
        panic!("proportional_gain_used")
    };
    Some(get(&m))
}

#[test]
fn tuned_gains_list_every_parameter_because_the_search_jumps() {
    // The tuned K_p comes from a discrete search: a small change of a
    // parameter usually keeps the same grid design, a large one moves it.
    let k0 = force_controller_kp(&[], true).unwrap();
    let stiff = force_controller_kp(&[("load_stiffness", 1e5)], true).unwrap();
    assert!(
        (stiff / k0).ln().abs() > 2f64.ln(),
        "K_p {k0} at 0 N/m and {stiff} at 1e5 N/m"
    );
    // With auto_tune off the manual gains are used: they are dependencies too.
    let manual = force_controller_kp(&[("proportional_gain", 3e-5)], false).unwrap();
    assert_eq!(manual, 3e-5);

    let vars = HydraulicForceController::variables();
    let parameters: Vec<usize> = (0..vars.len())
        .filter(|&k| vars[k].causality == Causality::Parameter)
        .collect();
    let deps = fmi2_export::model_description::initial_dependencies::<HydraulicForceController>();
    let searched: Vec<_> = deps.iter().filter(|(i, _)| vars[*i].searched).collect();
    assert_eq!(searched.len(), 9, "the nine tuned values");
    for (i, d) in searched {
        assert_eq!(d, &parameters, "{}", vars[*i].name);
    }
}
