//! `actuator-fmus sweep ... --serve`: one process that loads the system
//! once and runs the chunks of designs it is sent, one after another, on
//! the same FMU instances. A Dask task (scripts/perf/dask_sweep.py) that
//! started a runner process per chunk paid the loading (unzip, dlopen,
//! instantiate) and the chunk's initialisations every time; a worker's
//! serving process pays them once per worker thread.
//!
//! Protocol, line by line: the process first writes `designs=N block=B`
//! (the number of designs and of designs per level of the grid's
//! outermost variable), the CSV header and an empty line; then, for each
//! `START:END` read on standard input, the CSV rows of those designs and an
//! empty line (a CSV row is never empty: it starts with the design index).
//! It stops at the end of standard input, with the sweep's timing line on
//! standard error.

use std::io::{BufRead, Write};
use std::time::{Duration, Instant};

use anyhow::Result;

use super::{designs, header, job, report, row_text, Inputs, Plan, Reuse, SharedStates, SweepArgs};
use super::{Designs, System, Worker};

pub(super) fn serve(
    args: &SweepArgs,
    sys: System,
    inputs: Option<Inputs>,
    plan: Plan,
    designs: Designs,
    started: Instant,
    loading: Duration,
) -> Result<()> {
    let n = designs.rows.len();
    let block = designs.block;
    let (mut job, _) = job(args, &sys, plan, designs, 0..n, &inputs)?;
    // Which chunks come here is not known in advance: an FMU's states are
    // saved as this process meets their keys, not initialised up front.
    for r in &mut job.reuse {
        if *r == Reuse::Shared {
            *r = Reuse::PerThread;
        }
    }
    let shared = SharedStates::new(Vec::new(), sys.slaves.len());
    let mut worker = Worker::new(sys, inputs, &job, &shared, loading)?;
    let mut out = std::io::stdout().lock();
    out.write_all(format!("designs={n} block={block}\n").as_bytes())?;
    answer(&mut out, &[header(&job)])?;
    let (mut done, mut failed) = (0, 0);
    for line in std::io::stdin().lock().lines() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let rows: Vec<Vec<String>> = designs::parse_range(&line, n)?
            .map(|d| {
                let result = worker.run(&job.designs.rows[d]);
                failed += result.is_err() as usize;
                row_text(&job, d, &result)
            })
            .collect();
        done += rows.len();
        answer(&mut out, &rows)?;
    }
    report(
        args,
        &job,
        "serve",
        done,
        "",
        1,
        started,
        failed,
        &worker.timing,
    );
    Ok(())
}

/// One answer: CSV rows and an empty line, flushed.
fn answer(out: &mut impl Write, rows: &[Vec<String>]) -> Result<()> {
    let mut csv = csv::Writer::from_writer(Vec::new());
    for row in rows {
        csv.write_record(row)?;
    }
    out.write_all(&csv.into_inner()?)?;
    out.write_all(b"\n")?;
    out.flush()?;
    Ok(())
}
