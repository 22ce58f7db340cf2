//! The fixed-step master. Jacobi: every FMU reads the others' outputs at
//! the communication point, then all step. Gauss–Seidel: FMUs step one after
//! another in the system's order, each reading the outputs its predecessors
//! have just computed for the end of the step.

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

use anyhow::{bail, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::model_info::VarInfo;
use super::system::System;

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Order {
    Jacobi,
    GaussSeidel,
}

pub struct Plan {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    pub order: Order,
}

impl Plan {
    /// Number of steps; the last one is shortened to end exactly at `stop`.
    fn steps(&self) -> usize {
        ((self.stop - self.start) / self.step - 1e-9)
            .ceil()
            .max(0.0) as usize
    }

    fn time(&self, k: usize) -> f64 {
        (self.start + k as f64 * self.step).min(self.stop)
    }
}

/// A variable written to the CSV.
pub struct Probe {
    pub header: String,
    pub slave: usize,
    pub var: VarInfo,
}

pub struct Stats {
    pub steps: usize,
    pub rows: usize,
    /// Setup, parameters and initialisation (where the controllers tune).
    pub initialisation: Duration,
    /// The steps, exchanges and recording.
    pub stepping: Duration,
}

/// A run that has not finished after this long shows a progress bar (when
/// stderr is a terminal); short runs and logs stay clean.
const PROGRESS_AFTER: Duration = Duration::from_secs(1);

fn exchange(sys: &mut System, into: Option<usize>, time: f64) -> Result<()> {
    let System { links, slaves, .. } = sys;
    for l in links.iter().filter(|l| into.is_none_or(|i| i == l.to.0)) {
        let value = slaves[l.from.0].get(&l.from.1, time)?;
        slaves[l.to.0].set(&l.to.1, value, time)?;
    }
    Ok(())
}

fn record(sys: &mut System, probes: &[Probe], time: f64, out: &mut dyn Write) -> Result<()> {
    // Times are start + k h; 12 digits drop the rounding noise of k h
    // (0.049800000000000004) from the column people read.
    let shown: f64 = format!("{time:.12e}").parse().unwrap_or(time);
    let mut line = fmi2_export::format_real(shown);
    for p in probes {
        line.push(',');
        line.push_str(&sys.slaves[p.slave].get(&p.var, time)?.csv());
    }
    line.push('\n');
    out.write_all(line.as_bytes())?;
    Ok(())
}

/// "NAME [=====>    ] 120/1000 steps, 3s left" on `target`.
pub fn progress_bar(len: u64, unit: &str, target: ProgressDrawTarget) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(len), target);
    bar.set_style(
        ProgressStyle::with_template(&format!(
            "{{msg}} [{{wide_bar}}] {{pos}}/{{len}} {unit}, {{eta}} left"
        ))
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar
}

pub fn simulate(
    sys: &mut System,
    plan: &Plan,
    probes: &[Probe],
    out: &mut dyn Write,
) -> Result<Stats> {
    let started = Instant::now();
    if !(plan.step > 0.0
        && plan.step.is_finite()
        && plan.stop > plan.start
        && plan.stop.is_finite())
    {
        bail!(
            "need a positive step and a stop time after the start (step {} s, start {} s, stop {} s)",
            plan.step,
            plan.start,
            plan.stop
        );
    }
    for s in &mut sys.slaves {
        s.setup(plan.start, plan.stop)?;
    }
    for (i, var, value) in sys.parameters.clone() {
        sys.slaves[i].set(&var, value, plan.start)?;
    }
    for s in &mut sys.slaves {
        s.exit_initialization(plan.start)?;
    }
    let initialisation = started.elapsed();
    let header: Vec<&str> = std::iter::once("time")
        .chain(probes.iter().map(|p| p.header.as_str()))
        .collect();
    writeln!(out, "{}", header.join(","))?;
    exchange(sys, None, plan.start)?;
    record(sys, probes, plan.start, out)?;

    let n = plan.steps();
    let bar = progress_bar(n as u64, "steps", ProgressDrawTarget::hidden());
    bar.set_message(sys.name.clone());
    let mut shown = false;
    for k in 0..n {
        let (t, t_next) = (plan.time(k), plan.time(k + 1));
        let h = t_next - t;
        match plan.order {
            Order::Jacobi => {
                for s in &mut sys.slaves {
                    s.do_step(t, h)?;
                }
            }
            Order::GaussSeidel => {
                for i in 0..sys.slaves.len() {
                    exchange(sys, Some(i), t)?;
                    sys.slaves[i].do_step(t, h)?;
                }
            }
        }
        exchange(sys, None, t_next)?;
        record(sys, probes, t_next, out)?;
        if k % 1024 == 0 {
            if !shown && started.elapsed() > PROGRESS_AFTER && std::io::stderr().is_terminal() {
                bar.set_draw_target(ProgressDrawTarget::stderr());
                shown = true;
            }
            bar.set_position(k as u64);
        }
    }
    bar.finish_and_clear();
    for s in &mut sys.slaves {
        s.terminate(plan.stop)?;
    }
    out.flush()?;
    Ok(Stats {
        steps: n,
        rows: n + 1,
        initialisation,
        stepping: started.elapsed() - initialisation,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_end_exactly_at_stop() {
        let p = Plan {
            start: 0.0,
            stop: 0.5,
            step: 1e-4,
            order: Order::Jacobi,
        };
        assert_eq!(p.steps(), 5000);
        assert_eq!(p.time(5000), 0.5);
        let p = Plan {
            stop: 0.25,
            step: 0.1,
            ..p
        };
        assert_eq!(p.steps(), 3);
        assert!((p.time(3) - p.time(2) - 0.05).abs() < 1e-12);
    }
}
