//! Subcommands `sea-bode` and `sea-delays`: the closed-loop Bode data of
//! seed 002 Fig. 8 and the delay sensitivity of Fig. 4 (b), (c), computed by
//! `actuator_fmus::control::sea_loop` with the critically damped gains.

use std::f64::consts::PI;
use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::Args;

use actuator_fmus::analysis::freq::{self, bode};
use actuator_fmus::control::critically_damped_gains;
use actuator_fmus::control::sea_loop::{default_grid, LoopDynamics, SeaLoop};
use actuator_fmus::physics::sea;

use crate::cli_sea::write_csv;

/// Table I natural frequencies [Hz], the default list of both subcommands.
const TABLE1_FN: [f64; 5] = [12.0, 14.0, 16.0, 18.0, 20.0];

/// Arguments of `sea-bode`.
#[derive(Args)]
pub struct BodeArgs {
    /// Natural frequencies f_n [Hz], comma separated.
    #[arg(long = "fn", value_name = "HZ,...", value_delimiter = ',',
          allow_negative_numbers = true, default_values_t = TABLE1_FN)]
    f_n: Vec<f64>,
    /// Also write the Bode data as CSV to this file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
}

/// Arguments of `sea-delays`.
#[derive(Args)]
pub struct DelaysArgs {
    /// Natural frequencies f_n [Hz], comma separated.
    #[arg(long = "fn", value_name = "HZ,...", value_delimiter = ',',
          allow_negative_numbers = true, default_values_t = TABLE1_FN)]
    f_n: Vec<f64>,
    /// The raised stiffness or damping feedback delay [s].
    #[arg(
        long,
        value_name = "SECONDS",
        allow_negative_numbers = true,
        default_value_t = 8e-3
    )]
    delay: f64,
    /// Also write the table as CSV to this file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
}

/// Frequencies [Hz] from 0.1 to 1000 Hz, 100 per decade (exact decades), and the same in rad/s.
pub(crate) fn hz_grid() -> (Vec<f64>, Vec<f64>) {
    let f: Vec<f64> = (0..=400)
        .map(|i| 10f64.powf(i as f64 / 100.0 - 1.0))
        .collect();
    let w = f.iter().map(|x| 2.0 * PI * x).collect();
    (f, w)
}

/// Right-aligned cells joined by two spaces, each at least as wide as its header.
pub(crate) fn table_line(cells: &[String], widths: &[usize]) -> String {
    let parts: Vec<String> = cells
        .iter()
        .zip(widths)
        .map(|(c, w)| format!("{c:>w$}"))
        .collect();
    parts.join("  ") + "\n"
}

/// Column widths for `heads`: each header's length, at least 8 (the first at least 12).
pub(crate) fn widths(heads: &[&str]) -> Vec<usize> {
    heads
        .iter()
        .enumerate()
        .map(|(i, h)| h.len().max(if i == 0 { 12 } else { 8 }))
        .collect()
}

/// The SEA at `f_n` with critically damped gains and the given loop dynamics.
fn sea_at(f_n: f64, dynamics: LoopDynamics) -> Result<SeaLoop> {
    let model = sea::Parameters::UT_SEA;
    Ok(SeaLoop::new(
        model,
        critically_damped_gains(&model, f_n)?,
        dynamics,
    ))
}

/// `sea-bode`: q_j/q_des of S(14) with the default filters and delays, per f_n.
pub fn sea_bode(args: &BodeArgs) -> Result<()> {
    let (f, w) = hz_grid();
    let seas = args
        .f_n
        .iter()
        .map(|&f_n| sea_at(f_n, LoopDynamics::default()))
        .collect::<Result<Vec<_>>>()?;
    let mut out = String::from(
        "Closed-loop Bode data q_j/q_des, S(14) (seed 002 Fig. 8): critically damped gains,\n\
         50 Hz velocity and 100 Hz torque-derivative filters, 0.5 ms delays, exact.\n\
         bandwidth = first frequency where |q_j/q_des| falls 3 dB below its DC value (1).\n\n",
    );
    let heads = [
        "f_n [Hz]",
        "bandwidth [Hz]",
        "peak [dB]",
        "at [Hz]",
        "PM [deg]",
    ];
    let wd = widths(&heads);
    out.push_str(&table_line(&heads.map(String::from), &wd));
    let mut columns = Vec::new();
    for (sea, &f_n) in seas.iter().zip(&args.f_n) {
        let cl = |s| sea.closed_loop(s);
        let pts = bode(&cl, &w);
        let bw = freq::bandwidth(&cl, &default_grid()).map(|x| x / (2.0 * PI));
        let (i_peak, peak) =
            pts.iter()
                .map(|p| p.mag_db())
                .enumerate()
                .fold(
                    (0, f64::NEG_INFINITY),
                    |a, (i, m)| if m > a.1 { (i, m) } else { a },
                );
        out.push_str(&table_line(
            &[
                format!("{f_n}"),
                bw.map_or("-".into(), |b| format!("{b:.2}")),
                format!("{peak:.2}"),
                format!("{:.2}", f[i_peak]),
                format!("{:.2}", sea.phase_margin_deg()),
            ],
            &wd,
        ));
        columns.push((f_n, pts));
    }
    print!("{out}");
    let mut csv = String::from("f_hz");
    for (f_n, _) in &columns {
        csv.push_str(&format!(",magnitude_db_fn{f_n},phase_deg_fn{f_n}"));
    }
    csv.push('\n');
    for (i, fi) in f.iter().enumerate() {
        csv.push_str(&fi.to_string());
        for (_, pts) in &columns {
            csv.push_str(&format!(",{},{}", pts[i].mag_db(), pts[i].phase_deg()));
        }
        csv.push('\n');
    }
    write_csv(args.csv.as_deref(), &csv)
}

/// `sea-delays`: outer-loop phase margin with the defaults and with one impedance delay raised.
pub fn sea_delays(args: &DelaysArgs) -> Result<()> {
    let t = args.delay;
    if !(t.is_finite() && (0.0..=1.0).contains(&t)) {
        bail!("delay = {t} s must be finite and in [0, 1] s");
    }
    let base = LoopDynamics::default();
    let stiff = LoopDynamics {
        stiffness_delay: t,
        ..base
    };
    let damp = LoopDynamics {
        damping_delay: t,
        ..base
    };
    let ms = 1e3 * t;
    let mut out = format!(
        "Outer-loop phase margin vs feedback delays (seed 002 Fig. 4 b, c): critically damped\n\
         gains, 50/100 Hz filters, 0.5 ms delays except the one raised to {ms} ms.\n\
         paper: stability is more sensitive to the damping delay than to the stiffness delay.\n\n"
    );
    let heads = [
        "f_n [Hz]",
        "PM default [deg]",
        "PM T_qs raised [deg]",
        "PM T_qd raised [deg]",
        "damping costs more",
    ];
    let wd = widths(&heads);
    out.push_str(&table_line(&heads.map(String::from), &wd));
    let mut csv = String::from(
        "f_n_hz,delay_s,phase_margin_default_deg,phase_margin_stiffness_delay_deg,\
         phase_margin_damping_delay_deg\n",
    );
    for &f_n in &args.f_n {
        let pm = |d| sea_at(f_n, d).map(|s| s.phase_margin_deg());
        let (a, b, c) = (pm(base)?, pm(stiff)?, pm(damp)?);
        let verdict = if c < b { "yes" } else { "no" };
        out.push_str(&table_line(
            &[
                format!("{f_n}"),
                format!("{a:.2}"),
                format!("{b:.2}"),
                format!("{c:.2}"),
                verdict.into(),
            ],
            &wd,
        ));
        csv.push_str(&format!("{f_n},{t},{a},{b},{c}\n"));
    }
    print!("{out}");
    write_csv(args.csv.as_deref(), &csv)
}
