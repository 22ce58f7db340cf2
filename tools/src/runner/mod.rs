//! `actuator-fmus run`: a fixed-step co-simulation master for .ssp systems
//! and single .fmu files, on the `fmi` crate's importer.
//!
//! * `ssd`, `model_info`: reading SystemStructure.ssd and modelDescription.xml
//! * `slave`: one FMU instance, with errors that name instance, call and time
//! * `system`: components, connections and parameter values, all checked
//! * `values`: `--set` and SSV values against a variable's type and unit
//! * `master`: the Jacobi / Gauss–Seidel loop, CSV recording, progress
//! * `fmu_log`: what the FMUs log, attached to the error of a failed call

mod args;
mod fmu_log;
mod master;
mod model_info;
mod slave;
mod ssd;
pub mod sweep;
mod system;
mod values;

use std::io::Write;

use anyhow::{bail, Context, Result};

pub use args::RunArgs;
use master::{Order, Plan, Probe};

pub fn run(args: &RunArgs) -> Result<()> {
    fmu_log::install();
    let loading = std::time::Instant::now();
    let mut sys = system::load(&args.file)?;
    let loading = loading.elapsed();
    for text in &args.set {
        sys.add_override(text)?;
    }
    let probes = probes(&sys, &args.record)?;
    let plan = plan(&sys, args)?;
    let mut out: Box<dyn Write> = match &args.out {
        Some(path) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(path)
                .with_context(|| format!("cannot create {}", path.display()))?,
        )),
        None => Box::new(std::io::BufWriter::new(std::io::stdout().lock())),
    };
    let stats = master::simulate(&mut sys, &plan, &probes, &mut out)?;
    let order = match plan.order {
        Order::Jacobi => "Jacobi",
        Order::GaussSeidel => "Gauss-Seidel",
    };
    let dest = args
        .out
        .as_ref()
        .map(|p| format!(", wrote {}", p.display()))
        .unwrap_or_default();
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    eprintln!(
        "{}: {} steps of {} s from {} to {} s ({order}, {} FMU instances) in {:.1} ms \
         (loading {:.1} ms, initialisation {:.1} ms, steps {:.1} ms); {} rows of {} variable(s){dest}",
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
        .map(|path| {
            let (i, var) = sys
                .resolve(path.trim())
                .with_context(|| format!("--record {path}"))?;
            if var.ty == model_info::VarType::String {
                bail!("--record {path}: String variables are not supported");
            }
            Ok(Probe {
                header: path.trim().to_string(),
                slave: i,
                var: var.clone(),
            })
        })
        .collect()
}

fn plan(sys: &system::System, args: &RunArgs) -> Result<Plan> {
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
    Ok(Plan {
        start,
        stop,
        step,
        order: args.order,
    })
}
