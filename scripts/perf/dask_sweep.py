"""`actuator-fmus sweep` on a Dask cluster: the same CSV, byte for byte.

Each Dask worker thread keeps one runner process for the sweep,
`actuator-fmus sweep ... --serve`: it loads the system once and runs every
chunk of designs it is sent on the same FMU instances, keeping the FMUs'
initialised states from chunk to chunk (a process per chunk paid the
loading, 10-30 ms, and the chunk's initialisations every time). The first
task starts one and reads the number of designs and the header from it;
the client splits the designs into contiguous chunks (guided: each about
half the remaining designs shared among the workers, so that the last
ones are small and the workers finish together; in whole levels of a
grid's outermost variable while chunks are larger than that, so a chunk
repeats few initialisations), and each task sends its chunk to its
thread's runner process and returns the rows. The client puts the header
first and the rows in design order, which is the thread sweep's output
exactly (designs are independent and every number is printed in the
shortest text that reads back to the same double).

Options for this script come first, then the sweep's own arguments as
`actuator-fmus sweep` takes them (the system file first):

    .venv/bin/python scripts/perf/dask_sweep.py [--workers 2] [--out F.csv] \\
        dist/HydraulicForceLoop.ssp --vary ctrl.compensation_gain=0:1:40 \\
        --vary plant.load_mass=25:100:25 --metric 'settling_time(plant.force,reference.signal)'

A LocalCluster of --workers single-threaded worker processes is started,
with the Dask settings of QUIET (an idle cluster's own CPU would
otherwise take about a tenth of a core from the sweep), unless --scheduler
gives the address of a running scheduler, whose workers must see the
runner (--runner, default target/release/actuator-fmus) and the system
file at the paths given (docs/command-line.md: "Sweeps on a Dask cluster").
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
RUNNER = os.environ.get("ACTUATOR_FMUS", str(ROOT / "target" / "release" / "actuator-fmus"))

# Dask settings for the cluster this script starts: the workers' statistical
# profiler (a stack sample every 10 ms), the event-loop health tick (every
# 20 ms) and the memory and system monitors wake every process tens of times
# a second; an idle 2-worker LocalCluster takes 10-13 % of a core with the
# defaults and about 2 % with these (scripts/perf/sweep_benchmark.py prints
# both). None of them changes what a task computes.
QUIET = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.nanny.memory.monitor-interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
}


@contextlib.contextmanager
def local_cluster(workers: int = 2, settings: dict = QUIET):
    """A client of a new LocalCluster of `workers` single-threaded worker
    processes with these Dask settings, its workers up."""
    import dask
    from dask.distributed import Client, LocalCluster

    with dask.config.set(settings), \
            LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        client.wait_for_workers(workers)
        yield client


class Server:
    """A runner process in `--serve` mode (tools/src/runner/sweep/serve.rs):
    it loads the system once and answers each range of designs with their
    CSV rows."""

    def __init__(self, runner: str, sweep_args: list[str]):
        self.cmd = [runner, "sweep", *sweep_args, "--serve"]
        self.stderr = tempfile.TemporaryFile()
        self.proc = subprocess.Popen(self.cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=self.stderr)
        first = self.proc.stdout.readline().decode()
        m = re.fullmatch(r"designs=(\d+) block=(\d+)\n", first)
        if not m:
            raise self.failure()
        self.designs, self.block = int(m.group(1)), int(m.group(2))
        self.header = self._answer()

    def _answer(self) -> str:
        """The lines up to the empty one that ends an answer."""
        lines = []
        while True:
            line = self.proc.stdout.readline()
            if not line:
                raise self.failure()
            if line == b"\n":
                return b"".join(lines).decode()
            lines.append(line)

    def rows(self, start: int, end: int) -> str:
        """The CSV rows of designs start..end."""
        try:
            self.proc.stdin.write(f"{start}:{end}\n".encode())
            self.proc.stdin.flush()
        except BrokenPipeError:
            raise self.failure() from None
        return self._answer()

    def failure(self) -> RuntimeError:
        self.close()
        self.stderr.seek(0)
        lines = self.stderr.read().decode(errors="replace").strip().splitlines()
        last = lines[-1] if lines else f"exit status {self.proc.returncode}"
        return RuntimeError(f"{' '.join(self.cmd[:3])} ... --serve: {last}")

    def close(self) -> None:
        with contextlib.suppress(OSError):
            self.proc.stdin.close()
        try:
            self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


_LOCAL_SERVERS: dict = {}


def server(runner: str, sweep_args: list[str]) -> Server:
    """This thread's runner process for the sweep, started on first use.
    Kept on the Dask worker object (module globals of a function sent by
    value are not shared between tasks); a thread keeps one, for the last
    sweep it ran."""
    try:
        from dask.distributed import get_worker

        store = get_worker().__dict__.setdefault("actuator_fmus_servers", {})
    except (ImportError, ValueError):
        store = _LOCAL_SERVERS
    key = (runner, tuple(sweep_args))
    mine = store.get(threading.get_ident())
    if mine is None or mine[0] != key or mine[1].proc.poll() is not None:
        if mine is not None:
            mine[1].close()
        mine = store[threading.get_ident()] = (key, Server(runner, sweep_args))
    return mine[1]


def close_servers(dask_worker) -> list[str]:
    """Stop this worker's runner processes (`client.run(close_servers)`);
    their timing lines (where the designs' time went in each)."""
    lines = []
    for _, s in dask_worker.__dict__.pop("actuator_fmus_servers", {}).values():
        s.close()
        s.stderr.seek(0)
        lines += [x for x in s.stderr.read().decode(errors="replace").splitlines() if x.startswith("serve: ")]
    return lines


def describe(runner: str, sweep_args: list[str]) -> tuple[int, int, str]:
    """(designs, designs per level of the outermost grid variable, header)
    of the sweep, from this worker thread's runner process."""
    s = server(runner, sweep_args)
    return s.designs, s.block, s.header


def run_chunk(runner: str, sweep_args: list[str], start: int, end: int) -> str:
    """One task: the CSV rows of designs start..end, by this worker thread's
    runner process."""
    return server(runner, sweep_args).rows(start, end)


def chunks(n: int, size: int) -> list[tuple[int, int]]:
    """Chunks of `size` designs."""
    return [(a, min(a + size, n)) for a in range(0, n, size)]


def guided_chunks(n: int, workers: int, block: int = 1) -> list[tuple[int, int]]:
    """Chunks of about half the remaining designs shared among the workers,
    at least n / (64 workers), rounded up to whole blocks while larger."""
    smallest = max(1, math.ceil(n / (64 * workers)))
    out, a = [], 0
    while a < n:
        size = max(smallest, math.ceil((n - a) / (2 * workers)))
        if size > block:
            size = math.ceil(size / block) * block
        out.append((a, min(n, a + size)))
        a = out[-1][1]
    return out


def sweep(client, sweep_args: list[str], runner: str = RUNNER, chunk: int | None = None,
          keep_servers: bool = False) -> str:
    """The sweep's CSV text, computed on the cluster of `client`. The
    workers' runner processes are stopped at the end unless `keep_servers`
    (then `client.run(close_servers)` stops them, or the next sweep with
    other arguments)."""
    if __name__ != "__main__":
        # Imported (tests, the benchmark): send the task functions by value,
        # so that workers elsewhere need not import this file.
        import cloudpickle

        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    n, block, header = client.submit(describe, runner, sweep_args, pure=False).result()
    if n == 0:
        raise RuntimeError("the sweep has no designs")
    if chunk is None:
        workers = max(1, len(client.scheduler_info()["workers"]))
        parts = guided_chunks(n, workers, block)
    else:
        parts = chunks(n, max(1, chunk))
    futures = [client.submit(run_chunk, runner, sweep_args, a, b, pure=False) for a, b in parts]
    try:
        return header + "".join(client.gather(futures))
    finally:
        if not keep_servers:
            client.run(close_servers)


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
    p.add_argument("--runner", default=RUNNER, help="the actuator-fmus binary as the workers see it")
    p.add_argument("--out", help="CSV file (default: standard output)")
    p.add_argument("sweep", nargs=argparse.REMAINDER, help="arguments of actuator-fmus sweep")
    a = p.parse_args(argv)
    if not a.sweep:
        p.error("give the sweep's arguments: SYSTEM.ssp --vary ... --metric ...")
    if any(x in a.sweep for x in ("--range", "--threads", "--out", "--list", "--serve", "--fresh")):
        p.error("--range, --threads, --out, --list, --serve and --fresh of the sweep are not for this script")
    from dask.distributed import Client

    args = absolute_system(a.sweep)
    with (Client(a.scheduler) if a.scheduler else local_cluster(a.workers)) as client:
        t0 = time.perf_counter()
        text = sweep(client, args, a.runner, a.chunk)
        wall = time.perf_counter() - t0
        workers = len(client.scheduler_info()["workers"])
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
