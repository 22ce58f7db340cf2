//! The packaged HydraulicActuator.fmu loaded and stepped by rust-fmi's
//! importer (the `fmi` crate), which we did not write. Needs dist/ from
//! scripts/build.sh.

use std::path::PathBuf;
use std::sync::Mutex;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiStatus};

/// Collects what the FMU logs: rust-fmi forwards fmi2 logger calls to `log`.
struct Capture(Mutex<Vec<String>>);

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        self.0.lock().unwrap().push(record.args().to_string());
    }
    fn flush(&self) {}
}

static LOG: Capture = Capture(Mutex::new(Vec::new()));

fn logged() -> String {
    LOG.0.lock().unwrap().join("\n")
}

fn fmu() -> Fmi2Import {
    let _ = log::set_logger(&LOG).map(|()| log::set_max_level(log::LevelFilter::Trace));
    let path = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../dist/HydraulicActuator.fmu"
    ));
    assert!(
        path.exists(),
        "{} missing: run scripts/build.sh",
        path.display()
    );
    fmi::import::from_path::<Fmi2Import>(&path).expect("import")
}

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variables
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{name}"))
        .value_reference
}

#[test]
fn imported_fmu_reaches_the_orifice_balance_velocity() {
    let import = fmu();
    let mut inst = import
        .instantiate_cs("imported", false, true)
        .expect("instantiate");
    assert_eq!(inst.get_version(), "2.0");
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_real(&[vr(&import, "position_start")], &[0.01])
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.set_real(&[vr(&import, "valve_command")], &[0.2])
        .unwrap();
    let mut t = 0.0;
    for _ in 0..400 {
        inst.do_step(t, 1e-3, true).unwrap();
        t += 1e-3;
    }
    let mut v = [0.0];
    inst.get_real(&[vr(&import, "velocity")], &mut v).unwrap();
    // c v^2 + B v - A_a p_s = 0 with c = (A_a^3 + A_b^3) / (K_v u)^2 (see tests/hydraulic_physics.rs).
    let (aa, ab) = (
        std::f64::consts::PI * 0.016f64.powi(2) / 4.0,
        std::f64::consts::PI * (0.016f64.powi(2) - 0.01f64.powi(2)) / 4.0,
    );
    let kv = 4.1667e-5 / 3.5e6f64.sqrt() * 0.2;
    let c = (aa.powi(3) + ab.powi(3)) / (kv * kv);
    let expected = (-700.0 + (700.0f64.powi(2) + 4.0 * c * aa * 16e6).sqrt()) / (2.0 * c);
    assert!(
        (v[0] - expected).abs() < 1e-3 * expected,
        "{} vs {expected}",
        v[0]
    );
    inst.terminate().unwrap();
}

#[test]
fn imported_fmu_rolls_back_and_reports_errors() {
    let import = fmu();
    let mut inst = import
        .instantiate_cs("rollback", false, true)
        .expect("instantiate");
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.set_real(&[vr(&import, "valve_command")], &[-0.4])
        .unwrap();
    inst.do_step(0.0, 0.01, true).unwrap();
    let saved = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    let out = [vr(&import, "force"), vr(&import, "position")];
    inst.do_step(0.01, 0.02, true).unwrap();
    let mut first = [0.0; 2];
    inst.get_real(&out, &mut first).unwrap();

    inst.set_fmu_state(&saved).ok().unwrap();
    inst.do_step(0.01, 0.02, true).unwrap();
    let mut again = [0.0; 2];
    inst.get_real(&out, &mut again).unwrap();
    assert_eq!(first, again);

    let restored = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.set_fmu_state(&restored).ok().unwrap();
    inst.do_step(0.01, 0.02, true).unwrap();
    inst.get_real(&out, &mut again).unwrap();
    assert_eq!(first, again);

    // Errors come back as statuses with a message naming the problem.
    assert!(inst.set_real(&[4242], &[1.0]).is_err());
    assert!(
        logged().contains("unknown value reference 4242"),
        "{}",
        logged()
    );
    assert!(inst
        .set_real(&[vr(&import, "valve_command")], &[f64::NAN])
        .is_err());
    assert!(logged().contains("valve_command"));
    assert!(inst.do_step(0.03, -1.0, true).is_err());
    assert!(logged().contains("communicationStepSize"));
    // And the instance carries on.
    inst.do_step(0.03, 0.01, true).unwrap();
}
