//! The sampled controllers in the packaged systems (dist/, from
//! scripts/build.sh): `run` gives them its step as their `sample_period`
//! and the loop then settles within the design's own predicted settling
//! time; a step the controller was not designed for is refused with both
//! periods named; a `--set` of a plant parameter moves the controller's
//! copy, a copy that differs is warned about, and `--model-error` keeps
//! each value where it is named.

mod common;

use std::process::Output;

use common::dist;

fn run(args: &[&str]) -> Output {
    common::command("run", args)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The recorded columns of a run that must succeed, and its stderr.
fn columns(args: &[&str]) -> (Vec<String>, Vec<Vec<f64>>, String) {
    let o = run(args);
    let err = stderr(&o);
    assert!(o.status.success(), "run {args:?}: {err}");
    let text = String::from_utf8(o.stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols = vec![Vec::new(); header.len()];
    for line in lines {
        for (c, x) in cols.iter_mut().zip(line.split(',')) {
            c.push(x.parse::<f64>().unwrap());
        }
    }
    (header, cols, err)
}

fn column<'a>(header: &[String], cols: &'a [Vec<f64>], name: &str) -> &'a [f64] {
    let i = header.iter().position(|h| h == name).unwrap();
    &cols[i]
}

fn force_loop(extra: &[&str]) -> (Vec<String>, Vec<Vec<f64>>, String) {
    let ssp = dist("HydraulicForceLoop.ssp");
    let mut args = vec![
        ssp.to_str().unwrap(),
        "--record",
        "plant.force,ctrl.predicted_settling_time,ctrl.sample_period,ctrl.supply_pressure",
    ];
    args.extend_from_slice(extra);
    columns(&args)
}

#[test]
fn at_a_1_ms_step_the_controller_is_designed_for_1_ms_and_keeps_to_its_design() {
    // The case: 0.3 s of the E2 loop at a 1 ms step. Designed for
    // 0.1 ms and stepped at 1 ms, it peaked at 1336 N for the 100 N step.
    let (h, c, err) = force_loop(&["--step", "1e-3"]);
    let notes: Vec<&str> = err
        .lines()
        .filter(|l| l.contains("ctrl.sample_period = 0.001 s"))
        .collect();
    assert_eq!(notes.len(), 1, "one line says so: {err}");
    assert!(column(&h, &c, "ctrl.sample_period")
        .iter()
        .all(|&x| x == 1e-3));
    // The 1 ms design settles slowly (its predicted 2 % settling time is
    // longer than the run); what the tuning promises within the run is
    // overshoot <= 5 %.
    let ts = column(&h, &c, "ctrl.predicted_settling_time")[0];
    assert!(ts > 0.3, "predicted settling time {ts} s");
    let f = column(&h, &c, "plant.force");
    let peak = f.iter().cloned().fold(f64::MIN, f64::max);
    assert!(
        peak <= 105.0,
        "peak {peak} N over the 5 % the design allows"
    );
    assert!(f[f.len() - 1] > 80.0, "{} N at 0.3 s", f[f.len() - 1]);
    // Held off the end stop by a stiff load spring (its copy tied), the
    // 1 ms loop is followed to its predicted settling time: it keeps in
    // the 2 % band from 1.1 times it (10 % for the linearisation of the
    // orifice flows and one sample) to the end.
    let (h, c, _) = force_loop(&[
        "--step",
        "1e-3",
        "--stop",
        "1.5",
        "--set",
        "plant.load_stiffness=1e6",
    ]);
    let ts = column(&h, &c, "ctrl.predicted_settling_time")[0];
    assert!(ts < 1.2, "predicted settling time {ts} s");
    let (t, f) = (column(&h, &c, "time"), column(&h, &c, "plant.force"));
    let from = 1.1 * ts + 1e-3;
    let worst = t
        .iter()
        .zip(f)
        .filter(|(t, _)| **t >= from)
        .map(|(_, f)| (f - 100.0).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 2.0,
        "force leaves 100 N +- 2 % after {from} s by {worst} N"
    );
    // Without the runner's setting it, the 0.1 ms design's step is refused.
    let o = run(&[
        dist("HydraulicForceLoop.ssp").to_str().unwrap(),
        "--step",
        "1e-3",
        "--set",
        "ctrl.sample_period=1e-4",
    ]);
    let e = stderr(&o);
    assert!(!o.status.success());
    assert!(
        e.contains("communicationStepSize 0.001 s differs from sample_period 0.0001 s")
            && e.contains("set sample_period to the master's step"),
        "{e}"
    );
}

#[test]
fn a_controller_fmu_stepped_at_another_period_refuses_the_step_with_both_periods() {
    for fmu in [
        "HydraulicForceController.fmu",
        "ElectricTorqueController.fmu",
    ] {
        let path = dist(fmu);
        let o = run(&[
            path.to_str().unwrap(),
            "--step",
            "2e-4",
            "--set",
            "sample_period=1e-4",
            "--stop",
            "1e-3",
        ]);
        let e = stderr(&o);
        assert!(!o.status.success(), "{fmu}: {e}");
        assert!(e.contains("fmi2DoStep"), "{fmu}: {e}");
        assert!(
            e.contains("communicationStepSize 0.0002 s differs from sample_period 0.0001 s"),
            "{fmu}: {e}"
        );
        assert!(e.lines().count() <= 3, "{fmu}: a short error: {e}");
        // Alone, the FMU is given the run's step and steps.
        let ok = run(&[path.to_str().unwrap(), "--step", "2e-4", "--stop", "1e-3"]);
        assert!(ok.status.success(), "{fmu}: {}", stderr(&ok));
        assert!(stderr(&ok).contains("sample_period = 0.0002 s"), "{fmu}");
    }
}

#[test]
fn the_default_step_changes_nothing_and_says_nothing() {
    let (h, c, err) = force_loop(&[]);
    assert!(!err.contains("sample_period"), "{err}");
    assert!(!err.contains("warning"), "{err}");
    assert!(column(&h, &c, "ctrl.sample_period")
        .iter()
        .all(|&x| x == 1e-4));
}

#[test]
fn a_set_of_the_plant_supply_pressure_moves_the_controller_copy() {
    let (h, c, err) = force_loop(&["--set", "plant.supply_pressure=1e7"]);
    assert!(
        err.contains("--set plant.supply_pressure=1e7: also sets ctrl.supply_pressure to 1e7"),
        "{err}"
    );
    assert!(!err.contains("warning"), "{err}");
    assert!(column(&h, &c, "ctrl.supply_pressure")
        .iter()
        .all(|&x| x == 1e7));
    // The controller tuned on the plant it drives ends at the 100 N step
    // again; with its model left at 160 bar (--model-error) it ends
    // about 10 % off, as the issue found.
    let last = |c: &[Vec<f64>], h: &[String]| *column(h, c, "plant.force").last().unwrap();
    let tied = last(&c, &h);
    assert!((tied - 100.0).abs() < 0.5, "{tied} N at 0.3 s");
    let (h, c, _) = force_loop(&["--set", "plant.supply_pressure=1e7", "--model-error"]);
    let untied = last(&c, &h);
    assert!((untied - 100.0).abs() > 5.0, "{untied} N at 0.3 s");
}

#[test]
fn a_copy_that_differs_from_the_plant_is_warned_about_once() {
    let (_, _, err) = force_loop(&["--set", "ctrl.supply_pressure=1e7"]);
    let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("warning")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(
        warnings[0].contains("ctrl.supply_pressure = 1e7 but plant.supply_pressure = 1.6e7")
            && warnings[0].contains("--model-error"),
        "{err}"
    );
    // Two copies differing: still one warning, naming both.
    let (_, _, err) = force_loop(&[
        "--set",
        "ctrl.supply_pressure=1e7",
        "--set",
        "plant.load_mass=25",
        "--model-error",
    ]);
    assert!(!err.contains("warning"), "{err}");
    let ssp = dist("HydraulicForceLoop.ssp");
    let o = run(&[
        ssp.to_str().unwrap(),
        "--stop",
        "1e-3",
        "--set",
        "ctrl.supply_pressure=1e7,ctrl.load_mass=25",
    ]);
    let err = stderr(&o);
    let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("warning")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(
        warnings[0].contains("ctrl.load_mass = 25 but plant.load_mass = 50"),
        "{err}"
    );
}

#[test]
fn model_error_keeps_each_set_where_it_is_named_and_silences_the_warning() {
    let (h, c, err) = force_loop(&["--set", "plant.supply_pressure=1e7", "--model-error"]);
    assert!(!err.contains("also sets"), "{err}");
    assert!(!err.contains("warning"), "{err}");
    assert!(column(&h, &c, "ctrl.supply_pressure")
        .iter()
        .all(|&x| x == 16e6));
}

#[test]
fn a_sweep_over_a_plant_parameter_moves_its_copy_unless_model_error() {
    let ssp = dist("HydraulicForceLoop.ssp");
    let sweep = |extra: &[&str]| {
        let mut args = vec![
            ssp.to_str().unwrap(),
            "--vary",
            "plant.load_mass=25,100",
            "--metric",
            "final(plant.force)",
            "--stop",
            "0.02",
        ];
        args.extend_from_slice(extra);
        let o = common::command("sweep", &args);
        assert!(o.status.success(), "{}", stderr(&o));
        let err = stderr(&o);
        (String::from_utf8(o.stdout).unwrap(), err)
    };
    let (csv, err) = sweep(&[]);
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .starts_with("design,plant.load_mass,ctrl.load_mass,"),
        "{csv}"
    );
    assert!(csv.lines().nth(1).unwrap().starts_with("0,25,25,"), "{csv}");
    assert!(err.contains("also varies ctrl.load_mass"), "{err}");
    let (csv, err) = sweep(&["--model-error"]);
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .starts_with("design,plant.load_mass,final"),
        "{csv}"
    );
    assert!(!err.contains("also varies"), "{err}");
}
