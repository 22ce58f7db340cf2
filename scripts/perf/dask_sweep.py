"""`actuator-fmus sweep` on a Dask cluster: the same CSV, byte for byte.

The client asks a worker for the design list (`sweep ... --list`), splits
it into contiguous chunks of designs (guided: each about half the remaining
designs shared among the workers, so that the last ones are small and the
workers finish together; in whole levels of a grid's outermost variable
while chunks are larger than that, so a chunk repeats few initialisations),
and each Dask task runs our runner on one chunk in its worker (`actuator-fmus sweep ... --range START:END
--threads 1`: the worker's process loads the system once and runs the
chunk's designs on the same FMU instances). The client keeps the header of
the first chunk and concatenates the rows in design order, which is the
thread sweep's output exactly (designs are independent and every number is
printed in the shortest text that reads back to the same double).

Options for this script come first, then the sweep's own arguments as
`actuator-fmus sweep` takes them (the system file first):

    .venv/bin/python scripts/perf/dask_sweep.py [--workers 2] [--out F.csv] \\
        dist/HydraulicForceLoop.ssp --vary ctrl.compensation_gain=0:1:40 \\
        --vary plant.load_mass=25:100:25 --metric 'settling_time(plant.force,reference.signal)'

A LocalCluster of --workers single-threaded worker processes is started
unless --scheduler gives the address of a running scheduler, whose workers
must see the runner (--runner, default target/release/actuator-fmus) and
the system file at the paths given (README: "Sweeps on a Dask cluster").
"""

from __future__ import annotations

import argparse
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
RUNNER = os.environ.get("ACTUATOR_FMUS", str(ROOT / "target" / "release" / "actuator-fmus"))


def _run(cmd: list[str]) -> subprocess.CompletedProcess:
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        lines = r.stderr.strip().splitlines() or [f"exit status {r.returncode}"]
        raise RuntimeError(f"{' '.join(cmd[:3])} ...: {lines[-1]}")
    return r


def count_designs(runner: str, sweep_args: list[str]) -> tuple[int, int]:
    """(designs, designs per level of the outermost grid variable) of the
    sweep arguments (in a worker)."""
    r = _run([runner, "sweep", *sweep_args, "--list"])
    m = re.search(r"in blocks of (\d+)", r.stderr)
    return len(r.stdout.splitlines()) - 1, int(m.group(1)) if m else 1


def run_chunk(runner: str, sweep_args: list[str], start: int, end: int, threads: int = 1) -> str:
    """One task: designs start..end by our runner, in the worker; its CSV."""
    return _run([runner, "sweep", *sweep_args, "--range", f"{start}:{end}", "--threads", str(threads)]).stdout


def chunks(n: int, size: int) -> list[tuple[int, int]]:
    """Chunks of `size` designs."""
    return [(a, min(a + size, n)) for a in range(0, n, size)]


def guided_chunks(n: int, workers: int, block: int = 1) -> list[tuple[int, int]]:
    """Chunks of about half the remaining designs shared among the workers,
    at least n / (16 workers), rounded up to whole blocks while larger."""
    smallest = max(1, math.ceil(n / (16 * workers)))
    out, a = [], 0
    while a < n:
        size = max(smallest, math.ceil((n - a) / (2 * workers)))
        if size > block:
            size = math.ceil(size / block) * block
        out.append((a, min(n, a + size)))
        a = out[-1][1]
    return out


def sweep(client, sweep_args: list[str], runner: str = RUNNER, chunk: int | None = None,
          threads: int = 1) -> str:
    """The sweep's CSV text, computed on the cluster of `client`."""
    if __name__ != "__main__":
        # Imported (tests, the benchmark): send the task functions by value,
        # so that workers elsewhere need not import this file.
        import cloudpickle

        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    n, block = client.submit(count_designs, runner, sweep_args, pure=False).result()
    if n == 0:
        raise RuntimeError("the sweep has no designs")
    if chunk is None:
        workers = max(1, len(client.scheduler_info()["workers"]))
        parts = guided_chunks(n, workers, block)
    else:
        parts = chunks(n, max(1, chunk))
    futures = [client.submit(run_chunk, runner, sweep_args, a, b, threads, pure=False) for a, b in parts]
    parts = client.gather(futures)
    header, _, _ = parts[0].partition("\n")
    return header + "\n" + "".join(p.partition("\n")[2] for p in parts)


def absolute_system(sweep_args: list[str]) -> list[str]:
    """The system file (the first argument) as an absolute path when it
    exists here, so that workers with another working directory find it."""
    if sweep_args and not sweep_args[0].startswith("-") and Path(sweep_args[0]).exists():
        return [str(Path(sweep_args[0]).resolve()), *sweep_args[1:]]
    return sweep_args


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                                usage="%(prog)s [options] SYSTEM.ssp|FMU.fmu SWEEP-ARGUMENTS...")
    p.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (one thread each)")
    p.add_argument("--chunk", type=int, help="designs per task (default: guided, see above)")
    p.add_argument("--task-threads", type=int, default=1, help="runner threads per task (--threads)")
    p.add_argument("--runner", default=RUNNER, help="the actuator-fmus binary as the workers see it")
    p.add_argument("--out", help="CSV file (default: standard output)")
    p.add_argument("sweep", nargs=argparse.REMAINDER, help="arguments of actuator-fmus sweep")
    a = p.parse_args(argv)
    if not a.sweep:
        p.error("give the sweep's arguments: SYSTEM.ssp --vary ... --metric ...")
    if any(x in a.sweep for x in ("--range", "--threads", "--out", "--list")):
        p.error("--range, --threads, --out and --list of the sweep are this script's to set")
    from dask.distributed import Client, LocalCluster

    args = absolute_system(a.sweep)
    cluster = None
    if a.scheduler:
        client = Client(a.scheduler)
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        t0 = time.perf_counter()
        text = sweep(client, args, a.runner, a.chunk, a.task_threads)
        wall = time.perf_counter() - t0
        workers = len(client.scheduler_info()["workers"])
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    if a.out:
        Path(a.out).write_text(text)
    else:
        sys.stdout.write(text)
    n = text.count("\n") - 1
    print(f"dask sweep: {n} designs on {workers} worker(s) in {wall:.2f} s = {n / wall:.1f} designs/s",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
