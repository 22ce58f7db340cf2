//! `actuator-fmus run`: a fixed-step co-simulation master for .ssp systems
//! and single .fmu files, on the `fmi` crate's importer; and `sweep`, the
//! same master over many designs.
//!
//! * `ssd`, `model_info`: reading SystemStructure.ssd and modelDescription.xml
//! * `slave`: one FMU instance, with errors that name instance, call and time
//! * `system`: components, connections and parameter values, all checked
//! * `values`: `--set` and SSV values against a variable's type and unit
//! * `configure`: `--set` moving the controllers' copies, their period,
//!   the copy check
//! * `inputs`: `--input FILE.csv`, inputs driven from a time series
//! * `master`: the Jacobi / Gauss–Seidel loop, recording, progress
//! * `sweep`, `designs`, `metrics`: design studies (grids, Latin
//!   hypercubes), metrics of the recorded signals, one CSV row per design;
//!   `sweep::serve`, a process answering ranges of designs (Dask workers)
//! * `fmu_log`: what the FMUs log, attached to the error of a failed call
//! * `output`, `csv_text`: the CSV, written atomically and without a
//!   String per value; `interrupt`: cleaning up on SIGINT/SIGTERM
//! * `units`: values given in a unit the variable declares (`160 bar`)
//! * `info`: `actuator-fmus info`, what an .fmu or .ssp holds

mod args;
mod configure;
mod csv_text;
pub mod designs;
mod fmu_log;
pub mod info;
pub mod inputs;
mod interrupt;
mod master;
pub mod metrics;
mod model_info;
pub mod output;
mod slave;
mod ssd;
pub mod sweep;
mod system;
mod units;
mod values;

use std::io::Write;

use anyhow::{bail, Context, Result};

pub use args::{RunArgs, SimArgs};
use master::{Order, Plan, Probe};

pub fn run(args: &RunArgs) -> Result<()> {
    fmu_log::install();
    interrupt::install();
    let loading = std::time::Instant::now();
    let mut sys = system::load(&args.file)?;
    let loading = loading.elapsed();
    let mut plan = plan(&sys, &args.sim)?;
    plan.record_every = record_every(args.output_interval, plan.step)?;
    let notes = sys.configure(&args.sim.set, args.sim.model_error, plan.step)?;
    let probes = probes(&sys, &args.record)?;
    let inputs = read_inputs(&sys, &args.sim, &plan)?;
    let mut out = output::Output::open(args.out.as_deref())?;
    let started = std::time::Instant::now();
    master::initialise(&mut sys, &plan, inputs.as_ref())?;
    let initialisation = started.elapsed();
    // Once the FMUs have taken the values: a failed run is one line.
    for note in notes {
        eprintln!("{note}");
    }
    // The header only once the FMUs have initialised: a refused value
    // leaves standard output empty.
    let header: Vec<&str> = std::iter::once("time")
        .chain(probes.iter().map(|p| p.header.as_str()))
        .collect();
    writeln!(out, "{}", header.join(","))?;
    let mut row = csv_text::RowWriter::default();
    let mut rows = 0;
    // Rows are formatted into one buffer and written 64 kB at a time,
    // past the output's own buffer (one copy less of every row).
    const BATCH: usize = 1 << 16;
    let result = master::run_steps(
        &mut sys,
        &plan,
        &probes,
        inputs.as_ref(),
        &mut |time, values| {
            row.row(time, values);
            if row.line.len() >= BATCH {
                out.write_all(&row.line)?;
                row.line.clear();
            }
            rows += 1;
            Ok(())
        },
    );
    // The rows so far also when the run failed, as a buffered writer
    // would have written them.
    let last_rows = out.write_all(&row.line);
    let steps = result?;
    last_rows?;
    out.finish()?;
    let stats = master::Stats {
        steps,
        rows,
        initialisation,
        stepping: started.elapsed() - initialisation,
    };
    let order = match plan.order {
        Order::Jacobi => "Jacobi",
        Order::GaussSeidel => "Gauss-Seidel",
    };
    let dest = args
        .out
        .as_ref()
        .map(|p| format!(", wrote {}", p.display()))
        .unwrap_or_default();
    let driven = inputs
        .as_ref()
        .map(|i| format!("; inputs {}", i.describe()))
        .unwrap_or_default();
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    eprintln!(
        "{}: {} steps of {} s from {} to {} s ({order}, {} FMU instances) in {:.1} ms \
         (loading {:.1} ms, initialisation {:.1} ms, steps {:.1} ms); {} rows of {} variable(s){driven}{dest}",
        sys.name,
        stats.steps,
        plan.step,
        plan.start,
        plan.stop,
        sys.slaves.len(),
        ms(loading + stats.initialisation + stats.stepping),
        ms(loading),
        ms(stats.initialisation),
        ms(stats.stepping),
        stats.rows,
        probes.len()
    );
    Ok(())
}

/// `--output-interval DT` as a number of steps: DT must be a whole
/// multiple of the step (to 1e-9), so that rows fall on communication points.
fn record_every(interval: Option<f64>, step: f64) -> Result<usize> {
    let Some(dt) = interval else {
        return Ok(1);
    };
    if !(dt > 0.0 && dt.is_finite()) {
        bail!("--output-interval {dt}: must be a positive number of seconds");
    }
    let ratio = dt / step;
    let n = ratio.round();
    if n < 1.0 || (ratio - n).abs() > 1e-9 * ratio {
        bail!(
            "--output-interval {dt}: must be a multiple of the step {step} s (it is {ratio:.4} steps); \
             give --step {} or an interval of a whole number of steps",
            if n < 1.0 { dt } else { dt / n }
        );
    }
    Ok(n as usize)
}

/// `--input`, read and checked against the run's time span.
fn read_inputs(sys: &system::System, sim: &SimArgs, plan: &Plan) -> Result<Option<inputs::Inputs>> {
    let Some(path) = &sim.input else {
        return Ok(None);
    };
    let inputs = inputs::Inputs::read(path, sys, sim.interpolation)?;
    inputs.check_covers(plan.start, plan.stop)?;
    Ok(Some(inputs))
}

/// The recorded variables: as asked, or every output of every component.
fn probes(sys: &system::System, record: &[String]) -> Result<Vec<Probe>> {
    let single = sys.slaves.len() == 1 && sys.links.is_empty();
    if record.is_empty() {
        let mut out = Vec::new();
        for (i, s) in sys.slaves.iter().enumerate() {
            for v in s.info().vars.iter().filter(|v| v.causality == "output") {
                let header = if single {
                    v.name.clone()
                } else {
                    format!("{}.{}", s.name, v.name)
                };
                out.push(Probe {
                    header,
                    slave: i,
                    var: v.clone(),
                });
            }
        }
        return Ok(out);
    }
    record
        .iter()
        .map(|path| probe(sys, path).with_context(|| format!("--record {path}")))
        .collect()
}

/// One recorded variable, `component.variable`.
fn probe(sys: &system::System, path: &str) -> Result<Probe> {
    let (i, var) = sys.resolve(path.trim())?;
    if var.ty == model_info::VarType::String {
        bail!("String variables are not supported");
    }
    Ok(Probe {
        header: path.trim().to_string(),
        slave: i,
        var: var.clone(),
    })
}

fn plan(sys: &system::System, args: &SimArgs) -> Result<Plan> {
    let e = sys.experiment;
    let start = e.start.unwrap_or(0.0);
    let stop = args
        .stop
        .or(e.stop)
        .context("no stop time in the file: give --stop")?;
    let fmu_step = sys
        .slaves
        .iter()
        .filter_map(|s| s.info().experiment.step)
        .reduce(f64::min);
    let step = args
        .step
        .or(e.step)
        .or(fmu_step)
        .context("no step size in the file: give --step")?;
    if !(step > 0.0 && step.is_finite()) {
        bail!("--step {step}: must be a positive number of seconds");
    }
    if !(stop.is_finite() && stop > start) {
        bail!("--stop {stop}: must be after the start time {start} s");
    }
    let plan = Plan {
        start,
        stop,
        step,
        order: args.order,
        first_inputs: args.first_inputs,
        progress: true,
        record_every: 1,
    };
    plan.check()?;
    if let Some(last) = plan.shortened_last_step() {
        eprintln!(
            "note: the step {step} s does not divide the run from {start} to {stop} s: \
             the last step is shortened to {} s to end at {stop} s",
            fmi2_export::format_real(format!("{last:.12e}").parse().unwrap_or(last))
        );
    }
    Ok(plan)
}
