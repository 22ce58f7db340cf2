//! `actuator-fmus sweep`: N independent E2 closed loops
//! (HydraulicForceController + HydraulicActuator, force step at t = 0,
//! fixed-step Jacobi as `run` and `cosim.py`) over a grid of
//! compensation_gain x plant load_mass, in parallel threads, one CSV summary
//! row per run. The controller keeps its own (nominal) load model unless
//! `--match-mass`, so the load mass axis is a model error.
//!
//! The FMUs run in process (the same code as the .fmu archives, without the
//! dynamic loader); runs are independent, so the result does not depend on
//! the number of threads and rows come out in grid order.

use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{bail, Context, Result};

use actuator_fmus::fmi2::instance::Value;
use actuator_fmus::fmi2::{BaseType, FmuModel, Instance};
use actuator_fmus::models::{HydraulicActuator, HydraulicForceController};

#[derive(clap::Args, Debug, Clone)]
pub struct SweepArgs {
    /// Controller compensation_gain values (comma separated).
    #[arg(long, value_delimiter = ',', default_values_t = [0.0, 0.5, 1.0])]
    pub gains: Vec<f64>,
    /// Plant load_mass values in kg (comma separated).
    #[arg(long, value_delimiter = ',', default_values_t = [25.0, 50.0, 100.0])]
    pub masses: Vec<f64>,
    /// Also give the controller the plant's load mass (no model error).
    #[arg(long)]
    pub match_mass: bool,
    /// Force step amplitude in N.
    #[arg(long, default_value_t = 100.0)]
    pub amplitude: f64,
    /// Stop time in s.
    #[arg(long, default_value_t = 0.3)]
    pub stop: f64,
    /// Communication step in s.
    #[arg(long, default_value_t = 1e-4)]
    pub step: f64,
    /// Worker threads (default: available parallelism).
    #[arg(long)]
    pub threads: Option<usize>,
    /// CSV output (standard output when not given).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// One run's summary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    pub gain: f64,
    pub mass: f64,
    /// 2 % settling time in s (the stop time when it never settles).
    pub settling_time: f64,
    /// Peak above the step, relative to it.
    pub overshoot: f64,
    /// The force at the stop time, N.
    pub final_force: f64,
    /// Finite, bounded (|F| <= 3 x step) and not diverging: the error at the
    /// stop time is no larger than at half time (or within the 2 % band).
    pub stable: bool,
    /// Within the 2 % band at the stop time.
    pub settled: bool,
}

pub const HEADER: &str =
    "compensation_gain,load_mass,settling_time,overshoot,final_force,stable,settled";

impl Summary {
    /// `{:e}` prints the shortest string that reads back to the same f64,
    /// so another master can compare the rows exactly.
    pub fn csv(&self) -> String {
        format!(
            "{:e},{:e},{:e},{:e},{:e},{},{}",
            self.gain,
            self.mass,
            self.settling_time,
            self.overshoot,
            self.final_force,
            self.stable,
            self.settled
        )
    }
}

fn vr<M: FmuModel>(name: &str) -> u32 {
    M::variables()
        .iter()
        .find(|v| v.name == name)
        .map(|v| v.value_reference)
        .unwrap_or_else(|| panic!("{} has no variable {name}", M::NAME))
}

fn call<T>(what: &str, r: Result<T, actuator_fmus::fmi2::CallError>) -> Result<T> {
    r.map_err(|e| anyhow::anyhow!("{what}: {e:?}"))
}

/// One closed-loop run: force at every communication point.
pub fn simulate(args: &SweepArgs, gain: f64, mass: f64) -> Result<Vec<f64>> {
    type Ct = HydraulicForceController;
    type Pl = HydraulicActuator;
    let mut ctrl = Instance::<Ct>::in_process("ctrl");
    let mut plant = Instance::<Pl>::in_process("plant");
    call("ctrl enter", ctrl.enter_initialization_mode())?;
    call("plant enter", plant.enter_initialization_mode())?;
    call(
        "set compensation_gain",
        ctrl.set(BaseType::Real, &[vr::<Ct>("compensation_gain")], |_| {
            Value::Real(gain)
        }),
    )?;
    call(
        "set load_mass",
        plant.set(BaseType::Real, &[vr::<Pl>("load_mass")], |_| {
            Value::Real(mass)
        }),
    )?;
    if args.match_mass {
        call(
            "set ctrl load_mass",
            ctrl.set(BaseType::Real, &[vr::<Ct>("load_mass")], |_| {
                Value::Real(mass)
            }),
        )?;
    }
    call("ctrl exit", ctrl.exit_initialization_mode())?;
    call("plant exit", plant.exit_initialization_mode())?;
    let sensors = [
        ("force", "force_measured"),
        ("position", "position_measured"),
        ("velocity", "velocity_measured"),
        ("pressure_a", "pressure_a_measured"),
        ("pressure_b", "pressure_b_measured"),
    ];
    let from: Vec<u32> = sensors.iter().map(|(o, _)| vr::<Pl>(o)).collect();
    let to: Vec<u32> = sensors.iter().map(|(_, i)| vr::<Ct>(i)).collect();
    let (cmd_out, cmd_in) = (vr::<Ct>("valve_command"), vr::<Pl>("valve_command"));
    call(
        "set force_reference",
        ctrl.set(BaseType::Real, &[vr::<Ct>("force_reference")], |_| {
            Value::Real(args.amplitude)
        }),
    )?;
    let n = ((args.stop / args.step) - 1e-9).ceil().max(0.0) as usize;
    let mut force = Vec::with_capacity(n + 1);
    let mut y = [0.0; 5];
    let mut u = 0.0;
    for k in 0..=n {
        let t = k as f64 * args.step;
        call(
            "plant get",
            plant.get(BaseType::Real, &from, |i, v| {
                if let Value::Real(x) = v {
                    y[i] = x
                }
            }),
        )?;
        force.push(y[0]);
        if k == n {
            break;
        }
        call(
            "ctrl get",
            ctrl.get(BaseType::Real, &[cmd_out], |_, v| {
                if let Value::Real(x) = v {
                    u = x
                }
            }),
        )?;
        call(
            "ctrl set",
            ctrl.set(BaseType::Real, &to, |i| Value::Real(y[i])),
        )?;
        call(
            "plant set",
            plant.set(BaseType::Real, &[cmd_in], |_| Value::Real(u)),
        )?;
        let h = args.step.min(args.stop - t);
        if call("ctrl doStep", ctrl.do_step(t, h)).is_err()
            || call("plant doStep", plant.do_step(t, h)).is_err()
        {
            // A failed step (e.g. the integrator diverging) is an unstable run.
            force.push(f64::NAN);
            break;
        }
    }
    Ok(force)
}

/// Settling time (2 % band, last exit), overshoot, stability of a step response.
pub fn summarise(gain: f64, mass: f64, force: &[f64], amplitude: f64, step: f64) -> Summary {
    let finite = force.iter().all(|f| f.is_finite());
    let last = *force.last().unwrap_or(&f64::NAN);
    let peak = force.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let overshoot = ((peak - amplitude) / amplitude).max(0.0);
    let outside = force
        .iter()
        .rposition(|f| !f.is_finite() || ((f - amplitude) / amplitude).abs() > 0.02);
    let settling_time = match outside {
        None => 0.0,
        Some(k) => (k + 1) as f64 * step,
    };
    let a = amplitude.abs();
    let err_end = (last - amplitude).abs();
    let err_mid = (force[force.len() / 2] - amplitude).abs();
    let bounded = force.iter().all(|f| f.abs() <= 3.0 * a);
    let settled = finite && err_end <= 0.02 * a;
    let stable = finite && bounded && (err_end <= err_mid || settled);
    Summary {
        gain,
        mass,
        settling_time: settling_time.min((force.len() - 1) as f64 * step),
        overshoot,
        final_force: last,
        stable,
        settled,
    }
}

/// Every grid point, gains outer, masses inner, on `threads` threads.
pub fn run_grid(args: &SweepArgs, threads: usize) -> Result<Vec<Summary>> {
    let points: Vec<(f64, f64)> = args
        .gains
        .iter()
        .flat_map(|&g| args.masses.iter().map(move |&m| (g, m)))
        .collect();
    let results: Mutex<Vec<Option<Result<Summary>>>> =
        Mutex::new((0..points.len()).map(|_| None).collect());
    let next = AtomicUsize::new(0);
    // Drawn only when stderr is a terminal (indicatif hides it otherwise).
    let bar = super::master::progress_bar(
        points.len() as u64,
        "runs",
        indicatif::ProgressDrawTarget::stderr(),
    );
    bar.set_message("sweep");
    std::thread::scope(|s| {
        for _ in 0..threads.max(1) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(&(g, m)) = points.get(i) else { break };
                let r = simulate(args, g, m)
                    .map(|f| summarise(g, m, &f, args.amplitude, args.step))
                    .with_context(|| format!("run compensation_gain={g}, load_mass={m}"));
                results.lock().unwrap()[i] = Some(r);
                bar.inc(1);
            });
        }
    });
    bar.finish_and_clear();
    results
        .into_inner()
        .unwrap()
        .into_iter()
        .map(|r| r.expect("every point is run"))
        .collect()
}

pub fn sweep(args: &SweepArgs) -> Result<()> {
    if !(args.step > 0.0 && args.step.is_finite() && args.stop > 0.0 && args.stop.is_finite()) {
        bail!("--step and --stop must be positive numbers of seconds");
    }
    if args.amplitude == 0.0 || !args.amplitude.is_finite() {
        bail!("--amplitude must be a non-zero number of newtons");
    }
    if args.gains.is_empty() || args.masses.is_empty() {
        bail!("--gains and --masses need at least one value each");
    }
    let threads = args.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let started = Instant::now();
    let rows = run_grid(args, threads)?;
    let wall = started.elapsed().as_secs_f64();
    let mut out: Box<dyn Write> = match &args.out {
        Some(path) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(path)
                .with_context(|| format!("cannot create {}", path.display()))?,
        )),
        None => Box::new(std::io::BufWriter::new(std::io::stdout().lock())),
    };
    writeln!(out, "{HEADER}")?;
    for r in &rows {
        writeln!(out, "{}", r.csv())?;
    }
    out.flush()?;
    eprintln!(
        "sweep: {} runs of {} s ({} steps of {} s) on {threads} thread(s) in {wall:.3} s ({:.1} runs/s, {} stable, {} settled)",
        rows.len(),
        args.stop,
        ((args.stop / args.step) - 1e-9).ceil(),
        args.step,
        rows.len() as f64 / wall,
        rows.iter().filter(|r| r.stable).count(),
        rows.iter().filter(|r| r.settled).count()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_of_a_known_response() {
        // 0, 50, 110, 101, 100, 100: peak 10 % over, settles (2 %) after sample 2.
        let f = [0.0, 50.0, 110.0, 101.0, 100.0, 100.0];
        let s = summarise(1.0, 50.0, &f, 100.0, 0.01);
        assert!((s.overshoot - 0.1).abs() < 1e-12);
        assert!((s.settling_time - 0.03).abs() < 1e-12);
        assert!(s.stable && s.settled);
        let s = summarise(1.0, 50.0, &[0.0, 1e3, f64::NAN], 100.0, 0.01);
        assert!(!s.stable && !s.settled);
        // A growing oscillation is unstable even while it stays bounded.
        let s = summarise(1.0, 50.0, &[0.0, 110.0, 95.0, 115.0, 80.0], 100.0, 0.01);
        assert!(!s.stable);
        // A slow but converging response is stable, not settled.
        let s = summarise(1.0, 50.0, &[0.0, 60.0, 80.0, 90.0, 95.0], 100.0, 0.01);
        assert!(s.stable && !s.settled);
    }

    #[test]
    fn threads_do_not_change_the_result() {
        let args = SweepArgs {
            gains: vec![0.0, 1.0],
            masses: vec![50.0],
            match_mass: false,
            amplitude: 100.0,
            stop: 0.02,
            step: 1e-4,
            threads: None,
            out: None,
        };
        let one = run_grid(&args, 1).unwrap();
        let two = run_grid(&args, 2).unwrap();
        assert_eq!(one, two);
        assert_eq!(one.len(), 2);
    }
}
