//! `actuator-fmus sweep SYSTEM.ssp|FMU.fmu`: one simulation per design
//! (see [`super::designs`]), metrics of the recorded signals (see
//! [`super::metrics`]), one CSV row per design in design order:
//! `design,<varied variables>,<metrics>,error`. A design that fails (an
//! FMU refusing a value, a failed step) gets its error text in the last
//! column and empty metrics, and the sweep goes on.
//!
//! Threads: each loads the system once (unzip, dlopen, instantiate) and
//! then runs designs one after another on the same instances: fmi2Reset
//! between designs (a new instance only if the reset fails), and, for an
//! FMU that can save its state, the state right after initialisation is
//! kept per distinct set of values given to that FMU, so a design that
//! gives it the same values again restores that state instead of
//! initialising again. For an FMU that can also serialise its state, each
//! set of values that recurs is initialised once in the whole sweep,
//! before the designs, by whichever thread is free, and the other threads
//! load its serialised bytes: the controllers' auto-tune runs once per
//! distinct controller, not once per design nor once per thread.
//! `--fresh` instantiates every FMU anew for every design instead; both
//! give the same CSV, byte for byte.
//! Designs are independent, so the CSV does not depend on the number of
//! threads, nor on `--range` splitting the design list into parts.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};
use fmi::fmi2::instance::FmuState;

use super::designs::{self, Designs};
use super::inputs::Inputs;
use super::master::{self, FirstInputs, Plan, Probe};
use super::metrics::{self, MetricSpec};
use super::output::Output as OutputFile;
use super::system::{self, System};
use super::values::Value;
use super::{fmu_log, interrupt, SimArgs};

mod serve;

#[derive(clap::Args, Debug, Clone)]
pub struct SweepArgs {
    /// A system (SYSTEM.ssp) or a single FMU (FMU.fmu).
    pub file: PathBuf,
    /// A varied variable: component.variable=v1,v2,... or =START:STOP:COUNT
    /// (grid; repeat for more variables, the first outermost), or =LO:HI
    /// with --samples. Several variables before '=' take the same value.
    #[arg(long = "vary", value_name = "COMPONENT.VARIABLE[,...]=VALUES")]
    pub vary: Vec<String>,
    /// A Latin hypercube of N designs over the --vary ranges (instead of the grid).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub samples: Option<usize>,
    /// Seed of the Latin hypercube.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    pub seed: u64,
    /// A metric column: [NAME=]KIND(SIGNAL[,REFERENCE]) with KIND final,
    /// peak, max, min, overshoot, rise_time, settling_time, settled or
    /// rms_error (repeat for more).
    #[arg(long = "metric", value_name = "[NAME=]KIND(SIGNAL[,REF])")]
    pub metrics: Vec<String>,
    #[command(flatten)]
    pub sim: SimArgs,
    /// Worker threads (default: available parallelism).
    #[arg(long, allow_hyphen_values = true)]
    pub threads: Option<usize>,
    /// Run only designs START..END (0-based, END excluded) of the design
    /// list, for splitting a sweep over processes or machines.
    #[arg(long, value_name = "START:END")]
    pub range: Option<String>,
    /// Print the design list (design index and varied values) and stop.
    #[arg(long)]
    pub list: bool,
    /// New FMU instances for every design (no fmi2Reset, no saved
    /// initial states): slower, the same results.
    #[arg(long)]
    pub fresh: bool,
    /// CSV output (standard output when not given).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Load the system once, then answer each START:END line read on
    /// standard input with those designs' CSV rows and an empty line, on
    /// one thread, until standard input ends; first print
    /// `designs=N block=B` and the header, each on a line, and an empty
    /// line (scripts/perf/dask_sweep.py keeps one such process per Dask
    /// worker thread).
    #[arg(long, conflicts_with_all = ["range", "list", "out", "threads", "fresh"])]
    pub serve: bool,
}

/// Everything a worker needs besides its own loaded system.
struct Job {
    plan: Plan,
    designs: Designs,
    range: std::ops::Range<usize>,
    metrics: Vec<MetricSpec>,
    /// Recorded signal headers, in probe order.
    signals: Vec<String>,
    /// Per metric: (signal index, reference index).
    metric_signals: Vec<(usize, Option<usize>)>,
    /// (slave, value reference, value) of the inputs at the start time.
    at_start: Vec<(usize, u32, Value)>,
    /// Per slave: how its initialised states are reused.
    reuse: Vec<Reuse>,
    fresh: bool,
}

/// What a design gives one slave before initialisation: (value reference,
/// bits of the value) of its varied variables and of its inputs at the
/// start. Equal keys give equal initialised states.
type Key = Vec<(u32, u64)>;

/// How a slave's initialised states are reused across designs.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Reuse {
    /// Initialised for every design: no key repeats, the FMU cannot save
    /// its state, or `--fresh`.
    Never,
    /// Each thread saves and restores its own instance's states (the FMU
    /// cannot serialise them).
    PerThread,
    /// Initialised once per repeated key before the designs, on any
    /// thread, and passed to the other threads as serialised bytes.
    Shared,
}

/// Initialised states of `Reuse::Shared` slaves, for every thread. An FMU
/// state belongs to the instance that saved it; its serialised bytes
/// (fmi2SerializeFMUstate) load into any instance of the same FMU.
struct SharedStates {
    /// (slave, design, key): the first design of each repeated key, in
    /// design order, initialised before the designs run so that the
    /// expensive initialisations are spread over the threads and done once.
    todo: Vec<(usize, usize, Key)>,
    next: AtomicUsize,
    /// Per slave: the slot of each key in `todo`.
    slots: Mutex<Vec<HashMap<Key, Slot>>>,
    /// Notified when a slot is no longer `Pending`.
    resolved: Condvar,
}

enum Slot {
    /// Being initialised by the thread that claimed it (a thread starts
    /// on designs only once every task is claimed).
    Pending,
    Ready(Arc<[u8]>),
    /// The initialisation failed; each design with this key reports it.
    Failed,
}

impl SharedStates {
    fn new(todo: Vec<(usize, usize, Key)>, slaves: usize) -> Self {
        let mut slots: Vec<HashMap<Key, Slot>> = (0..slaves).map(|_| HashMap::new()).collect();
        for (i, _, k) in &todo {
            slots[*i].insert(k.clone(), Slot::Pending);
        }
        SharedStates {
            todo,
            next: AtomicUsize::new(0),
            slots: Mutex::new(slots),
            resolved: Condvar::new(),
        }
    }

    /// The next initialisation to do, if any is left.
    fn claim(&self) -> Option<Task<'_>> {
        let index = self.next.fetch_add(1, Ordering::Relaxed);
        if index >= self.todo.len() {
            return None;
        }
        Some(Task {
            shared: self,
            index,
            bytes: None,
        })
    }

    /// The serialised state of `key`, once the thread initialising it is
    /// done (waiting for it costs less than initialising it again); `None`
    /// if that failed or the key is not shared.
    fn get(&self, slave: usize, key: &Key) -> Option<Arc<[u8]>> {
        let mut slots = self.slots.lock().unwrap_or_else(|e| e.into_inner());
        loop {
            match slots[slave].get(key)? {
                Slot::Pending => {}
                Slot::Ready(bytes) => return Some(bytes.clone()),
                Slot::Failed => return None,
            }
            slots = self.resolved.wait(slots).unwrap_or_else(|e| e.into_inner());
        }
    }
}

/// A claimed task of `SharedStates::todo`. Dropping it fills its slot:
/// with `bytes`, or failed without them (also if its thread gives up or
/// panics, so that no other thread waits for it forever).
struct Task<'a> {
    shared: &'a SharedStates,
    index: usize,
    bytes: Option<Vec<u8>>,
}

impl<'a> Task<'a> {
    /// (slave, design, key).
    fn spec(&self) -> &'a (usize, usize, Key) {
        &self.shared.todo[self.index]
    }
}

impl Drop for Task<'_> {
    fn drop(&mut self) {
        let (i, _, k) = self.spec();
        let slot = match self.bytes.take() {
            Some(bytes) => Slot::Ready(bytes.into()),
            None => Slot::Failed,
        };
        let mut slots = self.shared.slots.lock().unwrap_or_else(|e| e.into_inner());
        slots[*i].insert(k.clone(), slot);
        drop(slots);
        self.shared.resolved.notify_all();
    }
}

/// Where the time of the designs went, summed over a worker's designs.
#[derive(Default, Clone, Copy)]
struct Timing {
    loading: Duration,
    resetting: Duration,
    initialisation: Duration,
    steps: Duration,
    metrics: Duration,
    designs: usize,
    /// FMU initialisations done, and replaced by a saved state.
    initialised: usize,
    restored: usize,
    /// Saved states loaded from another thread's serialised bytes.
    loaded: usize,
}

impl Timing {
    fn add(&mut self, o: &Timing) {
        self.loading += o.loading;
        self.resetting += o.resetting;
        self.initialisation += o.initialisation;
        self.steps += o.steps;
        self.metrics += o.metrics;
        self.designs += o.designs;
        self.initialised += o.initialised;
        self.restored += o.restored;
        self.loaded += o.loaded;
    }
}

/// A loaded system with its parameter overrides and inputs, as every worker
/// prepares it, and the lines [`System::configure`] has for the user.
fn prepare(args: &SweepArgs) -> Result<(System, Option<Inputs>, Vec<String>)> {
    let (sys, notes) = {
        let mut sys = system::load(&args.file)?;
        let step = super::plan(&sys, &args.sim)?.step;
        let notes = sys.configure(&args.sim.set, args.sim.model_error, step)?;
        (sys, notes)
    };
    let inputs = match &args.sim.input {
        Some(path) => Some(Inputs::read(path, &sys, args.sim.interpolation)?),
        None => None,
    };
    Ok((sys, inputs, notes))
}

/// The key of what a design gives slave `i` before initialisation.
fn key(designs: &Designs, row: &[Value], slave: usize, inputs: &[(usize, u32, Value)]) -> Key {
    let bits = |v: &Value| match *v {
        Value::Real(x) => x.to_bits(),
        Value::Integer(x) => x as u64,
        Value::Boolean(b) => b as u64,
    };
    designs
        .columns
        .iter()
        .zip(row)
        .filter(|(c, _)| c.slave == slave)
        .map(|(c, v)| (c.var.vr, bits(v)))
        .chain(
            inputs
                .iter()
                .filter(|(i, _, _)| *i == slave)
                .map(|(_, vr, v)| (*vr, bits(v))),
        )
        .collect()
}

/// How each slave's initialised states are reused, and the initialisations
/// of `SharedStates::todo`: the first design of each key a `Reuse::Shared`
/// slave gets more than once in `range` (at most `CACHE_LIMIT` keys per
/// slave), in design order.
fn plan_reuse(
    sys: &System,
    designs: &Designs,
    range: std::ops::Range<usize>,
    at_start: &[(usize, u32, Value)],
    fresh: bool,
) -> (Vec<Reuse>, Vec<(usize, usize, Key)>) {
    let mut reuse = Vec::new();
    let mut todo = Vec::new();
    for (i, slave) in sys.slaves.iter().enumerate() {
        // Per key: its first design and how many designs give it.
        let mut uses: HashMap<Key, (usize, usize)> = HashMap::new();
        for d in range.clone() {
            let k = key(designs, &designs.rows[d], i, at_start);
            uses.entry(k).or_insert((d, 0)).1 += 1;
        }
        let mut repeated: Vec<(usize, Key)> = uses
            .into_iter()
            .filter(|(_, (_, n))| *n > 1)
            .map(|(k, (d, _))| (d, k))
            .collect();
        let info = slave.info();
        let r = if fresh || !info.can_get_and_set_state || repeated.is_empty() {
            Reuse::Never
        } else if info.can_serialize_state {
            Reuse::Shared
        } else {
            Reuse::PerThread
        };
        if r == Reuse::Shared {
            repeated.sort_unstable();
            repeated.truncate(CACHE_LIMIT);
            todo.extend(repeated.into_iter().map(|(d, k)| (i, d, k)));
        }
        reuse.push(r);
    }
    // The states the first designs need come first.
    todo.sort_unstable_by_key(|&(i, d, _)| (d, i));
    (reuse, todo)
}

struct Worker<'a> {
    sys: System,
    inputs: Option<Inputs>,
    probes: Vec<Probe>,
    job: &'a Job,
    shared: &'a SharedStates,
    /// Per slave: initialised states of this thread's instance by key.
    states: Vec<HashMap<Key, FmuState>>,
    /// Per slave: used since it was instantiated (reset before the next use).
    used: Vec<bool>,
    timing: Timing,
}

/// Saved initial states kept per FMU instance, at most.
const CACHE_LIMIT: usize = 4096;

impl<'a> Worker<'a> {
    fn new(
        sys: System,
        inputs: Option<Inputs>,
        job: &'a Job,
        shared: &'a SharedStates,
        loading: Duration,
    ) -> Result<Self> {
        let probes = job
            .signals
            .iter()
            .map(|s| super::probe(&sys, s).with_context(|| format!("--metric signal {s}")))
            .collect::<Result<Vec<_>>>()?;
        let n = sys.slaves.len();
        Ok(Worker {
            sys,
            inputs,
            probes,
            job,
            shared,
            states: (0..n).map(|_| HashMap::new()).collect(),
            used: vec![false; n],
            timing: Timing {
                loading,
                ..Timing::default()
            },
        })
    }

    /// Slave `i` as freshly instantiated, before it is initialised or
    /// restored: fmi2Reset if it has been used (a new instance with
    /// `--fresh` or if the reset fails).
    fn renew(&mut self, i: usize) -> Result<()> {
        if !std::mem::replace(&mut self.used[i], true) {
            return Ok(());
        }
        let s = &mut self.sys.slaves[i];
        if self.job.fresh || s.reset().is_err() {
            // The saved states belonged to the old instance.
            self.states[i].clear();
            s.reinstantiate()?;
        }
        Ok(())
    }

    /// Initialise slave `i` for the design `row`: the system's parameter
    /// values, the design's and the inputs at the start time.
    fn initialise_slave(&mut self, i: usize, row: &[Value]) -> Result<()> {
        self.set_up_slave(i, row)?;
        self.sys.slaves[i].exit_initialization(self.job.plan.start)?;
        self.timing.initialised += 1;
        Ok(())
    }

    /// Slave `i` in Initialization Mode with the values of `initialise_slave`.
    fn set_up_slave(&mut self, i: usize, row: &[Value]) -> Result<()> {
        let plan = &self.job.plan;
        let s = &mut self.sys.slaves[i];
        s.setup(plan.start, plan.stop)?;
        for (j, var, value) in &self.sys.parameters {
            if *j == i {
                s.set(var, *value, plan.start)?;
            }
        }
        for (c, value) in self.job.designs.columns.iter().zip(row) {
            if c.slave == i {
                s.set(&c.var, *value, plan.start)?;
            }
        }
        for (j, vr, value) in &self.job.at_start {
            if *j == i {
                let var = s
                    .info()
                    .vars
                    .iter()
                    .find(|v| v.vr == *vr && v.causality == "input")
                    .cloned();
                if let Some(var) = var {
                    s.set(&var, *value, plan.start)?;
                }
            }
        }
        Ok(())
    }

    /// Restore slave `i`'s saved state for key `k`, if there is one: this
    /// instance's own, or another thread's loaded from its bytes (once).
    fn restore(&mut self, i: usize, k: &Key) -> Result<bool> {
        let start = self.job.plan.start;
        let s = &mut self.sys.slaves[i];
        if !self.states[i].contains_key(k) {
            let Some(bytes) = self.shared.get(i, k) else {
                return Ok(false);
            };
            let state = s.deserialize_state(&bytes, start)?;
            self.states[i].insert(k.clone(), state);
            self.timing.loaded += 1;
        }
        s.restore_state(&self.states[i][k], start)?;
        self.timing.restored += 1;
        Ok(true)
    }

    /// Do a task of `SharedStates::todo`: initialise its slave as its
    /// design does, and share the state. A failure is left to the designs
    /// with these values: each reports it in its own error row.
    fn preinitialise(&mut self, mut task: Task) {
        fmu_log::clear_thread();
        let &(i, d, ref k) = task.spec();
        let t0 = Instant::now();
        let renewed = self.renew(i);
        let t1 = Instant::now();
        self.timing.resetting += t1 - t0;
        let row = &self.job.designs.rows[d];
        if renewed.and_then(|_| self.initialise_slave(i, row)).is_ok() {
            task.bytes = self.save(i, k.clone()).ok();
        }
        self.timing.initialisation += t1.elapsed();
    }

    /// Save slave `i`'s state for this thread; its bytes for the others.
    fn save(&mut self, i: usize, k: Key) -> Result<Vec<u8>> {
        let start = self.job.plan.start;
        let s = &mut self.sys.slaves[i];
        let state = s.save_state(start)?;
        let bytes = s.serialize_state(&state, start);
        self.states[i].insert(k, state);
        bytes
    }

    /// Every slave initialised for the design `row`, or restored from a
    /// saved state of the same key.
    fn initialise(&mut self, row: &[Value]) -> Result<()> {
        if self.job.plan.first_inputs == FirstInputs::Propagated {
            // Each FMU's start depends on the others' outputs: no reuse
            // (plan_reuse), all initialised together.
            let n = self.sys.slaves.len();
            for i in 0..n {
                self.set_up_slave(i, row)?;
            }
            master::propagate_initial_values(&mut self.sys, self.job.plan.start)?;
            for s in &mut self.sys.slaves {
                s.exit_initialization(self.job.plan.start)?;
            }
            self.timing.initialised += n;
            return Ok(());
        }
        for i in 0..self.sys.slaves.len() {
            let reuse = self.job.reuse[i];
            if reuse == Reuse::Never {
                self.initialise_slave(i, row)?;
                continue;
            }
            let k = key(&self.job.designs, row, i, &self.job.at_start);
            if self.restore(i, &k)? {
                continue;
            }
            self.initialise_slave(i, row)?;
            // A shared key that gets here failed to initialise: not kept.
            if reuse == Reuse::PerThread && self.states[i].len() < CACHE_LIMIT {
                let state = self.sys.slaves[i].save_state(self.job.plan.start)?;
                self.states[i].insert(k, state);
            }
        }
        Ok(())
    }

    /// One design: its metrics, or the error that stopped it.
    fn run(&mut self, row: &[Value]) -> Result<Vec<f64>> {
        fmu_log::clear_thread();
        let t0 = Instant::now();
        for i in 0..self.sys.slaves.len() {
            self.renew(i)?;
        }
        let t1 = Instant::now();
        self.timing.resetting += t1 - t0;
        let result = self.initialise(row);
        let t2 = Instant::now();
        self.timing.initialisation += t2 - t1;
        result?;
        let n = self.job.plan.steps() + 1;
        let mut time = Vec::with_capacity(n);
        let mut signals: Vec<Vec<f64>> = vec![Vec::with_capacity(n); self.probes.len()];
        let result = master::run_steps(
            &mut self.sys,
            &self.job.plan,
            &self.probes,
            self.inputs.as_ref(),
            &mut |t, values| {
                time.push(t);
                for (s, v) in signals.iter_mut().zip(values) {
                    s.push(match *v {
                        Value::Real(x) => x,
                        Value::Integer(x) => x as f64,
                        Value::Boolean(b) => b as i32 as f64,
                    });
                }
                Ok(())
            },
        );
        let t3 = Instant::now();
        self.timing.steps += t3 - t2;
        result?;
        let values = self
            .job
            .metrics
            .iter()
            .zip(&self.job.metric_signals)
            .map(|(m, (y, r))| {
                metrics::compute(
                    m.kind,
                    &time,
                    &signals[*y],
                    r.map(|r| signals[r].as_slice()),
                )
            })
            .collect();
        self.timing.metrics += t3.elapsed();
        self.timing.designs += 1;
        Ok(values)
    }
}

/// Rows written in design order as they complete.
struct Output {
    csv: csv::Writer<OutputFile>,
    pending: BTreeMap<usize, Vec<String>>,
    next: usize,
    failed: usize,
}

impl Output {
    fn put(&mut self, index: usize, row: Vec<String>) -> Result<()> {
        self.pending.insert(index, row);
        while let Some(row) = self.pending.remove(&self.next) {
            self.csv.write_record(&row)?;
            self.next += 1;
        }
        Ok(())
    }
}

/// `design` and the varied variables: the list's header, the first
/// columns of the sweep's.
fn design_header(designs: &Designs) -> Vec<String> {
    let mut header = vec!["design".to_string()];
    header.extend(designs.columns.iter().map(|c| c.path.clone()));
    header
}

/// Design `index` and its varied values, as `design_header` names them.
fn design_cells(designs: &Designs, index: usize) -> Vec<String> {
    let mut row = vec![index.to_string()];
    row.extend(
        designs
            .columns
            .iter()
            .zip(&designs.rows[index])
            .map(|(c, v)| designs::value_text(&c.var, v)),
    );
    row
}

fn row_text(job: &Job, index: usize, result: &Result<Vec<f64>>) -> Vec<String> {
    let mut row = design_cells(&job.designs, index);
    match result {
        Ok(values) => {
            row.extend(values.iter().map(|v| fmi2_export::format_real(*v)));
            row.push(String::new());
        }
        Err(e) => {
            row.extend(job.metrics.iter().map(|_| String::new()));
            row.push(format!("{e:#}").replace(['\n', '\r'], " "));
        }
    }
    row
}

pub fn sweep(args: &SweepArgs) -> Result<()> {
    fmu_log::install();
    interrupt::install();
    let started = Instant::now();
    let (sys, inputs, mut notes) = prepare(args)?;
    let loading = started.elapsed();
    let plan = Plan {
        progress: false,
        ..super::plan(&sys, &args.sim)?
    };
    if let Some(inputs) = &inputs {
        inputs.check_covers(plan.start, plan.stop)?;
    }
    let designs = designs::build(&sys, &args.vary, args.samples, args.seed)?;
    // Once the designs are valid: a refused sweep is one line.
    notes.extend(designs.notes.iter().cloned());
    for note in notes {
        eprintln!("{note}");
    }
    if args.serve {
        return serve::serve(args, sys, inputs, plan, designs, started, loading);
    }
    let range = match &args.range {
        Some(text) => designs::parse_range(text, designs.rows.len())?,
        None => 0..designs.rows.len(),
    };
    if args.list {
        return list(args, &designs, range);
    }
    let (job, todo) = job(args, &sys, plan, designs, range, &inputs)?;
    // Every signal resolved before anything is written.
    for s in &job.signals {
        super::probe(&sys, s).with_context(|| format!("--metric signal {s}"))?;
    }
    let shared = SharedStates::new(todo, sys.slaves.len());
    let total = job.range.len();
    let threads = args
        .threads
        .unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        })
        .clamp(1, total.max(1));

    let mut csv = csv::Writer::from_writer(OutputFile::open(args.out.as_deref())?);
    csv.write_record(header(&job))?;
    let output = Mutex::new(Output {
        csv,
        pending: BTreeMap::new(),
        next: job.range.start,
        failed: 0,
    });
    // Guided self-scheduling: a thread takes the next contiguous block of
    // designs, half the remaining work divided among the threads (at least
    // one design), in whole levels of the grid's outermost factor while
    // that is larger: contiguous designs share more FMU values (more of a
    // thread's own saved states restored, for FMUs that cannot share
    // theirs), shrinking blocks keep the threads busy to the end.
    let next = Mutex::new(job.range.start);
    let level = job.designs.block;
    let claim = || -> Option<std::ops::Range<usize>> {
        let mut n = next.lock().unwrap_or_else(|e| e.into_inner());
        let remaining = job.range.end - *n;
        if remaining == 0 {
            return None;
        }
        let mut take = remaining.div_ceil(2 * threads).max(1);
        if take > level {
            take = take.next_multiple_of(level).min(remaining);
        }
        let block = *n..*n + take;
        *n += take;
        Some(block)
    };
    let abort = AtomicBool::new(false);
    // Drawn only when stderr is a terminal (indicatif hides it otherwise).
    let bar = master::progress_bar(
        total as u64,
        "designs",
        indicatif::ProgressDrawTarget::stderr(),
    );
    bar.set_message("sweep");
    let work = |mut worker: Worker| -> Result<Timing> {
        // The initialisations that designs share, first, on all threads.
        while let Some(task) = shared.claim() {
            if abort.load(Ordering::Relaxed) {
                return Ok(worker.timing);
            }
            worker.preinitialise(task);
        }
        while let Some(block) = claim() {
            for d in block {
                if abort.load(Ordering::Relaxed) {
                    return Ok(worker.timing);
                }
                let result = worker.run(&job.designs.rows[d]);
                let row = row_text(&job, d, &result);
                let mut out = output.lock().unwrap_or_else(|e| e.into_inner());
                if result.is_err() {
                    out.failed += 1;
                }
                if let Err(e) = out.put(d, row) {
                    abort.store(true, Ordering::Relaxed);
                    return Err(e);
                }
                drop(out);
                bar.inc(1);
            }
        }
        Ok(worker.timing)
    };
    let timings: Vec<Result<Timing>> = std::thread::scope(|s| {
        let handles: Vec<_> = (1..threads)
            .map(|_| {
                s.spawn(|| {
                    let t = Instant::now();
                    let prepared = prepare(args).and_then(|(sys, inputs, _)| {
                        Worker::new(sys, inputs, &job, &shared, t.elapsed())
                    });
                    match prepared {
                        Ok(worker) => work(worker),
                        Err(e) => {
                            abort.store(true, Ordering::Relaxed);
                            Err(e)
                        }
                    }
                })
            })
            .collect();
        // The main thread works too, on the system it has loaded.
        let mine = Worker::new(sys, inputs, &job, &shared, loading)
            .and_then(|w| work(w).inspect_err(|_| abort.store(true, Ordering::Relaxed)));
        let mut all = vec![mine];
        all.extend(handles.into_iter().map(|h| {
            h.join()
                .unwrap_or_else(|_| Err(anyhow::anyhow!("a sweep thread panicked")))
        }));
        all
    });
    bar.finish_and_clear();
    let mut timing = Timing::default();
    for t in timings {
        timing.add(&t?);
    }
    let out = output.into_inner().unwrap_or_else(|e| e.into_inner());
    let failed = out.failed;
    finish(out.csv)?;
    let part = if total == job.designs.rows.len() {
        String::new()
    } else {
        format!(", designs {}..{}", job.range.start, job.range.end)
    };
    report(
        args, &job, "sweep", total, &part, threads, started, failed, &timing,
    );
    Ok(())
}

/// The CSV flushed and its file put in place.
fn finish(csv: csv::Writer<OutputFile>) -> Result<()> {
    csv.into_inner()
        .map_err(|e| anyhow::Error::from(e.into_error()))?
        .finish()
}

/// The sweep's timing line on standard error (scripts/perf/sweep_benchmark.py
/// reads it).
#[allow(clippy::too_many_arguments)]
fn report(
    args: &SweepArgs,
    job: &Job,
    what: &str,
    total: usize,
    part: &str,
    threads: usize,
    started: Instant,
    failed: usize,
    timing: &Timing,
) {
    let wall = started.elapsed().as_secs_f64();
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let per = |d: Duration| ms(d) / total.max(1) as f64;
    eprintln!(
        "{what}: {total} designs ({}{part}) of {} on {threads} thread(s) in {wall:.3} s = {:.1} designs/s; {failed} failed; \
         per design: reset {:.3} ms, initialisation {:.3} ms ({} FMU initialisations, {} restored from saved states, \
         {} saved states passed between threads), \
         steps {:.3} ms, metrics {:.3} ms; loading {:.1} ms per thread",
        job.designs.description,
        args.file.display(),
        total as f64 / wall,
        per(timing.resetting),
        per(timing.initialisation),
        timing.initialised,
        timing.restored,
        timing.loaded,
        per(timing.steps),
        per(timing.metrics),
        ms(timing.loading) / threads as f64,
    );
}

/// The CSV header: design, the varied variables, the metrics, error.
fn header(job: &Job) -> Vec<String> {
    let mut header = design_header(&job.designs);
    header.extend(job.metrics.iter().map(|m| m.name.clone()));
    header.push("error".into());
    header
}

/// `--list`: the design list of `range` (design index and varied values).
fn list(args: &SweepArgs, designs: &Designs, range: std::ops::Range<usize>) -> Result<()> {
    let mut csv = csv::Writer::from_writer(OutputFile::open(args.out.as_deref())?);
    csv.write_record(design_header(designs))?;
    for d in range.clone() {
        csv.write_record(design_cells(designs, d))?;
    }
    finish(csv)?;
    // How the list splits into levels of the outermost variable.
    eprintln!(
        "list: {} designs ({}), in blocks of {} that share the outermost value",
        range.len(),
        designs.description,
        designs.block
    );
    Ok(())
}

/// The job of the designs `range`: the metrics and the signals they read,
/// how each slave's initialised states are reused, and the initialisations
/// that designs share (`SharedStates::todo`).
#[allow(clippy::type_complexity)]
fn job(
    args: &SweepArgs,
    sys: &System,
    plan: Plan,
    designs: Designs,
    range: std::ops::Range<usize>,
    inputs: &Option<Inputs>,
) -> Result<(Job, Vec<(usize, usize, Key)>)> {
    if args.metrics.is_empty() {
        bail!("no metrics: give at least one --metric, e.g. --metric 'overshoot(plant.force,reference.signal)'");
    }
    let metrics: Vec<MetricSpec> = args
        .metrics
        .iter()
        .map(|m| metrics::parse(m))
        .collect::<Result<_>>()?;
    let mut names = HashSet::new();
    for m in &metrics {
        if !names.insert(m.name.as_str())
            || designs.columns.iter().any(|c| c.path == m.name)
            || m.name == "design"
            || m.name == "error"
        {
            bail!(
                "--metric: column {:?} is used twice; name it: NAME=KIND(...)",
                m.name
            );
        }
    }
    let mut signals: Vec<String> = Vec::new();
    let mut index_of = |s: &str| {
        let s = s.trim().to_string();
        match signals.iter().position(|x| *x == s) {
            Some(i) => i,
            None => {
                signals.push(s);
                signals.len() - 1
            }
        }
    };
    let metric_signals: Vec<(usize, Option<usize>)> = metrics
        .iter()
        .map(|m| {
            (
                index_of(&m.signal),
                m.reference.as_deref().map(&mut index_of),
            )
        })
        .collect();
    let at_start = inputs
        .as_ref()
        .map(|i| i.at(plan.start))
        .unwrap_or_default();
    // A propagated start depends on every FMU's values: no state is reused.
    let no_reuse = args.fresh || plan.first_inputs == FirstInputs::Propagated;
    let (reuse, todo) = plan_reuse(sys, &designs, range.clone(), &at_start, no_reuse);
    let job = Job {
        plan,
        designs,
        range,
        metrics,
        signals,
        metric_signals,
        at_start,
        reuse,
        fresh: args.fresh,
    };
    Ok((job, todo))
}
