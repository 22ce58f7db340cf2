//! Subcommand `sea-impedance`: the SEA impedance Z = tau_j / (-s q_j) of
//! seed 002 S(19) for the four cases of Fig. 6, with a load inertia for
//! Fig. 7, and the asymptotes S(20)-(23) the paper derives for them.

use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::Args;

use actuator_fmus::analysis::freq::{bode, wrap_pi, BodePoint};
use actuator_fmus::analysis::Complex;
use actuator_fmus::control::sea_loop::{LoopDynamics, SeaLoop};
use actuator_fmus::control::{critically_damped_gains, Gains};
use actuator_fmus::physics::sea;

use crate::cli_sea::write_csv;
use crate::cli_sea_freq::{hz_grid, table_line, widths};

type C64 = Complex<f64>;

/// Arguments of `sea-impedance`.
#[derive(Args)]
pub struct ImpedanceArgs {
    /// Natural frequency f_n [Hz] of the critically damped gains (Fig. 6 uses 30 Hz).
    #[arg(
        long = "fn",
        value_name = "HZ",
        allow_negative_numbers = true,
        default_value_t = 30.0
    )]
    f_n: f64,
    /// Load inertia(s) I_j at the joint [kg.m2], comma separated: adds Z + I_j s (Fig. 7).
    #[arg(
        long,
        value_name = "KG_M2,...",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    load_inertia: Vec<f64>,
    /// Torque-derivative filter cut-off [Hz] added to all four cases (default: none,
    /// as S(21) and S(22) assume; 100 gives the loops of the paper's Fig. 6 phase margins).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    torque_filter: Option<f64>,
    /// Also write the impedance data as CSV to this file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
}

/// Which of the paper's high-frequency limits applies to a case.
#[derive(Clone, Copy, PartialEq)]
enum HighLimit {
    /// S(21): no filter, no delay: k (I_m + beta B_t B_q) / (I_m s).
    S21,
    /// S(22): delays, no filter: k (I_m + beta B_t B_q e^{-T_qd s}) / (I_m s).
    S22,
    /// S(23): any filter: the bare spring k / s.
    S23,
}

/// One impedance case of Fig. 6.
struct Case {
    name: &'static str,
    dynamics: LoopDynamics,
    limit: HighLimit,
}

/// (I) ideal, (II) velocity filter only, (III) delays only, (IV) both; the
/// 50 Hz filter and 0.5 ms delays are the controller defaults.
fn cases(torque_filter: Option<f64>) -> [Case; 4] {
    let d = LoopDynamics::default();
    let make = |name, filter: bool, delays: bool| {
        let dynamics = LoopDynamics {
            velocity_filter_hz: if filter { d.velocity_filter_hz } else { None },
            torque_derivative_filter_hz: torque_filter,
            ..if delays { d } else { d.without_delays() }
        };
        let limit = match (filter || torque_filter.is_some(), delays) {
            (true, _) => HighLimit::S23,
            (false, true) => HighLimit::S22,
            (false, false) => HighLimit::S21,
        };
        Case {
            name,
            dynamics,
            limit,
        }
    };
    [
        make("ideal", false, false),
        make("filter", true, false),
        make("delay", false, true),
        make("filter_delay", true, true),
    ]
}

/// The asymptotes the paper states, at s = j w.
struct Asymptotes {
    model: sea::Parameters,
    gains: Gains,
    damping_delay: f64,
}

impl Asymptotes {
    /// S(20) scaling k_tau (1/beta + K_t) / (1 + K_t k_tau), with the paper's k_tau
    /// read as the plant's current-to-torque gain beta: exactly 1 for this model.
    fn s20_scale(&self) -> f64 {
        let (beta, kt) = (self.model.current_gain, self.gains.k_t);
        let k_tau = beta;
        k_tau * (1.0 / beta + kt) / (1.0 + kt * k_tau)
    }

    /// S(20): K_q (scaled) / (j w), the virtual stiffness.
    fn s20(&self, s: C64) -> C64 {
        self.gains.k_q * self.s20_scale() / s
    }

    /// S(21) (`delay` = 0) or S(22): k (I_m + beta B_t B_q e^{-T_qd s}) / (I_m s).
    fn s22(&self, s: C64, delay: f64) -> C64 {
        let m = &self.model;
        let bb = m.current_gain * self.gains.b_t * self.gains.b_q;
        m.spring_stiffness * (m.motor_inertia + bb * (-s * delay).exp()) / (m.motor_inertia * s)
    }

    /// S(23): k / s, the physical spring.
    fn s23(&self, s: C64) -> C64 {
        self.model.spring_stiffness / s
    }

    fn high(&self, limit: HighLimit, s: C64) -> C64 {
        match limit {
            HighLimit::S21 => self.s22(s, 0.0),
            HighLimit::S22 => self.s22(s, self.damping_delay),
            HighLimit::S23 => self.s23(s),
        }
    }
}

/// `|a| / |b| - 1` in percent and `arg a - arg b` in degrees, wrapped to (-180, 180].
fn deviation(a: C64, b: C64) -> (f64, f64) {
    let ratio = a / b;
    (
        100.0 * (ratio.norm() - 1.0),
        wrap_pi(ratio.arg()).to_degrees(),
    )
}

/// `sea-impedance`: |Z(jw)| and phase for the four Fig. 6 cases (and Fig. 7 loads).
pub fn sea_impedance(args: &ImpedanceArgs) -> Result<()> {
    if let Some(bad) = args
        .load_inertia
        .iter()
        .find(|i| !(i.is_finite() && **i > 0.0))
    {
        bail!("load inertia I_j = {bad} kg.m2 must be finite and > 0");
    }
    let li = &args.load_inertia;
    if let Some(dup) = li.iter().enumerate().find(|(k, i)| li[..*k].contains(i)) {
        bail!("load inertia I_j = {} kg.m2 is given twice", dup.1);
    }
    if let Some(f) = args.torque_filter {
        if !(f.is_finite() && f > 0.0) {
            bail!("torque filter cut-off = {f} Hz must be finite and > 0");
        }
    }
    let model = sea::Parameters::UT_SEA;
    let gains = critically_damped_gains(&model, args.f_n)?;
    let cases = cases(args.torque_filter);
    let asym = Asymptotes {
        model,
        gains,
        damping_delay: LoopDynamics::default().damping_delay,
    };
    let (f, w) = hz_grid();
    let jw = |x: f64| C64::new(0.0, x);
    let (w_lo, w_hi) = (w[0], w[w.len() - 1]);
    let seas: Vec<SeaLoop> = cases
        .iter()
        .map(|c| SeaLoop::new(model, gains, c.dynamics))
        .collect();

    let torque_filter = args
        .torque_filter
        .map_or("no torque-derivative filter".into(), |f| {
            format!("a {f} Hz torque-derivative filter")
        });
    let mut out = format!(
        "SEA impedance Z = tau_j/(-s q_j), S(19) (seed 002 Figs. 6, 7), |Z| in N.m.s/rad:\n\
         f_n = {} Hz, K_q = {:.2} N.m/rad, B_q = {:.4} N.m.s/rad, K_t = {:.4} A/N.m, B_t = {:.5} A.s/N.m;\n\
         cases: ideal, 50 Hz velocity filter, 0.5 ms delays, both; {torque_filter} in all four.\n\
         low: Z at {} Hz vs S(20) K_q/(jw) (scale {:.4}, k_tau read as beta); high: Z at {} Hz\n\
         vs S(21) (ideal), S(22) (delays only) or S(23) k/(jw) (any filter).\n\
         paper: PM > 54 deg for the two cases without, > 16 deg for the two with the velocity filter\n\
         (outer loop; the 54 deg holds with the 100 Hz torque-derivative filter: --torque-filter 100).\n\n",
        args.f_n, gains.k_q, gains.b_q, gains.k_t, gains.b_t, f[0], asym.s20_scale(), f[f.len() - 1]
    );
    let heads = [
        "case",
        "PM [deg]",
        "low |Z| dev [%]",
        "low phase dev [deg]",
        "high asymptote",
        "high |Z| dev [%]",
        "high phase dev [deg]",
    ];
    let wd = widths(&heads);
    out.push_str(&table_line(&heads.map(String::from), &wd));
    for (c, sea) in cases.iter().zip(&seas) {
        let lo = deviation(sea.impedance(jw(w_lo)), asym.s20(jw(w_lo)));
        let hi = deviation(sea.impedance(jw(w_hi)), asym.high(c.limit, jw(w_hi)));
        let limit = match c.limit {
            HighLimit::S21 => "S(21)",
            HighLimit::S22 => "S(22)",
            HighLimit::S23 => "S(23)",
        };
        let cells = [
            c.name.to_string(),
            format!("{:.2}", sea.phase_margin_deg()),
            format!("{:.2}", lo.0),
            format!("{:.2}", lo.1),
            limit.into(),
            format!("{:.2}", hi.0),
            format!("{:.2}", hi.1),
        ];
        out.push_str(&table_line(&cells, &wd));
    }
    if !args.load_inertia.is_empty() {
        out.push_str(&format!(
            "\nWith a load inertia (Fig. 7): |Z + I_j s| at {} Hz vs I_j w, deviation [%]\n",
            f[f.len() - 1]
        ));
        let mut heads = vec!["I_j [kg.m2]"];
        heads.extend(cases.iter().map(|c| c.name));
        let wd = widths(&heads);
        out.push_str(&table_line(
            &heads.iter().map(|h| h.to_string()).collect::<Vec<_>>(),
            &wd,
        ));
        for &i in &args.load_inertia {
            let mut cells = vec![format!("{i}")];
            for sea in &seas {
                let z = sea.impedance_with_load(jw(w_hi), i);
                cells.push(format!("{:.3}", deviation(z, i * jw(w_hi)).0));
            }
            out.push_str(&table_line(&cells, &wd));
        }
    }
    print!("{out}");
    write_csv(args.csv.as_deref(), &csv(args, &cases, &seas, &asym))
}

/// CSV: f_hz; magnitude and phase per case (and per case and load); the asymptotes.
fn csv(args: &ImpedanceArgs, cases: &[Case], seas: &[SeaLoop], asym: &Asymptotes) -> String {
    let (f, w) = hz_grid();
    let mut head = vec!["f_hz".to_string()];
    let mut cols: Vec<Vec<BodePoint>> = Vec::new();
    let mut push = |name: String, g: &dyn Fn(C64) -> C64| {
        head.push(format!("{name}_mag"));
        head.push(format!("{name}_phase_deg"));
        cols.push(bode(&|s| g(s), &w));
    };
    for (c, sea) in cases.iter().zip(seas) {
        push(c.name.into(), &|s| sea.impedance(s));
    }
    for &i in &args.load_inertia {
        for (c, sea) in cases.iter().zip(seas) {
            push(format!("{}_load{i}", c.name), &|s| {
                sea.impedance_with_load(s, i)
            });
        }
    }
    push("s20_virtual_stiffness".into(), &|s| asym.s20(s));
    push("s21_ideal".into(), &|s| asym.high(HighLimit::S21, s));
    push("s22_delay".into(), &|s| asym.high(HighLimit::S22, s));
    push("s23_spring".into(), &|s| asym.s23(s));
    for &i in &args.load_inertia {
        push(format!("load{i}_inertia"), &|s| i * s);
    }
    let mut text = head.join(",") + "\n";
    for (k, fk) in f.iter().enumerate() {
        text.push_str(&fk.to_string());
        for c in &cols {
            text.push_str(&format!(",{},{}", c[k].mag, c[k].phase_deg()));
        }
        text.push('\n');
    }
    text
}
