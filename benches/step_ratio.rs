//! Cost ratios of doStep through the C ABI (fmi2SetReal, fmi2DoStep(0.1 ms)
//! and fmi2GetReal of every real output) on a machine other jobs load:
//! HydraulicPowerUnit against HydraulicActuator, and every case with its
//! effects on against the same FMU's defaults (benches/common/mod.rs).
//!
//! The cases run in turn, in rounds of one block of steps each, all
//! instances in this thread; a block is timed in the thread's own CPU time
//! (CLOCK_THREAD_CPUTIME_ID), to which other processes' run time does not
//! add (their contention for the shared cores and caches still does),
//! and the ratios are taken within a round, so that the machine's speed
//! drifting between rounds cancels. Prints per case the median and range
//! of ns per step, and the ratios' median and range over the rounds.
//!
//! `cargo bench --bench step_ratio [-- ROUNDS]` (default 30 rounds).

mod common;

use actuator_fmus::fmi2::FmuModel;
use actuator_fmus::models::{HydraulicActuator, HydraulicPowerUnit};
use common::{CAbi, Case, HYDRAULIC_ACTUATOR_CASES, POWER_UNIT_CASES};

/// A case's instance behind one interface, whichever FMU it is.
trait Stepper {
    fn step(&mut self);
}

impl<M: FmuModel> Stepper for CAbi<M> {
    fn step(&mut self) {
        CAbi::step(self)
    }
}

/// Steps per block: 2.8 s, whole periods of every case's input (0.4 s
/// square waves, the 1.4 s power-unit cycle).
const BLOCK: usize = 28_000;

fn thread_cpu_seconds() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid timespec to fill; this clock exists on Linux.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID)");
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

fn median_and_range(mut x: Vec<f64>) -> (f64, f64, f64) {
    x.sort_by(f64::total_cmp);
    let n = x.len();
    let median = if n % 2 == 1 {
        x[n / 2]
    } else {
        0.5 * (x[n / 2 - 1] + x[n / 2])
    };
    (median, x[0], x[n - 1])
}

fn main() {
    // `cargo bench` passes "--bench"; a number is the round count.
    let rounds = std::env::args()
        .skip(1)
        .find_map(|a| a.parse::<usize>().ok())
        .unwrap_or(30);
    let cases: Vec<(Case, Box<dyn Stepper>)> = HYDRAULIC_ACTUATOR_CASES
        .iter()
        .map(|c| {
            (
                *c,
                Box::new(CAbi::<HydraulicActuator>::new(c)) as Box<dyn Stepper>,
            )
        })
        .chain(POWER_UNIT_CASES.iter().map(|c| {
            (
                *c,
                Box::new(CAbi::<HydraulicPowerUnit>::new(c)) as Box<dyn Stepper>,
            )
        }))
        .collect();
    let mut cases = cases;
    // One block each to warm up (caches, branch predictors, first steps).
    for (_, s) in cases.iter_mut() {
        for _ in 0..BLOCK {
            s.step();
        }
    }
    let mut per_step = vec![Vec::with_capacity(rounds); cases.len()];
    for round in 0..rounds {
        for (i, (_, s)) in cases.iter_mut().enumerate() {
            let start = thread_cpu_seconds();
            for _ in 0..BLOCK {
                s.step();
            }
            per_step[i].push((thread_cpu_seconds() - start) / BLOCK as f64 * 1e9);
        }
        eprint!("\rround {}/{rounds}", round + 1);
    }
    eprintln!();
    let n_ha = HYDRAULIC_ACTUATOR_CASES.len();
    println!(
        "thread CPU time per set/doStep(0.1 ms)/get via C ABI, {rounds} rounds of {BLOCK} steps"
    );
    println!("median [min, max] ns per step; ratios within each round: median [min, max]");
    for (i, (case, _)) in cases.iter().enumerate() {
        let (m, lo, hi) = median_and_range(per_step[i].clone());
        let ratio = |to: usize| {
            median_and_range(
                per_step[i]
                    .iter()
                    .zip(&per_step[to])
                    .map(|(a, b)| a / b)
                    .collect(),
            )
        };
        let own_defaults = if i < n_ha { 0 } else { n_ha };
        let (r, r_lo, r_hi) = ratio(own_defaults);
        let (a, a_lo, a_hi) = ratio(0);
        println!(
            "{:<80} {m:7.1} [{lo:.1}, {hi:.1}] ns  x{r:.3} [{r_lo:.3}, {r_hi:.3}] of its defaults  \
             x{a:.3} [{a_lo:.3}, {a_hi:.3}] of HydraulicActuator's",
            case.name
        );
    }
}
