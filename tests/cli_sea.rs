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
