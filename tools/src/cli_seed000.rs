//! Subcommands `tune` and `fig8-poles` of seed 000 (Boaventura et al.):
//! the auto-tuned PID loops of Figs. 5 and 6 (compensated and not) and the
//! open-loop poles of Fig. 8, computed by `actuator_fmus::analysis` and
//! `actuator_fmus::control` from the plants' default parameters.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};

use actuator_fmus::analysis::electric_linear::{self, Compensation, Placement};
use actuator_fmus::analysis::hydraulic_linear::{linearise, OperatingPoint};
use actuator_fmus::analysis::sampled::SampledPlant;
use actuator_fmus::control::load_compensation;
use actuator_fmus::control::pid_tuning::{tune_sampled, Criterion, Tuning};
use actuator_fmus::fmi2::instance::Simulation;
use actuator_fmus::models::{ElectricActuator, HydraulicActuator};

/// Which plant's loops to tune.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Plant {
    Hydraulic,
    Electric,
}

/// Arguments of `tune`.
#[derive(Args)]
pub struct TuneArgs {
    /// Plant (default: both).
    #[arg(long, value_enum)]
    plant: Option<Plant>,
    /// Communication (controller) steps h [s], comma separated.
    #[arg(long, value_name = "H,...", value_delimiter = ',', default_values_t = [1e-4])]
    step: Vec<f64>,
}

/// Arguments of `fig8-poles`.
#[derive(Args)]
pub struct Fig8Args {
    /// Compensation gains c (1 = nominal), comma separated.
    #[arg(
        long,
        value_name = "C,...",
        value_delimiter = ',',
        allow_negative_numbers = true,
        default_values_t = [0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5]
    )]
    gains: Vec<f64>,
    /// Leave out the J_m s (acceleration) term of H(11), as the
    /// ElectricTorqueController does by default.
    #[arg(long)]
    no_acceleration_term: bool,
    /// Also write the table as CSV to this file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
}

/// The loops of one actuator at step `h`: uncompensated; compensated in the
/// paper's ideal form (A_e -> 0, K_te out of Psi); and compensated as the
/// controller runs it (H(10)/H(11) computed from the velocity sampled at the
/// step, applied one step later, through the valve or motor dynamics).
fn loops(plant: Plant, h: f64) -> Result<(&'static str, Vec<(&'static str, SampledPlant)>)> {
    let (title, ideal, unc, sampled) = match plant {
        Plant::Hydraulic => {
            let p = Simulation::<HydraulicActuator>::with_start_values().model.p;
            let lin = linearise(&p, &OperatingPoint::at_start(&p, 1.0));
            (
                "hydraulic F/u at the E2 start point (valve opening P->A)",
                lin.force_per_command(1.0),
                load_compensation::hydraulic_loop(&p, 0.0, h)?,
                load_compensation::hydraulic_loop(&p, 1.0, h)?,
            )
        }
        Plant::Electric => {
            let p = Simulation::<ElectricActuator>::with_start_values().model.p;
            (
                "electric T_l/V (compensation: velocity term of H(11), the controller's default)",
                electric_linear::torque_per_voltage(&p, Compensation::velocity_only(1.0)),
                load_compensation::electric_loop(&p, 0.0, h)?,
                load_compensation::electric_loop(&p, 1.0, h)?,
            )
        }
    };
    Ok((
        title,
        vec![
            ("uncompensated", unc),
            ("comp. ideal", SampledPlant::new(&ideal, h)?),
            ("comp. sampled", sampled),
        ],
    ))
}

fn row(out: &mut String, name: &str, t: &Tuning, ms: f64) {
    // w_c printed with 1 decimal; gains in the parallel form of control::pid.
    let g = &t.gains;
    let _ = writeln!(
        out,
        "{name:<15}{:>11.4e}{:>11.4e}{:>11.4e}{:>10.2e}{:>9.1}{:>8.2}{:>8.2}{:>10.4}{:>8.2}{:>7}{:>8.1}",
        g.kp,
        g.ki,
        g.kd,
        g.tf,
        t.margins.gain_crossover,
        t.margins.phase_margin_deg,
        t.margins.gain_margin_db(),
        t.settling_time,
        100.0 * t.overshoot,
        t.evaluations,
        ms,
    );
}

/// `tune`: auto-tuned gains and margins of each loop, compensated and not.
pub fn tune(args: &TuneArgs) -> Result<()> {
    if let Some(h) = args.step.iter().find(|h| !(**h > 0.0 && h.is_finite())) {
        bail!("--step {h}: the communication step must be positive");
    }
    let which = match args.plant {
        Some(p) => vec![p],
        None => vec![Plant::Hydraulic, Plant::Electric],
    };
    let mut out = String::from(
        "Seed 000 PID auto-tuning: shortest 2 % settling time of the sampled loop\n\
         C(z) z^-1 G_zoh(z) subject to PM >= 60 deg, GM >= 6 dB, overshoot <= 5 %\n\
         (control::pid_tuning). w_c = the gain crossover with the smallest PM,\n\
         t_s = 2 % settling time, OS = overshoot. Compensated loops: 'ideal' = the\n\
         paper's algebraic form (A_e -> 0; K_te out of Psi), 'sampled' = the\n\
         compensation computed from the velocity sampled at the step and applied\n\
         one step later through the valve (motor) dynamics, as the controller runs it.\n",
    );
    for plant in which {
        for &h in &args.step {
            let (title, plants) = loops(plant, h)?;
            let _ = writeln!(out, "\n{title}, h = {h:e} s");
            let _ = writeln!(
                out,
                "{:<15}{:>11}{:>11}{:>11}{:>10}{:>9}{:>8}{:>8}{:>10}{:>8}{:>7}{:>8}",
                "loop",
                "K_p",
                "K_i",
                "K_d",
                "T_f [s]",
                "w_c",
                "PM",
                "GM dB",
                "t_s [s]",
                "OS %",
                "evals",
                "ms"
            );
            let mut ts = Vec::new();
            for (name, sp) in plants {
                let t0 = Instant::now();
                let t = tune_sampled(sp, &Criterion::default())
                    .with_context(|| format!("{name} loop, h = {h}"))?;
                let ms = 1e3 * t0.elapsed().as_secs_f64();
                row(&mut out, name, &t, ms);
                print!("{out}");
                out.clear();
                ts.push(t.settling_time);
            }
            let _ = writeln!(
                out,
                "t_s(uncompensated) / t_s(compensated): ideal {:.1}, sampled {:.1}",
                ts[0] / ts[1],
                ts[0] / ts[2]
            );
        }
    }
    print!("{out}");
    Ok(())
}

fn placement_text(p: Placement) -> &'static str {
    match p {
        Placement::BothLeft => "both left of zero",
        Placement::OneEachSide => "one on each side",
        Placement::BothRight => "both right of zero",
        Placement::Cancelled => "pole on the zero",
    }
}

fn complex_text(z: &actuator_fmus::analysis::Complex<f64>) -> String {
    if z.im.abs() < 1e-9 * z.norm().max(1.0) {
        format!("{:.4}", z.re)
    } else {
        format!("{:.3}{:+.3}j", z.re, z.im)
    }
}

/// `fig8-poles`: dominant open-loop poles and the load zero per compensation gain.
pub fn fig8_poles(args: &Fig8Args) -> Result<()> {
    let p = Simulation::<ElectricActuator>::with_start_values().model.p;
    let accel = !args.no_acceleration_term;
    let mut out = format!(
        "Fig. 8 (seed 000): open-loop poles of T_l/V with compensation gain c, H(7) and H(11) \
         {} the J_m s term.\nLoad zero -B_l/J_l = {:.4} rad/s. Dominant = the two poles of \
         smallest modulus.\n\n{:>6}{:>22}{:>22}{:>22}   placement\n",
        if accel { "with" } else { "without" },
        electric_linear::load_zero(&p),
        "c",
        "dominant 1",
        "dominant 2",
        "third pole",
    );
    let mut csv = String::from("c,zero,p1_re,p1_im,p2_re,p2_im,p3_re,p3_im,placement\n");
    for &c in &args.gains {
        let f = electric_linear::fig8_poles(
            &p,
            Compensation {
                gain: c,
                acceleration: accel,
            },
        );
        let third = f.poles.get(2).map(complex_text).unwrap_or_default();
        let _ = writeln!(
            out,
            "{c:>6}{:>22}{:>22}{:>22}   {}",
            complex_text(&f.dominant[0]),
            complex_text(&f.dominant[1]),
            third,
            placement_text(f.placement)
        );
        let _ = write!(csv, "{c},{}", f.zero);
        for z in &f.poles {
            let _ = write!(csv, ",{},{}", z.re, z.im);
        }
        let _ = writeln!(csv, ",{:?}", f.placement);
    }
    print!("{out}");
    if let Some(path) = &args.csv {
        std::fs::write(path, csv).with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
