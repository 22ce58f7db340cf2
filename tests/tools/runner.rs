//! `actuator-fmus run` on the packaged SEA impedance loop (dist/, from
//! scripts/build.sh): the step settles where the linear S(14) model says,
//! both master orders agree closely, overrides take effect, and every error
//! is one clear line with a non-zero exit and no panic or backtrace.

mod common;

use std::process::Output;

use common::dist;

use actuator_fmus::analysis::step::step_response;
use actuator_fmus::control::sea_gains::critically_damped_gains;
use actuator_fmus::control::sea_loop::{LoopDynamics, SeaLoop};
use actuator_fmus::physics::sea;

fn run(args: &[&str]) -> Output {
    common::command("run", args)
}

struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn column(&self, name: &str) -> Vec<f64> {
        let i = self
            .header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header));
        self.rows.iter().map(|r| r[i]).collect()
    }
}

fn parse_csv(text: &str) -> Csv {
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
        .collect();
    Csv { header, rows }
}

/// Run the SEA loop and read the CSV it writes.
fn sea_loop(extra: &[&str]) -> Csv {
    let ssp = dist("SeaImpedanceLoop.ssp");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let mut args = vec![
        ssp.to_str().unwrap(),
        "--record",
        "plant.joint_angle,reference.signal,ctrl.motor_current",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    parse_csv(&std::fs::read_to_string(&out).unwrap())
}

const STEP_TIME: f64 = 0.05;
const AMPLITUDE: f64 = 0.1;

/// Time after the step of the last sample outside the 2 % band.
fn settling_time(t: &[f64], y: &[f64], y_final: f64) -> f64 {
    let t0 = t[0];
    let last_out = t
        .iter()
        .zip(y)
        .filter(|(_, v)| (*v - y_final).abs() > 0.02 * y_final.abs())
        .map(|(t, _)| *t)
        .fold(t0, f64::max);
    last_out - t0
}

#[test]
fn the_step_settles_at_the_steady_state_of_the_linear_sea_model() {
    let csv = sea_loop(&[]);
    let (t, q) = (csv.column("time"), csv.column("plant.joint_angle"));
    assert_eq!(t.len(), 5001);
    assert_eq!(*t.last().unwrap(), 0.5);
    // The reference is the SSP's step: 0 before 0.05 s, 0.1 rad from it on.
    let r = csv.column("reference.signal");
    assert_eq!(r[499], 0.0);
    assert_eq!(r[500], AMPLITUDE);
    // Linear model of S(14) with the FMU's filters and gains; the delays
    // do not change the DC gain.
    let model = sea::Parameters::UT_SEA;
    let gains = critically_damped_gains(&model, 14.0).unwrap();
    let lp = SeaLoop::new(model, gains, LoopDynamics::default());
    let steady = AMPLITUDE * lp.closed_loop_without_delays().dc_gain();
    assert!((steady - AMPLITUDE).abs() < 1e-9, "DC gain {steady}");
    let last = *q.last().unwrap();
    assert!(
        (last - steady).abs() < 1e-5 * AMPLITUDE,
        "final {last} vs {steady}"
    );
    let k = t.iter().position(|&x| x >= STEP_TIME).unwrap();
    let after: Vec<f64> = t[k..].iter().map(|x| x - STEP_TIME).collect();
    let settle = settling_time(&after, &q[k..], steady);
    let linear = step_response(
        &lp.closed_loop_without_delays(),
        after[after.len() - 1],
        1e-4,
    )
    .unwrap();
    let lin = settling_time(&linear.t, &linear.y, 1.0);
    let dev = q[k..]
        .iter()
        .zip(&linear.y)
        .map(|(q, y)| (q / AMPLITUDE - y).abs())
        .fold(0.0, f64::max);
    println!(
        "2 % settling {settle:.4} s after the step, delay-free linear S(14) {lin:.4} s; \
         largest deviation from its step {:.2} % of the step; final {last}",
        dev * 100.0
    );
    // Measured 0.1016 s against 0.1039 s: the FMUs' three 0.5 ms delays
    // and 0.1 ms sampling, which the delay-free model leaves out, make the
    // loop 2.2 % faster; allowed 1 % to 3.5 % faster. The deviation from
    // the linear step, measured 2.83 % of the step, is allowed 3.5 %.
    // (A 10 % larger damping gain B_q in the controller settles in
    // 0.1064 s, 2.4 % slower than the model, and fails.)
    let faster = (lin - settle) / lin;
    assert!(
        (0.01..0.035).contains(&faster),
        "settling time {settle} s, linear model {lin} s: {:.2} % faster",
        faster * 100.0
    );
    assert!(dev < 0.035, "deviation from the linear step {dev}");
    assert!(q.iter().all(|v| v.is_finite()));
}

#[test]
fn jacobi_and_gauss_seidel_differ_by_a_fraction_of_the_step() {
    let j = sea_loop(&["--order", "jacobi"]).column("plant.joint_angle");
    let g = sea_loop(&["--order", "gauss-seidel"]).column("plant.joint_angle");
    let diff = j
        .iter()
        .zip(&g)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "max |Jacobi - Gauss-Seidel| = {diff:.2e} rad ({:.2} % of the step)",
        100.0 * diff / AMPLITUDE
    );
    // One communication step (0.1 ms) of command delay less: measured
    // about 0.6 % of the step.
    assert!(diff > 0.0, "the orders should not coincide");
    assert!(diff < 0.02 * AMPLITUDE, "{diff}");
}

#[test]
fn overrides_change_the_loop() {
    let rise = |csv: Csv| {
        let (t, q) = (csv.column("time"), csv.column("plant.joint_angle"));
        let i = q.iter().position(|v| *v >= 0.9 * AMPLITUDE).unwrap();
        t[i] - STEP_TIME
    };
    let slow = rise(sea_loop(&["--set", "ctrl.natural_frequency=12"]));
    let fast = rise(sea_loop(&["--set", "ctrl.natural_frequency=20"]));
    assert!(
        fast < slow,
        "f_n 20 Hz rises in {fast} s, 12 Hz in {slow} s"
    );
    // The step of the SSP can be moved and resized from the command line.
    let csv = sea_loop(&[
        "--set",
        "reference.amplitude=0.2,reference.start_time=0.1",
        "--stop",
        "0.2",
        "--step",
        "1e-3",
    ]);
    let (t, r) = (csv.column("time"), csv.column("reference.signal"));
    assert_eq!(t.len(), 201);
    assert_eq!(r[99], 0.0);
    assert_eq!(r[100], 0.2);
}

#[test]
fn a_single_fmu_runs_with_every_output_recorded_by_default() {
    let fmu = dist("SeaPlant.fmu");
    let o = run(&[
        fmu.to_str().unwrap(),
        "--set",
        "motor_current=1",
        "--stop",
        "0.01",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = parse_csv(&String::from_utf8(o.stdout).unwrap());
    assert_eq!(csv.rows.len(), 101);
    for name in ["spring_torque", "joint_angle", "motor_velocity"] {
        assert!(csv.header.iter().any(|h| h == name), "{:?}", csv.header);
    }
    assert!(*csv.column("motor_velocity").last().unwrap() > 0.0);
}

/// Each bad invocation: exit 1, nothing on stdout, one `error:` line that
/// contains every expected fragment, and no panic or backtrace.
#[test]
fn errors_are_one_clear_line_with_a_non_zero_exit() {
    let ssp = dist("SeaImpedanceLoop.ssp");
    let ssp = ssp.to_str().unwrap();
    let plant = dist("SeaPlant.fmu");
    let plant = plant.to_str().unwrap();
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["dist/NoSuchSystem.ssp"],
            &["cannot open", "NoSuchSystem.ssp"],
        ),
        (&["Cargo.toml"], &["expected a .ssp or .fmu"]),
        (
            &[ssp, "--set", "ctrl.natural_freqency=16"],
            &[
                "ctrl (SeaImpedanceController)",
                "no variable",
                "did you mean natural_frequency",
            ],
        ),
        (
            &[ssp, "--set", "nobody.gain=1"],
            &["no component \"nobody\"", "reference, ctrl, plant"],
        ),
        (
            &[ssp, "--record", "plant.torque"],
            &["--record plant.torque", "SeaPlant", "no variable"],
        ),
        (
            &[ssp, "--set", "ctrl.natural_frequency=fast"],
            &[
                "natural_frequency",
                "Real parameter [Hz]",
                "not a finite number",
            ],
        ),
        (
            &[ssp, "--set", "ctrl.gain_mode=automatic"],
            &["gain_mode", "critically_damped (1), manual (2)"],
        ),
        (
            &[ssp, "--set", "plant.joint_angle=1"],
            &["joint_angle", "output", "only parameters and inputs"],
        ),
        (
            &[ssp, "--set", "ctrl.joint_angle_measured=0.1"],
            &["driven by plant.joint_angle"],
        ),
        (
            // Refused by the FMU itself: its message is passed on.
            &[ssp, "--set", "ctrl.natural_frequency=-1"],
            &[
                "ctrl (SeaImpedanceController)",
                "fmi2SetReal",
                "t = 0 s",
                "physical range",
            ],
        ),
        (
            // A declared range: refused when set, before initialisation.
            &[ssp, "--set", "plant.joint_inertia=0"],
            &[
                "plant (SeaPlant)",
                "fmi2SetReal",
                "joint_inertia",
                "it must be > 0",
            ],
        ),
        (
            // The state overflows after about 51 s: a failing doStep.
            &[
                plant,
                "--set",
                "motor_current=1e306",
                "--stop",
                "100",
                "--step",
                "1",
            ],
            &["SeaPlant", "fmi2DoStep", "t = 51 s", "not finite"],
        ),
        (&[ssp, "--step", "-1"], &["--step -1", "positive"]),
    ];
    for (args, expected) in cases {
        let o = run(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{args:?}: one line expected:\n{err}");
        assert!(lines[0].starts_with("error: "), "{err}");
        for e in *expected {
            assert!(err.contains(e), "{args:?}: {e:?} not in {err:?}");
        }
        for bad in ["panicked", "backtrace", "Stack", "RUST_BACKTRACE"] {
            assert!(!err.contains(bad), "{args:?}: {err}");
        }
        if !args.contains(&plant) {
            assert!(o.stdout.is_empty(), "{args:?} wrote to stdout");
        }
    }
}

/// Run a packaged seed 000 loop (step at t = 0) and return (time, output).
fn force_loop(system: &str, output: &str, extra: &[&str]) -> (Vec<f64>, Vec<f64>) {
    let ssp = dist(system);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let mut args = vec![
        ssp.to_str().unwrap(),
        "--record",
        output,
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = parse_csv(&std::fs::read_to_string(&out).unwrap());
    (csv.column("time"), csv.column(output))
}

/// Time after which `y` stays within 2 % of `target` (the run's end when it
/// never settles).
fn settled_from(t: &[f64], y: &[f64], target: f64) -> f64 {
    t.iter()
        .zip(y)
        .filter(|(_, v)| (*v - target).abs() > 0.02 * target.abs())
        .map(|(t, _)| *t)
        .fold(0.0, f64::max)
}

#[test]
fn the_hydraulic_force_loop_reaches_100_n_within_2_percent_by_0_1_s() {
    // Seed 000 Fig. 5, compensated: the SSP's own 0.3 s, 0.1 ms experiment.
    let (t, f) = force_loop("HydraulicForceLoop.ssp", "plant.force", &[]);
    assert_eq!(t.len(), 3001);
    assert_eq!(*t.last().unwrap(), 0.3);
    let settle = settled_from(&t, &f, 100.0);
    println!("compensated: within 2 % of 100 N from {settle:.4} s");
    assert!(settle < 0.1, "settles at {settle} s");
    // Without compensation the load motion pulls the force down and it
    // has not settled by the end (E2).
    let (t0, f0) = force_loop(
        "HydraulicForceLoop.ssp",
        "plant.force",
        &["--set", "ctrl.compensation_gain=0"],
    );
    let low = f0[t0.iter().position(|t| *t >= 0.05).unwrap()..]
        .iter()
        .fold(f64::INFINITY, |a, b| a.min(*b));
    println!("uncompensated: minimum {low:.1} N after 50 ms");
    assert!(low < 80.0, "{low}");
    assert!(settled_from(&t0, &f0, 100.0) > 0.25);
}

#[test]
fn the_electric_torque_loop_reaches_10_nm_within_2_percent_by_0_1_s() {
    // Seed 000 Fig. 6, compensated.
    let (t, tq) = force_loop("ElectricTorqueLoop.ssp", "plant.torque", &[]);
    assert_eq!(t.len(), 3001);
    let settle = settled_from(&t, &tq, 10.0);
    println!("compensated: within 2 % of 10 N.m from {settle:.4} s");
    assert!(settle < 0.1, "settles at {settle} s");
    let (t0, tq0) = force_loop(
        "ElectricTorqueLoop.ssp",
        "plant.torque",
        &["--set", "ctrl.compensation_gain=0"],
    );
    let settle0 = settled_from(&t0, &tq0, 10.0);
    println!("uncompensated: within 2 % from {settle0:.4} s");
    assert!(settle0 > 5.0 * settle, "{settle0} vs {settle}");
}
