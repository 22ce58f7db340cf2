//! The `table1` and `gain-scale` subcommands, run as a user would: values
//! read back from the printed table are checked against the numbers printed
//! in seed 002 (Zhao, Paine & Sentis), written here independently of the
//! library's copy.

use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_actuator-fmus"))
        .args(args)
        .output()
        .expect("the actuator-fmus binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("UTF-8 output")
}

/// Whitespace-separated numeric cells of the table row whose first cell is `key`.
fn row(text: &str, key: f64) -> Vec<String> {
    text.lines()
        .map(|l| l.split_whitespace().map(String::from).collect::<Vec<_>>())
        .find(|cells| cells.first().and_then(|c| c.parse::<f64>().ok()) == Some(key))
        .unwrap_or_else(|| panic!("no row for {key} in\n{text}"))
}

fn cell(cells: &[String], i: usize) -> f64 {
    cells[i]
        .parse()
        .unwrap_or_else(|_| panic!("cell {i} of {cells:?} is not a number"))
}

#[test]
fn table1_reproduces_printed_values() {
    let o = run(&["table1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    // Columns: f_n, then (ours, paper) for K_q, B_q, K_t, B_t, PM.
    // Table I: K_q = 83 N.m/rad at 14 Hz (1 %), PM = 36.4 deg at 20 Hz (0.5 deg).
    let r14 = row(&text, 14.0);
    let k_q = cell(&r14, 1);
    assert!((k_q - 83.0).abs() <= 0.83, "K_q at 14 Hz: {k_q}");
    assert_eq!(r14[2], "83", "paper column at 14 Hz");
    let r20 = row(&text, 20.0);
    let pm = cell(&r20, 9);
    assert!((pm - 36.4).abs() <= 0.5, "PM at 20 Hz: {pm}");
    assert_eq!(r20[10], "36.4", "paper column at 20 Hz");
    // 30 Hz: gains from the Fig. 6 caption, no printed phase margin.
    let r30 = row(&text, 30.0);
    assert!((cell(&r30, 1) - 293.6).abs() <= 2.936);
    assert_eq!(r30[10], "-");
}

#[test]
fn table1_any_frequencies_and_csv() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("t1.csv");
    let o = run(&["table1", "--fn", "15,25", "--csv", csv.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    // Not in the paper: both paper columns are "-" throughout.
    let r15 = row(&text, 15.0);
    assert!((2..=10).step_by(2).all(|i| r15[i] == "-"), "{r15:?}");
    let csv_text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = csv_text.lines().collect();
    assert_eq!(lines.len(), 3, "{csv_text}");
    assert!(lines[0].starts_with("f_n_hz,k_q,b_q,k_t,b_t,phase_margin_deg"));
    let first: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(first[0], "15");
    // K_q of the printed table and of the CSV agree.
    let k_q: f64 = first[1].parse().unwrap();
    assert!((k_q - cell(&r15, 1)).abs() <= 0.005 + 1e-12);
}

#[test]
fn table1_rejects_frequency_without_positive_gains() {
    let o = run(&["table1", "--fn", "12,5"]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("f_n = 5 Hz"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let o = run(&["table1", "--fn", "5"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("5 Hz"));
}

#[test]
fn bad_lists_are_rejected_without_panic() {
    for args in [
        &["table1", "--fn", "12,abc"][..],
        &["table1", "--fn", "-3"],
        &["table1", "--fn", "nan"],
        &["gain-scale", "--gs", "1,x"],
        &["gain-scale", "--gs", "0"],
        &["gain-scale", "--gs", "-1"],
        &["gain-scale", "--fn", "5"],
    ] {
        let o = run(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(
            !err.trim().is_empty() && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    let err = String::from_utf8_lossy(&run(&["gain-scale", "--gs", "0"]).stderr).to_string();
    assert!(err.contains("GS = 0"), "{err}");
    let err = String::from_utf8_lossy(&run(&["table1", "--fn", "12,abc"]).stderr).to_string();
    assert!(err.contains("abc"), "{err}");
}

#[test]
fn gain_scale_shows_fig5_trade_off() {
    let o = run(&["gain-scale"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    // Columns: GS, K_q, B_q, K_t, B_t, PM, f_c, t_s, t_r, overshoot.
    let pm = |gs: f64| cell(&row(&text, gs), 5);
    // Fig. 5a: GS = 0.4 "has a phase margin around 34 deg"; GS = 1 is the
    // second best of the sampled scales.
    assert!((pm(0.4) - 34.0).abs() < 1.0, "{}", pm(0.4));
    let gs = [0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0];
    let better = gs.iter().filter(|&&g| pm(g) > pm(1.0)).count();
    assert_eq!(better, 1, "GS = 1 is not second best:\n{text}");
    // Fig. 5b: GS > 1 slows the rise and raises the overshoot.
    let (r1, r2) = (row(&text, 1.0), row(&text, 2.0));
    assert!(cell(&r2, 8) > cell(&r1, 8), "rise time");
    assert!(cell(&r2, 9) > cell(&r1, 9), "overshoot");
    // S(18): K_t K_q is the same for every GS.
    let prod = |r: &[String]| cell(r, 1) * cell(r, 3);
    assert!((prod(&r2) / prod(&r1) - 1.0).abs() < 1e-3);
}

/// A CSV file written by the binary, as named columns of numbers.
struct Csv {
    head: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn read(path: &std::path::Path) -> Csv {
        let text = std::fs::read_to_string(path).expect("CSV written");
        let mut lines = text.lines();
        let head = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
            .collect();
        Csv { head, rows }
    }

    fn col(&self, name: &str) -> Vec<f64> {
        let i = self
            .head
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.head));
        self.rows.iter().map(|r| r[i]).collect()
    }
}

/// Runs `args` plus `--csv <tmp>/out.csv`, checks success, returns stdout and the CSV.
fn run_csv(args: &[&str]) -> (String, Csv) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    let mut all = args.to_vec();
    all.extend(["--csv", path.to_str().unwrap()]);
    let o = run(&all);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (stdout(&o), Csv::read(&path))
}

#[test]
fn sea_bode_bandwidth_grows_with_natural_frequency() {
    let (text, csv) = run_csv(&["sea-bode"]);
    // Fig. 8: larger f_n, higher closed-loop bandwidth. Summary columns:
    // f_n, bandwidth [Hz], peak [dB], at [Hz], PM.
    let fns = [12.0, 14.0, 16.0, 18.0, 20.0];
    let bw: Vec<f64> = fns.iter().map(|&f| cell(&row(&text, f), 1)).collect();
    assert!(bw.windows(2).all(|p| p[1] > p[0]), "{bw:?}");
    // Grid 0.1 ... 1000 Hz; q_j follows q_des at low frequency (0 dB, 0 deg).
    let f = csv.col("f_hz");
    assert!((f[0] - 0.1).abs() < 1e-12 && (f[f.len() - 1] - 1000.0).abs() < 1e-9);
    for (&fn_, &b) in fns.iter().zip(&bw) {
        let mag = csv.col(&format!("magnitude_db_fn{fn_}"));
        let phase = csv.col(&format!("phase_deg_fn{fn_}"));
        assert!(mag[0].abs() < 0.01 && phase[0].abs() < 1.0, "{fn_} Hz");
        // The printed bandwidth is where the CSV magnitude crosses -3 dB.
        let i = f.iter().position(|&x| x > b).unwrap();
        assert!(mag[i - 1] > -3.02 && mag[i] < -2.98, "{fn_} Hz: {b}");
    }
}

#[test]
fn sea_impedance_meets_the_papers_asymptotes() {
    let (text, csv) = run_csv(&["sea-impedance", "--load-inertia", "0.05"]);
    let f = csv.col("f_hz");
    let (lo, hi) = (0, f.len() - 1);
    assert!((f[lo] - 0.1).abs() < 1e-12 && (f[hi] - 1000.0).abs() < 1e-9);
    let w = |i: usize| 2.0 * std::f64::consts::PI * f[i];
    // S(20): at 0.1 Hz every case is the virtual stiffness K_q/(jw), with
    // K_q = 293.6 N.m/rad printed in the Fig. 6 caption (f_n = 30 Hz).
    for case in ["ideal", "filter", "delay", "filter_delay"] {
        let z = csv.col(&format!("{case}_mag"))[lo];
        let e = 293.6 / w(lo);
        assert!((z / e - 1.0).abs() < 0.05, "{case}: {z} vs {e}");
        assert!((csv.col(&format!("{case}_phase_deg"))[lo] + 90.0).abs() < 3.0);
    }
    // S(21): the ideal case tends to k (I_m + beta B_t B_q) / (I_m jw), with
    // the documented plant constants and the Fig. 6 caption's B_t, B_q.
    let (k, im, beta) = (219.0, 0.2223, 5.134);
    let e = k * (im + beta * 0.146 * 2.49) / (im * w(hi));
    let z = csv.col("ideal_mag")[hi];
    assert!((z / e - 1.0).abs() < 0.05, "ideal at 1 kHz: {z} vs {e}");
    // Fig. 7: with a load inertia the impedance tends to I_j jw.
    for case in ["ideal", "filter", "delay", "filter_delay"] {
        let z = csv.col(&format!("{case}_load0.05_mag"))[hi];
        let e = 0.05 * w(hi);
        assert!((z / e - 1.0).abs() < 0.05, "{case} + load: {z} vs {e}");
    }
    // The printed summary names each case and its high-frequency asymptote.
    assert_eq!(row_named(&text, "ideal")[4], "S(21)");
    assert_eq!(row_named(&text, "delay")[4], "S(22)");
    assert_eq!(row_named(&text, "filter")[4], "S(23)");
}

/// Whitespace-separated cells of the row whose first cell is `key`.
fn row_named(text: &str, key: &str) -> Vec<String> {
    text.lines()
        .map(|l| l.split_whitespace().map(String::from).collect::<Vec<_>>())
        .find(|cells| cells.first().map(String::as_str) == Some(key))
        .unwrap_or_else(|| panic!("no row {key} in\n{text}"))
}

#[test]
fn sea_delays_damping_delay_is_the_more_sensitive() {
    let (text, csv) = run_csv(&["sea-delays", "--fn", "14"]);
    // Columns: f_n, PM default, PM with T_qs = 8 ms, PM with T_qd = 8 ms.
    let r = row(&text, 14.0);
    let (dflt, stiff, damp) = (cell(&r, 1), cell(&r, 2), cell(&r, 3));
    // Table I prints 47.0 deg for the defaults at 14 Hz.
    assert!((dflt - 47.0).abs() <= 0.5, "{dflt}");
    // Fig. 4 (b), (c): both delays cost margin, the damping delay more.
    assert!(damp < stiff && stiff < dflt, "{r:?}");
    assert_eq!(csv.col("delay_s"), vec![0.008]);
    assert!((csv.col("phase_margin_damping_delay_deg")[0] - damp).abs() < 0.01);
}

#[test]
fn sea_frequency_subcommands_reject_bad_arguments() {
    for (args, needle) in [
        (&["sea-bode", "--fn", "14,x"][..], "x"),
        (&["sea-bode", "--fn", "-1"], "f_n = -1"),
        (&["sea-bode", "--fn", "5"], "f_n = 5 Hz"),
        (&["sea-impedance", "--load-inertia", "-0.1"], "I_j = -0.1"),
        (&["sea-impedance", "--load-inertia", "inf"], "I_j = inf"),
        (
            &["sea-impedance", "--load-inertia", "0.1,0.1"],
            "given twice",
        ),
        (&["sea-impedance", "--fn", "nan"], "NaN"),
        (&["sea-impedance", "--torque-filter", "0"], "cut-off = 0"),
        (&["sea-delays", "--delay", "-0.001"], "delay = -0.001"),
        (&["sea-delays", "--delay", "nan"], "delay = NaN"),
        (&["sea-delays", "--fn", ""], "--fn"),
    ] {
        let o = run(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("missing").join("x.csv");
    let o = run(&["sea-delays", "--csv", bad.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot write"));
}
