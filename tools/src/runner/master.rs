//! The fixed-step master. Jacobi: every FMU reads the others' outputs at
//! the communication point, then all step. Gauss–Seidel: FMUs step one after
//! another in the system's order, each reading the outputs its predecessors
//! have just computed for the end of the step.
//!
//! A run is [`initialise`] (setup, parameter values, inputs at the start
//! time, exit initialisation) then [`run_steps`]; the recorded variables
//! go to a sink one communication point at a time (the CSV of `run`, the
//! signals a sweep computes its metrics from).

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use anyhow::{bail, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::inputs::Inputs;
use super::model_info::{VarInfo, VarType};
use super::system::System;
use super::values::Value;

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Order {
    Jacobi,
    GaussSeidel,
}

/// What connected inputs hold during the first step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FirstInputs {
    /// The initial values of the outputs they are connected to, set after
    /// fmi2ExitInitializationMode (as the FMI 2.0 standard's example master
    /// and scripts/experiments/cosim.py).
    Outputs,
    /// The same values, set in Initialization Mode and passed on until
    /// none changes, so that every FMU initialises with its connected
    /// inputs (as libcosim's initialisation).
    Propagated,
    /// Zero, as fmpy's `simulate_ssp` starts every connector.
    Zero,
}

#[derive(Debug, Clone, Copy)]
pub struct Plan {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    pub order: Order,
    pub first_inputs: FirstInputs,
    /// Show a progress bar on a terminal when the run takes long.
    pub progress: bool,
    /// Record every n-th communication point (and the last one).
    pub record_every: usize,
}

impl Plan {
    /// The last step's length when the step does not divide the run (it is
    /// shortened to end exactly at `stop`), else None.
    pub fn shortened_last_step(&self) -> Option<f64> {
        let n = self.steps();
        let last = self.stop - self.time(n.saturating_sub(1));
        (n > 0 && (self.step - last).abs() > 1e-9 * self.step).then_some(last)
    }

    /// Number of steps; the last one is shortened to end exactly at `stop`.
    pub fn steps(&self) -> usize {
        ((self.stop - self.start) / self.step - 1e-9)
            .ceil()
            .max(0.0) as usize
    }

    /// Communication point `k`: start + k h, the last one exactly `stop`.
    pub fn time(&self, k: usize) -> f64 {
        (self.start + k as f64 * self.step).min(self.stop)
    }

    pub fn check(&self) -> Result<()> {
        if !(self.step > 0.0
            && self.step.is_finite()
            && self.stop > self.start
            && self.stop.is_finite())
        {
            bail!(
                "need a positive step and a stop time after the start (step {} s, start {} s, stop {} s)",
                self.step,
                self.start,
                self.stop
            );
        }
        if self.record_every == 0 {
            bail!("record_every must be at least 1");
        }
        if self.first_inputs == FirstInputs::Zero && self.order != Order::Jacobi {
            bail!("--first-inputs zero needs --order jacobi");
        }
        Ok(())
    }
}

/// A variable recorded at every communication point.
#[derive(Debug, Clone)]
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

/// The connections as the master passes them: Real ones grouped by the
/// pair of FMUs they join (one fmi2GetReal and one fmi2SetReal per pair and
/// exchange), the others one by one.
struct Exchange {
    groups: Vec<Group>,
    others: Vec<usize>,
}

struct Group {
    from: usize,
    to: usize,
    from_vrs: Vec<u32>,
    to_vrs: Vec<u32>,
    values: Vec<f64>,
    /// "ctrl.force_measured, ctrl.position_measured", for errors.
    names: String,
}

impl Exchange {
    fn new(sys: &System) -> Exchange {
        let mut groups: Vec<Group> = Vec::new();
        let mut others = Vec::new();
        for (k, l) in sys.links.iter().enumerate() {
            if l.from.1.ty != VarType::Real || l.to.1.ty != VarType::Real {
                others.push(k);
                continue;
            }
            let name = format!("{}.{}", sys.slaves[l.to.0].name, l.to.1.name);
            match groups
                .iter_mut()
                .find(|g| g.from == l.from.0 && g.to == l.to.0)
            {
                Some(g) => {
                    g.from_vrs.push(l.from.1.vr);
                    g.to_vrs.push(l.to.1.vr);
                    g.values.push(0.0);
                    g.names.push_str(", ");
                    g.names.push_str(&name);
                }
                None => groups.push(Group {
                    from: l.from.0,
                    to: l.to.0,
                    from_vrs: vec![l.from.1.vr],
                    to_vrs: vec![l.to.1.vr],
                    values: vec![0.0],
                    names: name,
                }),
            }
        }
        Exchange { groups, others }
    }

    /// Outputs to inputs, into every FMU (`None`) or into one.
    fn run(&mut self, sys: &mut System, into: Option<usize>, time: f64) -> Result<()> {
        let System { links, slaves, .. } = sys;
        for g in self
            .groups
            .iter_mut()
            .filter(|g| into.is_none_or(|i| i == g.to))
        {
            slaves[g.from].get_reals(&g.from_vrs, &mut g.values, time)?;
            slaves[g.to].set_reals(&g.to_vrs, &g.values, time, &g.names)?;
        }
        for l in self
            .others
            .iter()
            .map(|&k| &links[k])
            .filter(|l| into.is_none_or(|i| i == l.to.0))
        {
            let value = slaves[l.from.0].get(&l.from.1, time)?;
            slaves[l.to.0].set(&l.to.1, value, time)?;
        }
        Ok(())
    }
}

/// Every connected input set to zero of its type (fmpy's first step).
fn zero_inputs(sys: &mut System, time: f64) -> Result<()> {
    let System { links, slaves, .. } = sys;
    for l in links.iter() {
        let zero = match l.to.1.ty {
            VarType::Real => Value::Real(0.0),
            VarType::Boolean => Value::Boolean(false),
            _ => Value::Integer(0),
        };
        slaves[l.to.0].set(&l.to.1, zero, time)?;
    }
    Ok(())
}

/// Reads the probes: Real ones with one fmi2GetReal per FMU.
struct Sampler {
    /// (slave, value references, probe indices)
    reals: Vec<(usize, Vec<u32>, Vec<usize>)>,
    others: Vec<usize>,
    buffer: Vec<f64>,
}

impl Sampler {
    fn new(probes: &[Probe]) -> Sampler {
        let mut reals: Vec<(usize, Vec<u32>, Vec<usize>)> = Vec::new();
        let mut others = Vec::new();
        for (k, p) in probes.iter().enumerate() {
            if p.var.ty != VarType::Real {
                others.push(k);
            } else if let Some(r) = reals.iter_mut().find(|r| r.0 == p.slave) {
                r.1.push(p.var.vr);
                r.2.push(k);
            } else {
                reals.push((p.slave, vec![p.var.vr], vec![k]));
            }
        }
        let longest = reals.iter().map(|r| r.1.len()).max().unwrap_or(0);
        Sampler {
            reals,
            others,
            buffer: vec![0.0; longest],
        }
    }

    fn sample(
        &mut self,
        sys: &mut System,
        probes: &[Probe],
        time: f64,
        row: &mut Vec<Value>,
    ) -> Result<()> {
        row.clear();
        row.resize(probes.len(), Value::Real(0.0));
        for (slave, vrs, at) in &self.reals {
            let values = &mut self.buffer[..vrs.len()];
            sys.slaves[*slave].get_reals(vrs, values, time)?;
            for (k, v) in at.iter().zip(values.iter()) {
                row[*k] = Value::Real(*v);
            }
        }
        for &k in &self.others {
            row[k] = sys.slaves[probes[k].slave].get(&probes[k].var, time)?;
        }
        Ok(())
    }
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

/// Setup, the system's parameter values (file, then `--set`), the
/// inputs' values at the start time, and exit initialisation, for every
/// FMU of the system.
pub fn initialise(sys: &mut System, plan: &Plan, inputs: Option<&Inputs>) -> Result<()> {
    plan.check()?;
    for s in &mut sys.slaves {
        s.setup(plan.start, plan.stop)?;
    }
    for (i, var, value) in sys.parameters.clone() {
        sys.slaves[i].set(&var, value, plan.start)?;
    }
    if let Some(inputs) = inputs {
        inputs.apply(sys, plan.start)?;
    }
    if plan.first_inputs == FirstInputs::Propagated {
        propagate_initial_values(sys, plan.start)?;
    }
    for s in &mut sys.slaves {
        s.exit_initialization(plan.start)?;
    }
    Ok(())
}

/// In Initialization Mode: connected inputs set from the outputs, pass
/// after pass until no connection's value changes. One pass per FMU, plus
/// the one that sees nothing change, settles any chain without an
/// algebraic loop; a loop that has not settled by then is left as it is.
pub fn propagate_initial_values(sys: &mut System, time: f64) -> Result<()> {
    let mut exchange = Exchange::new(sys);
    let mut last: Option<Vec<u64>> = None;
    for _ in 0..=sys.slaves.len() {
        exchange.run(sys, None, time)?;
        let now: Vec<u64> = exchange
            .groups
            .iter()
            .flat_map(|g| g.values.iter().map(|v| v.to_bits()))
            .collect();
        if last.as_ref() == Some(&now) {
            break;
        }
        last = Some(now);
    }
    Ok(())
}

/// The steps of an initialised system: `sink(time, values of probes)` at
/// every `plan.record_every`-th communication point, start and stop
/// included. Returns the number of steps.
pub fn run_steps(
    sys: &mut System,
    plan: &Plan,
    probes: &[Probe],
    inputs: Option<&Inputs>,
    sink: &mut dyn FnMut(f64, &[Value]) -> Result<()>,
) -> Result<usize> {
    let started = Instant::now();
    let mut row = Vec::with_capacity(probes.len());
    let mut exchange = Exchange::new(sys);
    let mut sampler = Sampler::new(probes);
    match plan.first_inputs {
        FirstInputs::Outputs | FirstInputs::Propagated => exchange.run(sys, None, plan.start)?,
        FirstInputs::Zero => zero_inputs(sys, plan.start)?,
    }
    if let Some(inputs) = inputs {
        inputs.apply(sys, plan.start)?;
    }
    sampler.sample(sys, probes, plan.start, &mut row)?;
    sink(plan.start, &row)?;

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
                    exchange.run(sys, Some(i), t)?;
                    sys.slaves[i].do_step(t, h)?;
                }
            }
        }
        exchange.run(sys, None, t_next)?;
        if let Some(inputs) = inputs {
            inputs.apply(sys, t_next)?;
        }
        if (k + 1) % plan.record_every == 0 || k + 1 == n {
            sampler.sample(sys, probes, t_next, &mut row)?;
            sink(t_next, &row)?;
        }
        if plan.progress && k % 1024 == 0 {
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
    Ok(n)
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
            first_inputs: FirstInputs::Outputs,
            progress: false,
            record_every: 1,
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
        assert!((p.shortened_last_step().unwrap() - 0.05).abs() < 1e-12);
        let p = Plan { stop: 0.3, ..p };
        assert_eq!(p.shortened_last_step(), None);
    }

    #[test]
    fn zero_first_inputs_need_jacobi() {
        let p = Plan {
            start: 0.0,
            stop: 1.0,
            step: 0.1,
            order: Order::GaussSeidel,
            first_inputs: FirstInputs::Zero,
            progress: false,
            record_every: 1,
        };
        assert!(format!("{}", p.check().unwrap_err()).contains("jacobi"));
    }
}
