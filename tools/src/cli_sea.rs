//! Subcommands `table1` and `gain-scale`: Table I and the gain-scale
//! trade-off of Fig. 5a of seed 002 (Zhao, Paine & Sentis), computed by
//! `actuator_fmus::control` and `actuator_fmus::analysis`.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::Args;

use actuator_fmus::analysis::step::step_response;
use actuator_fmus::control::sea_loop::{table1 as table1_rows, LoopDynamics, SeaLoop};
use actuator_fmus::control::{critically_damped_gains, paper_row};
use actuator_fmus::physics::sea;

/// Arguments of `table1`.
#[derive(Args)]
pub struct Table1Args {
    /// Natural frequencies f_n [Hz], comma separated.
    #[arg(
        long = "fn",
        value_name = "HZ,...",
        value_delimiter = ',',
        allow_negative_numbers = true,
        default_values_t = [12.0, 14.0, 16.0, 18.0, 20.0, 30.0]
    )]
    f_n: Vec<f64>,
    /// Also write the table as CSV to this file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
}

/// Arguments of `gain-scale`.
#[derive(Args)]
pub struct GainScaleArgs {
    /// Natural frequency f_n [Hz] of the nominal (GS = 1) critically damped gains.
    #[arg(
        long = "fn",
        value_name = "HZ",
        allow_negative_numbers = true,
        default_value_t = 14.0
    )]
    f_n: f64,
    /// Gain scales GS, comma separated (K_t, B_t times GS; K_q, B_q divided by GS).
    #[arg(
        long,
        value_name = "GS,...",
        value_delimiter = ',',
        allow_negative_numbers = true,
        default_values_t = [0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0]
    )]
    gs: Vec<f64>,
    /// Also write the table as CSV to this file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
}

/// Decimals of the computed gain columns K_q, B_q, K_t, B_t and of the phase margin.
const GAIN_DECIMALS: [usize; 4] = [2, 4, 4, 5];
const PM_DECIMALS: usize = 2;
/// Fewest decimals the paper prints in each Table I column (K_q, B_q, K_t, B_t, PM).
const PAPER_DECIMALS: [usize; 5] = [0, 2, 2, 3, 1];

/// `table1`: gains and phase margins next to the paper's printed values.
pub fn table1(args: &Table1Args) -> Result<()> {
    let rows = table1_rows(&args.f_n)?;
    let w = 9;
    let mut out = String::new();
    out.push_str(
        "Table I (seed 002): critically damped gains, S(15)-(17), and the outer-loop phase\n\
         margin with 50 Hz velocity and 100 Hz torque-derivative filters and 0.5 ms delays.\n\
         paper = value printed in Table I (12-20 Hz) or the Fig. 6 caption (30 Hz); - = not printed.\n\n",
    );
    let groups = [
        "K_q [N.m/rad]",
        "B_q [N.m.s/rad]",
        "K_t [A/N.m]",
        "B_t [A.s/N.m]",
        "PM [deg]",
    ];
    out.push_str(&format!("{:>6}", "f_n"));
    for g in groups {
        out.push_str(&format!("  {g:>width$}", width = 2 * w + 1));
    }
    out.push('\n');
    out.push_str(&format!("{:>6}", "[Hz]"));
    for _ in groups {
        out.push_str(&format!("  {:>w$} {:>w$}", "ours", "paper"));
    }
    out.push('\n');
    let mut csv = String::from(
        "f_n_hz,k_q,b_q,k_t,b_t,phase_margin_deg,\
         paper_k_q,paper_b_q,paper_k_t,paper_b_t,paper_phase_margin_deg\n",
    );
    for row in &rows {
        let g = row.gains;
        let ours = [g.k_q, g.b_q, g.k_t, g.b_t];
        let paper = paper_row(row.f_n);
        let printed = paper.map(|p| {
            [
                Some(p.k_q),
                Some(p.b_q),
                Some(p.k_t),
                Some(p.b_t),
                p.phase_margin_deg,
            ]
        });
        let printed = printed.unwrap_or([None; 5]);
        out.push_str(&format!("{:>6}", row.f_n));
        for (i, v) in ours.iter().enumerate() {
            out.push_str(&format!(
                "  {:>w$.d$} {:>w$}",
                v,
                fmt_printed(printed[i], PAPER_DECIMALS[i]),
                d = GAIN_DECIMALS[i]
            ));
        }
        out.push_str(&format!(
            "  {:>w$.d$} {:>w$}\n",
            row.phase_margin_deg,
            fmt_printed(printed[4], PAPER_DECIMALS[4]),
            d = PM_DECIMALS
        ));
        let cells: Vec<String> = [row.f_n, g.k_q, g.b_q, g.k_t, g.b_t, row.phase_margin_deg]
            .iter()
            .map(|v| v.to_string())
            .chain(
                printed
                    .iter()
                    .map(|v| v.map(|x| x.to_string()).unwrap_or_default()),
            )
            .collect();
        csv.push_str(&cells.join(","));
        csv.push('\n');
    }
    print!("{out}");
    write_csv(args.csv.as_deref(), &csv)
}

/// One row of the gain-scale sweep.
struct GsRow {
    gs: f64,
    gains: [f64; 4],
    phase_margin_deg: f64,
    crossover_hz: Option<f64>,
    step: StepSummary,
}

/// Step metrics of the delay-free closed loop, or why there are none.
enum StepSummary {
    Unstable,
    Settled {
        settling: Option<f64>,
        rise: Option<f64>,
        overshoot: f64,
    },
}

/// `gain-scale`: phase margin, settling time and overshoot versus GS, filters and delays ignored.
pub fn gain_scale(args: &GainScaleArgs) -> Result<()> {
    if let Some(bad) = args.gs.iter().find(|g| !(g.is_finite() && **g > 0.0)) {
        bail!("gain scale GS = {bad} must be finite and > 0");
    }
    let model = sea::Parameters::UT_SEA;
    let nominal = critically_damped_gains(&model, args.f_n)?;
    let rows = args
        .gs
        .iter()
        .map(|&gs| {
            let g = nominal.scaled(gs);
            let sea = SeaLoop::new(model, g, LoopDynamics::ideal());
            let m = sea.margins();
            Ok(GsRow {
                gs,
                gains: [g.k_q, g.b_q, g.k_t, g.b_t],
                phase_margin_deg: m.phase_margin_deg,
                crossover_hz: m.gain_crossover.map(|w| w / (2.0 * std::f64::consts::PI)),
                step: step_summary(&sea).with_context(|| format!("step response at GS = {gs}"))?,
            })
        })
        .collect::<Result<Vec<_>>>()?;

    let mut out = format!(
        "Gain-scale trade-off (seed 002, Fig. 5a): nominal critically damped gains at f_n = {} Hz;\n\
         K_t, B_t times GS, K_q, B_q divided by GS, S(18). Filters and delays ignored (Fig. 5 caption).\n\
         Step: q_j/q_des of S(14), unit step from rest, exact zero-order-hold samples.\n\
         paper (Fig. 5a): GS = 0.4 has a phase margin around 34 deg; GS = 1 the second best.\n\n",
        args.f_n
    );
    let heads = [
        "GS",
        "K_q [N.m/rad]",
        "B_q [N.m.s/rad]",
        "K_t [A/N.m]",
        "B_t [A.s/N.m]",
        "PM [deg]",
        "f_c [Hz]",
        "t_s 2% [ms]",
        "t_r [ms]",
        "overshoot [%]",
    ];
    let widths: Vec<usize> = heads.iter().map(|h| h.len().max(6)).collect();
    let line = |cells: &[String]| -> String {
        let parts: Vec<String> = cells
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:>w$}"))
            .collect();
        parts.join("  ") + "\n"
    };
    out.push_str(&line(&heads.map(String::from)));
    let mut csv = String::from(
        "gs,k_q,b_q,k_t,b_t,phase_margin_deg,gain_crossover_hz,\
         settling_time_2pct_s,rise_time_10_90_s,overshoot_percent\n",
    );
    let ms = |v: Option<f64>, missing: &str| {
        v.map_or(missing.to_string(), |x| format!("{:.1}", 1e3 * x))
    };
    for r in &rows {
        let mut cells = vec![format!("{}", r.gs)];
        cells.extend(
            r.gains
                .iter()
                .zip(GAIN_DECIMALS)
                .map(|(v, d)| format!("{v:.d$}")),
        );
        cells.push(format!("{:.2}", r.phase_margin_deg));
        cells.push(r.crossover_hz.map_or("-".into(), |f| format!("{f:.2}")));
        let (settling, rise, overshoot) = match r.step {
            StepSummary::Unstable => (None, None, None),
            StepSummary::Settled {
                settling,
                rise,
                overshoot,
            } => (settling, rise, Some(overshoot)),
        };
        let unstable = matches!(r.step, StepSummary::Unstable);
        let missing = if unstable { "unstable" } else { "-" };
        cells.push(ms(settling, if unstable { missing } else { "unsettled" }));
        cells.push(ms(rise, missing));
        cells.push(overshoot.map_or(missing.into(), |o| format!("{:.2}", 100.0 * o)));
        out.push_str(&line(&cells));

        let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
        let csv_cells: Vec<String> = std::iter::once(r.gs)
            .chain(r.gains)
            .chain([r.phase_margin_deg])
            .map(|v| v.to_string())
            .chain([
                opt(r.crossover_hz),
                opt(settling),
                opt(rise),
                opt(overshoot.map(|o| 100.0 * o)),
            ])
            .collect();
        csv.push_str(&csv_cells.join(","));
        csv.push('\n');
    }
    print!("{out}");
    write_csv(args.csv.as_deref(), &csv)
}

/// Step metrics of the delay-free closed loop of `sea`.
///
/// The horizon is 15 time constants of the slowest closed-loop pole (at most
/// 60 s), sampled finely enough for the fastest pole, so the 2 % settling
/// time is found whatever GS does to the poles.
fn step_summary(sea: &SeaLoop) -> Result<StepSummary> {
    let tf = sea.closed_loop_without_delays();
    let poles = tf.poles();
    if poles.iter().any(|p| p.re >= 0.0) {
        return Ok(StepSummary::Unstable);
    }
    let slowest = poles.iter().map(|p| -p.re).fold(f64::INFINITY, f64::min);
    let fastest = poles.iter().map(|p| p.norm()).fold(0.0, f64::max);
    let t_end = (15.0 / slowest).min(60.0);
    let dt = (t_end / 20_000.0).min(0.02 / fastest).max(t_end / 2e6);
    let r = step_response(&tf, t_end, dt).map_err(|e| anyhow::anyhow!("{e}"))?;
    let y_final = tf.dc_gain();
    Ok(StepSummary::Settled {
        settling: r.settling_time(y_final, 0.02),
        rise: r.rise_time(y_final),
        overshoot: r.overshoot(y_final),
    })
}

/// A printed paper value with at least `min_decimals` decimals and as many
/// more as it needs to be shown exactly (293.6 in a column of integers);
/// `-` when the paper prints none.
fn fmt_printed(v: Option<f64>, min_decimals: usize) -> String {
    let Some(x) = v else {
        return "-".into();
    };
    let d = (min_decimals..6)
        .find(|&d| {
            let s = 10f64.powi(d as i32);
            ((x * s).round() / s - x).abs() <= 1e-9 * x.abs().max(1.0)
        })
        .unwrap_or(6);
    format!("{x:.d$}")
}

pub(crate) fn write_csv(path: Option<&Path>, csv: &str) -> Result<()> {
    if let Some(p) = path {
        std::fs::write(p, csv).with_context(|| format!("cannot write {}", p.display()))?;
        println!("wrote {}", p.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_values_keep_the_papers_digits() {
        assert_eq!(fmt_printed(Some(65.0), 0), "65");
        assert_eq!(fmt_printed(Some(293.6), 0), "293.6");
        assert_eq!(fmt_printed(Some(1.80), 2), "1.80");
        assert_eq!(fmt_printed(Some(0.057), 3), "0.057");
        assert_eq!(fmt_printed(Some(47.0), 1), "47.0");
        assert_eq!(fmt_printed(None, 1), "-");
    }

    #[test]
    fn step_summary_of_nominal_loop_matches_closed_form() {
        // GS = 1, ideal loop: q_j/q_des = w^4/(s+w)^4 + (beta B_t K_q / A) s/(s+w)^4,
        // A = I_m I_j / k; its step response is
        // 1 - e^{-x}(1 + x + x^2/2 + x^3/6) + c t^3 e^{-x} / 6, x = w t.
        let model = sea::Parameters::UT_SEA;
        let f = 14.0;
        let g = critically_damped_gains(&model, f).unwrap();
        let sea = SeaLoop::new(model, g, LoopDynamics::ideal());
        let StepSummary::Settled {
            settling,
            overshoot,
            ..
        } = step_summary(&sea).unwrap()
        else {
            panic!("nominal loop reported unstable");
        };
        let w = 2.0 * std::f64::consts::PI * f;
        let a = model.motor_inertia * model.joint_inertia / model.spring_stiffness;
        let c = model.current_gain * g.b_t * g.k_q / a;
        let y = |t: f64| {
            let x = w * t;
            1.0 - (-x).exp() * (1.0 + x + x * x / 2.0 + x * x * x / 6.0)
                + c * t.powi(3) * (-x).exp() / 6.0
        };
        // Dense evaluation of the closed form: peak and last exit from the 2 % band.
        let ts: Vec<f64> = (0..200_000).map(|k| k as f64 * 1e-6).collect();
        let peak = ts.iter().map(|&t| y(t)).fold(f64::NEG_INFINITY, f64::max);
        let exit = ts
            .iter()
            .rev()
            .find(|&&t| (y(t) - 1.0).abs() > 0.02)
            .copied()
            .unwrap();
        assert!(
            (overshoot - (peak - 1.0)).abs() < 1e-6,
            "{overshoot} vs {}",
            peak - 1.0
        );
        assert!(
            (settling.unwrap() - exit).abs() < 1e-5,
            "{settling:?} vs {exit}"
        );
    }
}
