//! `actuator-fmus run --input FILE.csv`: a recorded closed-loop run
//! replayed into the plant alone reproduces the plant's signals bit for
//! bit; linear and hold interpolation between rows give what they say;
//! every malformed file is a one-line error.

mod common;

use std::process::Output;

use common::dist;

fn run(args: &[&str]) -> Output {
    common::command("run", args)
}

fn ok(args: &[&str]) -> String {
    common::ok("run", args)
}

/// The CSV's columns as text, by header.
fn columns(csv: &str) -> Vec<(String, Vec<String>)> {
    let mut lines = csv.lines();
    let mut cols: Vec<(String, Vec<String>)> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|h| (h.to_string(), Vec::new()))
        .collect();
    for l in lines {
        for (c, v) in cols.iter_mut().zip(l.split(',')) {
            c.1.push(v.to_string());
        }
    }
    cols
}

fn column<'a>(cols: &'a [(String, Vec<String>)], name: &str) -> &'a [String] {
    &cols.iter().find(|c| c.0 == name).unwrap().1
}

#[test]
fn a_recorded_run_replays_into_the_plant_exactly() {
    let ssp = dist("SeaImpedanceLoop.ssp");
    let plant = dist("SeaPlant.fmu");
    let recorded = ok(&[
        ssp.to_str().unwrap(),
        "--record",
        "ctrl.motor_current,plant.joint_angle,plant.spring_torque,plant.motor_velocity",
    ]);
    let cols = columns(&recorded);
    let time = column(&cols, "time");
    let current = column(&cols, "ctrl.motor_current");
    assert_eq!(time.len(), 5001);
    // The controller's command, as the plant's input file.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("current.csv");
    let mut text = String::from("time,motor_current\n");
    for (t, i) in time.iter().zip(current) {
        text.push_str(&format!("{t},{i}\n"));
    }
    std::fs::write(&file, text).unwrap();
    for interpolation in ["hold", "linear"] {
        let replay = ok(&[
            plant.to_str().unwrap(),
            "--stop",
            "0.5",
            "--step",
            "1e-4",
            "--input",
            file.to_str().unwrap(),
            "--interpolation",
            interpolation,
            "--record",
            "joint_angle,spring_torque,motor_velocity,motor_current",
        ]);
        let r = columns(&replay);
        assert_eq!(column(&r, "time"), time);
        assert_eq!(column(&r, "motor_current"), current, "{interpolation}");
        for s in ["joint_angle", "spring_torque", "motor_velocity"] {
            assert_eq!(
                column(&r, s),
                column(&cols, &format!("plant.{s}")),
                "{interpolation}: {s}"
            );
        }
    }
    // A different input gives a different run: the file is what drives it.
    let other = ok(&[
        plant.to_str().unwrap(),
        "--stop",
        "0.5",
        "--step",
        "1e-4",
        "--set",
        "motor_current=1",
        "--record",
        "joint_angle",
    ]);
    assert_ne!(
        column(&columns(&other), "joint_angle"),
        column(&cols, "plant.joint_angle")
    );
}

#[test]
fn linear_and_hold_between_rows() {
    let plant = dist("SeaPlant.fmu");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("ramp.csv");
    std::fs::write(
        &file,
        "time,motor_current,external_torque\n0,0,2\n0.1,1,4\n",
    )
    .unwrap();
    let values = |interpolation: &str| {
        let out = ok(&[
            plant.to_str().unwrap(),
            "--stop",
            "0.1",
            "--step",
            "0.025",
            "--input",
            file.to_str().unwrap(),
            "--interpolation",
            interpolation,
            "--record",
            "motor_current,external_torque",
        ]);
        let cols = columns(&out);
        let parse = |n| -> Vec<f64> {
            column(&cols, n)
                .iter()
                .map(|x| x.parse().unwrap())
                .collect()
        };
        (parse("motor_current"), parse("external_torque"))
    };
    let close = |a: &[f64], b: &[f64]| {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-14)
    };
    // (Times are k h: 3 x 0.025 = 0.07500000000000001, hence a tolerance.)
    let (i, tau) = values("linear");
    assert!(close(&i, &[0.0, 0.25, 0.5, 0.75, 1.0]), "{i:?}");
    assert!(close(&tau, &[2.0, 2.5, 3.0, 3.5, 4.0]), "{tau:?}");
    let (i, tau) = values("hold");
    assert_eq!(i, [0.0, 0.0, 0.0, 0.0, 1.0]);
    assert_eq!(tau, [2.0, 2.0, 2.0, 2.0, 4.0]);
}

#[test]
fn bad_input_files_are_one_clear_line() {
    let ssp = dist("SeaImpedanceLoop.ssp");
    let ssp = ssp.to_str().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let good_rows = "0,0\n0.5,1\n";
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            write(
                "typo.csv",
                &format!("time,plant.external_torqe\n{good_rows}"),
            ),
            vec![
                "column \"plant.external_torqe\" names no input",
                "did you mean external_torque",
            ],
        ),
        (
            write(
                "param.csv",
                &format!("time,ctrl.natural_frequency\n{good_rows}"),
            ),
            vec!["names no input", "Real parameter [Hz]"],
        ),
        (
            write(
                "output.csv",
                &format!("time,plant.joint_angle\n{good_rows}"),
            ),
            vec!["names no input", "Real output"],
        ),
        (
            write(
                "driven.csv",
                &format!("time,plant.motor_current\n{good_rows}"),
            ),
            vec!["driven by ctrl.motor_current"],
        ),
        (
            write("nobody.csv", &format!("time,nobody.x\n{good_rows}")),
            vec!["no component \"nobody\""],
        ),
        (
            write(
                "order.csv",
                "time,plant.external_torque\n0,0\n0.3,1\n0.2,1\n0.5,0\n",
            ),
            vec!["not increasing at line 4", "t = 0.2 s after 0.3 s"],
        ),
        (
            write("short.csv", "time,plant.external_torque\n0,0\n0.4,1\n"),
            vec!["from 0 s to 0.4 s does not cover the run from 0 s to 0.5 s"],
        ),
        (
            write("late.csv", "time,plant.external_torque\n0.1,0\n0.5,1\n"),
            vec!["does not cover the run"],
        ),
        (
            write("text.csv", "time,plant.external_torque\n0,zero\n0.5,1\n"),
            vec!["line 2", "\"zero\" is not a finite number"],
        ),
        (
            write(
                "notime.csv",
                &format!("t,plant.external_torque\n{good_rows}"),
            ),
            vec!["the first column must be time"],
        ),
        (
            write("ragged.csv", "time,plant.external_torque\n0,0\n0.5\n"),
            vec!["line 3"],
        ),
        (
            dir.path().join("missing.csv").to_str().unwrap().to_string(),
            vec!["cannot open", "missing.csv"],
        ),
    ];
    for (file, expected) in &cases {
        let o = run(&[ssp, "--input", file]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{file}: {err}");
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{file}: one line expected:\n{err}");
        assert!(lines[0].starts_with("error: --input"), "{err}");
        for e in expected {
            assert!(err.contains(e), "{file}: {e:?} not in {err:?}");
        }
        assert!(o.stdout.is_empty());
    }
}
