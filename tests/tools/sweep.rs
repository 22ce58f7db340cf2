//! `actuator-fmus sweep` on the packaged systems (dist/, from
//! scripts/build.sh): design lists (grid order, Latin hypercube strata and
//! seeds), results that depend neither on the thread count, nor on reusing
//! FMU instances (fmi2Reset, saved initial states) instead of fresh ones,
//! nor on splitting the design list with --range; failing designs become
//! error rows while the sweep goes on; bad requests are one-line errors.
//! The metrics themselves are checked against numpy on the recorded
//! signals in tests/python/test_sweep.py.

mod common;

use std::process::Output;

use common::dist;

fn sweep(args: &[&str]) -> Output {
    common::command("sweep", args)
}

/// Standard output of a sweep that must succeed.
fn ok(args: &[&str]) -> String {
    common::ok("sweep", args)
}

fn rows(csv: &str) -> Vec<Vec<String>> {
    let mut r = csv::Reader::from_reader(csv.as_bytes());
    let mut out = vec![r.headers().unwrap().iter().map(String::from).collect()];
    out.extend(
        r.records()
            .map(|x| x.unwrap().iter().map(String::from).collect()),
    );
    out
}

#[test]
fn a_grid_is_the_product_of_the_lists_first_outermost() {
    let ssp = dist("SeaImpedanceLoop.ssp");
    let text = ok(&[
        ssp.to_str().unwrap(),
        "--vary",
        "ctrl.gain_mode=manual,critically_damped",
        "--vary",
        "ctrl.natural_frequency,reference.amplitude=10:20:3",
        "--list",
    ]);
    let r = rows(&text);
    assert_eq!(
        r[0],
        [
            "design",
            "ctrl.gain_mode",
            "ctrl.natural_frequency",
            "reference.amplitude"
        ]
    );
    let got: Vec<String> = r[1..].iter().map(|x| x.join(",")).collect();
    assert_eq!(
        got,
        [
            "0,manual,10,10",
            "1,manual,15,15",
            "2,manual,20,20",
            "3,critically_damped,10,10",
            "4,critically_damped,15,15",
            "5,critically_damped,20,20",
        ]
    );
}

#[test]
fn a_latin_hypercube_uses_each_stratum_once_and_its_seed_reproduces_it() {
    let ssp = dist("SeaImpedanceLoop.ssp");
    let ssp = ssp.to_str().unwrap();
    let list = |seed: &str| {
        ok(&[
            ssp,
            "--vary",
            "ctrl.natural_frequency=8:20",
            "--vary",
            "ctrl.gain_scale=0.5:1.5",
            "--samples",
            "40",
            "--seed",
            seed,
            "--list",
        ])
    };
    let a = list("5");
    assert_eq!(a, list("5"));
    assert_ne!(a, list("6"));
    let r = rows(&a);
    assert_eq!(r.len(), 41);
    for (col, (lo, hi)) in [(1, (8.0, 20.0)), (2, (0.5, 1.5))] {
        let mut strata: Vec<usize> = r[1..]
            .iter()
            .map(|x| {
                let v: f64 = x[col].parse().unwrap();
                assert!((lo..hi).contains(&v), "{v}");
                ((v - lo) / (hi - lo) * 40.0) as usize
            })
            .collect();
        strata.sort_unstable();
        assert_eq!(strata, (0..40).collect::<Vec<_>>(), "column {col}");
    }
}

/// A sweep with good designs and two kinds of failure between them: a value
/// the FMU refuses (negative inertia) and a step that fails (the critically
/// damped gains of 1000 Hz diverge after about 0.15 s).
fn mixed(extra: &[&str]) -> String {
    let ssp = dist("SeaImpedanceLoop.ssp");
    let mut args = mixed_args(&ssp);
    args.extend_from_slice(extra);
    ok(&args)
}

fn mixed_args(ssp: &std::path::Path) -> Vec<&str> {
    vec![
        ssp.to_str().unwrap(),
        "--vary",
        "ctrl.natural_frequency=12,1000,16",
        "--vary",
        "plant.joint_inertia=0.3,-1,0.6",
        "--metric",
        "overshoot(plant.joint_angle,reference.signal)",
        "--metric",
        "ts=settling_time(plant.joint_angle,reference.signal)",
        "--metric",
        "peak(ctrl.motor_current)",
        "--stop",
        "0.3",
        // The controller's model keeps its inertia (not varied with the plant's).
        "--model-error",
    ]
}

#[test]
fn failing_designs_become_error_rows_and_the_sweep_goes_on() {
    let text = mixed(&["--threads", "1"]);
    let r = rows(&text);
    assert_eq!(
        r[0],
        [
            "design",
            "ctrl.natural_frequency",
            "plant.joint_inertia",
            "overshoot_plant.joint_angle",
            "ts",
            "peak_ctrl.motor_current",
            "error"
        ]
    );
    assert_eq!(r.len(), 10);
    for row in &r[1..] {
        let (f, inertia) = (row[1].as_str(), row[2].as_str());
        let error = &row[6];
        if inertia == "-1" {
            assert!(error.contains("plant (SeaPlant)"), "{error}");
            assert!(error.contains("joint_inertia"), "{error}");
            assert!(error.contains("physical range"), "{error}");
        } else if f == "1000" {
            assert!(error.contains("fmi2DoStep"), "{error}");
            assert!(error.contains("ctrl (SeaImpedanceController)"), "{error}");
        } else {
            assert!(error.is_empty(), "{row:?}");
            for m in &row[3..6] {
                let v: f64 = m.parse().unwrap();
                assert!(v.is_finite() && v >= 0.0, "{row:?}");
            }
            continue;
        }
        assert!(row[3..6].iter().all(|m| m.is_empty()), "{row:?}");
        assert!(!error.contains('\n'));
    }
    // The good designs differ: the parameters reach the FMUs.
    assert_ne!(r[1][3], r[7][3]);
}

#[test]
fn threads_reuse_and_ranges_do_not_change_a_byte() {
    let one = mixed(&["--threads", "1"]);
    assert_eq!(one, mixed(&["--threads", "2"]));
    assert_eq!(one, mixed(&["--threads", "2", "--fresh"]));
    let first = mixed(&["--range", "0:4"]);
    let second = mixed(&["--range", "4:9"]);
    let mut parts = first.clone();
    parts.push_str(second.split_once('\n').unwrap().1);
    assert_eq!(one, parts);
    assert_eq!(mixed(&["--range", "3:3"]).lines().count(), 1);
}

/// `--serve` with `requests` on standard input: (success, stdout, stderr).
fn serve(requests: &str) -> (bool, String, String) {
    use std::io::Write;
    let ssp = dist("SeaImpedanceLoop.ssp");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_actuator-fmus"))
        .arg("sweep")
        .args(mixed_args(&ssp))
        .arg("--serve")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(requests.as_bytes())
        .unwrap();
    let o = child.wait_with_output().unwrap();
    let text = |b: Vec<u8>| String::from_utf8(b).unwrap();
    (o.status.success(), text(o.stdout), text(o.stderr))
}

#[test]
fn a_serving_process_answers_each_range_with_the_sweeps_rows() {
    // What scripts/perf/dask_sweep.py relies on: the count and block, the
    // header, then per request the rows of --range, each answer ended by an
    // empty line; a range asked again (its FMU states now restored) gives
    // the same rows.
    let one = mixed(&["--threads", "1"]);
    let (header, all) = one.split_once('\n').unwrap();
    let lines: Vec<&str> = all.lines().collect();
    let part = |a: usize, b: usize| {
        lines[a..b]
            .iter()
            .map(|l| format!("{l}\n"))
            .collect::<String>()
    };
    let (ok, out, err) = serve("0:4\n\n4:9\n2:3\n");
    assert!(ok, "{err}");
    let expected = format!(
        "designs=9 block=3\n{header}\n\n{}\n{}\n{}\n",
        part(0, 4),
        part(4, 9),
        part(2, 3)
    );
    assert_eq!(out, expected);
    assert!(err.contains("serve: 10 designs"), "{err}");
    // A range outside the list stops the process with a one-line error.
    let (ok, out, err) = serve("0:1\n5:99\n");
    assert!(!ok);
    assert_eq!(out.matches("\n\n").count(), 2, "{out}");
    assert!(
        err.contains("--range 5:99: needs 0 <= START <= END <= 9"),
        "{err}"
    );
}

#[test]
fn a_reused_controller_state_is_the_freshly_tuned_one() {
    // The auto-tuned controller is initialised once per compensation gain
    // and its state restored for the other masses (on 2 threads also from
    // the other thread's serialised state): same CSV as fresh instances
    // for every design.
    let ssp = dist("HydraulicForceLoop.ssp");
    let args = |fresh: bool, threads: &str| {
        let mut a = vec![
            ssp.to_str().unwrap().to_string(),
            "--vary".into(),
            "ctrl.compensation_gain=0,1".into(),
            "--vary".into(),
            "plant.load_mass=25,100".into(),
            "--metric".into(),
            "final(plant.force)".into(),
            "--metric".into(),
            "rise_time(plant.force,reference.signal)".into(),
            "--stop".into(),
            "0.1".into(),
            "--threads".into(),
            threads.into(),
            // The controllers' model keeps 50 kg: one tuning per gain.
            "--model-error".into(),
        ];
        if fresh {
            a.push("--fresh".into());
        }
        a
    };
    let run = |fresh, threads| {
        let a = args(fresh, threads);
        let o = sweep(&a.iter().map(String::as_str).collect::<Vec<_>>());
        assert!(o.status.success());
        (
            String::from_utf8(o.stdout).unwrap(),
            String::from_utf8(o.stderr).unwrap(),
        )
    };
    let (fresh, _) = run(true, "1");
    for threads in ["1", "2"] {
        let (reused, log) = run(false, threads);
        assert_eq!(reused, fresh);
        // Each of the 2 controllers, 2 plants and the reference is
        // initialised once, whatever the thread count, and the 4 designs x
        // 3 FMUs restore their states.
        assert!(
            log.contains("(5 FMU initialisations, 12 restored from saved states"),
            "{log}"
        );
    }
}

#[test]
fn bad_requests_are_one_clear_line() {
    let ssp = dist("SeaImpedanceLoop.ssp");
    let ssp = ssp.to_str().unwrap();
    let m = "--metric=max(plant.joint_angle)";
    let cases: &[(&[&str], &[&str])] = &[
        (&[ssp, m], &["nothing to sweep", "--vary"]),
        (
            &[ssp, "--vary", "ctrl.natural_freqency=1,2", m],
            &["--vary", "did you mean natural_frequency"],
        ),
        (
            &[ssp, "--vary", "plant.joint_angle=1,2", m],
            &["joint_angle", "only parameters and inputs"],
        ),
        (
            &[ssp, "--vary", "ctrl.joint_angle_measured=1,2", m],
            &["driven by plant.joint_angle"],
        ),
        (
            &[ssp, "--vary", "ctrl.natural_frequency=1:2", m],
            &["needs a count"],
        ),
        (
            &[
                ssp,
                "--vary",
                "ctrl.natural_frequency=1,2",
                "--samples",
                "4",
                m,
            ],
            &["with --samples every --vary is a range"],
        ),
        (
            &[ssp, "--vary", "ctrl.gain_mode=fast", m],
            &["gain_mode", "critically_damped (1), manual (2)"],
        ),
        (
            &[ssp, "--vary", "ctrl.natural_frequency=1,2"],
            &["no metrics", "--metric"],
        ),
        (
            &[
                ssp,
                "--vary",
                "ctrl.natural_frequency=1,2",
                "--metric",
                "wobble(plant.joint_angle)",
            ],
            &["KIND one of", "settling_time"],
        ),
        (
            &[
                ssp,
                "--vary",
                "ctrl.natural_frequency=1,2",
                "--metric",
                "max(plant.torque)",
            ],
            &["--metric signal plant.torque", "no variable"],
        ),
        (
            &[ssp, "--vary", "ctrl.natural_frequency=1,2", m, m],
            &["used twice", "NAME="],
        ),
        (
            &[
                ssp,
                "--vary",
                "ctrl.natural_frequency=1,2",
                m,
                "--range",
                "1:5",
            ],
            &["--range 1:5", "<= 2"],
        ),
    ];
    for (args, expected) in cases {
        let o = sweep(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{args:?}: one line expected:\n{err}");
        assert!(lines[0].starts_with("error: "), "{err}");
        for e in *expected {
            assert!(err.contains(e), "{args:?}: {e:?} not in {err:?}");
        }
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn a_propagated_start_sweeps_as_single_runs_do() {
    // --first-inputs propagated initialises every FMU with its connected
    // inputs (no saved state reused): each row's metrics are those of
    // `run` with the same option and values.
    let ssp = dist("HydraulicForceLoop.ssp");
    let ssp = ssp.to_str().unwrap();
    let common = ["--first-inputs", "propagated", "--stop", "0.05"];
    let mut args = vec![
        ssp,
        "--vary",
        "ctrl.compensation_gain=0,1",
        "--metric",
        "final(ctrl.valve_command)",
        "--metric",
        "max(plant.force)",
        "--threads",
        "2",
    ];
    args.extend_from_slice(&common);
    let r = rows(&ok(&args));
    for (row, c) in r[1..].iter().zip(["0", "1"]) {
        let set = format!("ctrl.compensation_gain={c}");
        let mut run = vec![
            ssp,
            "--set",
            &set,
            "--record",
            "ctrl.valve_command,plant.force",
        ];
        run.extend_from_slice(&common);
        let text = common::ok("run", &run);
        let cols: Vec<Vec<f64>> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        let last = cols.last().unwrap();
        let peak = cols.iter().map(|c| c[2]).fold(f64::MIN, f64::max);
        assert_eq!(row[2].parse::<f64>().unwrap(), last[1], "{row:?}");
        assert_eq!(row[3].parse::<f64>().unwrap(), peak, "{row:?}");
    }
}
