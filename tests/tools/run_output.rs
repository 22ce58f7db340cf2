//! What `actuator-fmus run` and `sweep` leave behind and print, on the
//! packaged files (dist/): output files replaced only by a run that
//! succeeded, `--output-interval` rows that are the every-step run's rows,
//! values with units, a closed pipe, SIGTERM, argument errors, and a step
//! that does not divide the run.

mod common;

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::dist;

fn run(args: &[&str]) -> Output {
    common::command("run", args)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_failed_run_or_sweep_leaves_the_previous_file_byte_for_byte() {
    let ssp = dist("HydraulicForceLoop.ssp");
    let ssp = ssp.to_str().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("good.csv");
    let out_s = out.to_str().unwrap();
    let o = run(&[ssp, "--record", "plant.force", "--out", out_s]);
    assert!(o.status.success(), "{}", stderr(&o));
    let good = std::fs::read(&out).unwrap();
    assert!(good.len() > 10_000, "{} bytes", good.len());
    // The rod as wide as the piston: refused by the plant in initialisation.
    let o = run(&[
        ssp,
        "--set",
        "plant.rod_diameter=0.05",
        "--record",
        "plant.force",
        "--out",
        out_s,
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(std::fs::read(&out).unwrap(), good);
    // A sweep whose metric names no variable: refused before writing.
    let o = common::command(
        "sweep",
        &[
            ssp,
            "--vary",
            "ctrl.compensation_gain=0,1",
            "--metric",
            "final(plant.forse)",
            "--out",
            out_s,
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--metric signal plant.forse"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read(&out).unwrap(), good);
    // No temporary file stays beside it.
    assert_eq!(listing(dir.path()), ["good.csv"]);
    // A sweep that succeeds replaces it.
    let o = common::command(
        "sweep",
        &[
            ssp,
            "--vary",
            "ctrl.compensation_gain=0,1",
            "--metric",
            "final(plant.force)",
            "--out",
            out_s,
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with("design,ctrl.compensation_gain,final_plant.force"),
        "{text}"
    );
    assert_eq!(listing(dir.path()), ["good.csv"]);
}

#[test]
fn a_closed_pipe_ends_the_run_quietly_with_status_0() {
    // Every output of the SEA loop for 0.5 s: about 1 MB, far more than a
    // pipe holds, so the run is still writing when the reader goes.
    let mut child = Command::new(env!("CARGO_BIN_EXE_actuator-fmus"))
        .args(["run", dist("SeaImpedanceLoop.ssp").to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with("time,"), "{first}");
    // The reader is dropped here, as `head -1` exits.
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stderr(&o), "");
}

/// CSV lines of a run of the hydraulic loop.
fn loop_lines(extra: &[&str]) -> Vec<String> {
    let ssp = dist("HydraulicForceLoop.ssp");
    let mut args = vec![ssp.to_str().unwrap()];
    args.extend_from_slice(extra);
    common::ok("run", &args).lines().map(String::from).collect()
}

#[test]
fn output_interval_rows_are_every_nth_row_of_the_every_step_run() {
    let every = loop_lines(&["--step", "1e-4"]);
    let tenth = loop_lines(&["--step", "1e-4", "--output-interval", "1e-3"]);
    assert_eq!(every.len(), 3002, "header and 3001 rows");
    assert_eq!(tenth.len(), 302);
    assert_eq!(tenth[0], every[0]);
    for (k, line) in tenth[1..].iter().enumerate() {
        assert_eq!(*line, every[1 + 10 * k], "row {k}");
    }
    assert!(tenth[301].starts_with("0.3,"), "{}", tenth[301]);
    // Not a multiple of the step: refused, naming both.
    let o = run(&[
        dist("HydraulicForceLoop.ssp").to_str().unwrap(),
        "--output-interval",
        "1.5e-4",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("--output-interval 0.00015") && err.contains("step 0.0001 s"),
        "{err}"
    );
    assert!(o.stdout.is_empty());
}

#[test]
fn set_values_take_the_units_the_variable_declares() {
    let record = ["--record", "plant.force,plant.pressure_a", "--stop", "0.05"];
    let with = |set: &str| {
        let mut args = vec!["--set", set];
        args.extend_from_slice(&record);
        loop_lines(&args)
    };
    let pa = with("plant.supply_pressure=1.6e7");
    assert_eq!(with("plant.supply_pressure=160 bar"), pa);
    assert_eq!(with("plant.supply_pressure=16 MPa"), pa);
    // Not the default: the unit really is converted.
    assert_ne!(with("plant.supply_pressure=100 bar"), pa);
    assert_eq!(
        with("plant.supply_pressure=100 bar"),
        with("plant.supply_pressure=1e7")
    );
    assert_eq!(
        with("plant.rod_diameter=5 mm"),
        with("plant.rod_diameter=0.005")
    );
    let o = run(&[
        dist("HydraulicForceLoop.ssp").to_str().unwrap(),
        "--set",
        "plant.supply_pressure=160 psi",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("unknown unit \"psi\"") && err.contains("takes Pa, bar, MPa"),
        "{err}"
    );
}

#[test]
fn argument_errors_are_one_line_with_status_1() {
    let ssp = dist("SeaImpedanceLoop.ssp");
    let ssp = ssp.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (
            &["run", ssp, "--step", "-1e-4"],
            "--step -0.0001: must be a positive number of seconds",
        ),
        (
            &["run", ssp, "--stop", "-1"],
            "--stop -1: must be after the start time",
        ),
        (&["run", ssp, "--stpe", "1e-3"], "did you mean --step"),
        (&["run", ssp, "--step"], "--step"),
        (&["run", ssp, "--step", "fast"], "invalid value 'fast'"),
        (&["run"], "required"),
        (&["runn", ssp], "did you mean run"),
        (&[], "a command is needed"),
        (&["sweep", ssp, "--threads", "-2"], "--threads"),
    ];
    for (args, expected) in cases {
        let o = Command::new(env!("CARGO_BIN_EXE_actuator-fmus"))
            .args(*args)
            .output()
            .unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(
            err.lines().count(),
            1,
            "{args:?}: one line expected:\n{err}"
        );
        assert!(
            err.starts_with("error: ") && err.contains(expected),
            "{args:?}: {expected:?} not in {err}"
        );
        assert!(o.stdout.is_empty(), "{args:?}");
    }
    for args in [&["--help"][..], &["run", "--help"], &["--version"]] {
        let o = Command::new(env!("CARGO_BIN_EXE_actuator-fmus"))
            .args(args)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        assert!(!o.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn sigterm_removes_the_unpacked_fmus_and_the_temporary_output() {
    let tmp = tempfile::tempdir().unwrap();
    let out_dir = tempfile::tempdir().unwrap();
    let out = out_dir.path().join("long.csv");
    // Long enough to be stepping when the signal comes (about 10 s).
    let mut child = Command::new(env!("CARGO_BIN_EXE_actuator-fmus"))
        .args([
            "run",
            dist("HydraulicForceLoop.ssp").to_str().unwrap(),
            "--stop",
            "1000",
            "--record",
            "plant.force",
            "--out",
            out.to_str().unwrap(),
        ])
        .env("TMPDIR", tmp.path())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the three unpacked FMUs and the temporary output file.
    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        let unpacked = listing(tmp.path())
            .iter()
            .filter(|n| n.starts_with("fmi-rs"))
            .count();
        if unpacked == 3 && listing(out_dir.path()).len() == 1 {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "no run started: {:?}",
            listing(tmp.path())
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(200));
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(143));
    assert_eq!(listing(tmp.path()), Vec::<String>::new());
    assert_eq!(listing(out_dir.path()), Vec::<String>::new());
}

#[test]
fn a_step_that_does_not_divide_the_run_says_how_it_ends() {
    let fmu = dist("SeaPlant.fmu");
    let o = run(&[
        fmu.to_str().unwrap(),
        "--stop",
        "0.25",
        "--step",
        "0.1",
        "--record",
        "joint_angle",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("the last step is shortened to 0.05 s to end at 0.25 s"),
        "{err}"
    );
    let text = String::from_utf8(o.stdout).unwrap();
    let times: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(times, ["0", "0.1", "0.2", "0.25"]);
    // A step that divides the run says nothing of the kind.
    let o = run(&[
        fmu.to_str().unwrap(),
        "--stop",
        "0.3",
        "--step",
        "0.1",
        "--record",
        "joint_angle",
    ]);
    assert!(!stderr(&o).contains("shortened"), "{}", stderr(&o));
}
