"""The `actuator-fmus sweep` grid on a Dask cluster.

Each Dask task runs one chunk of grid points (one compensation_gain, a slice
of load masses) by calling our runner (`actuator-fmus sweep --threads 1`) in
the worker, and returns its CSV rows; the client puts them back in grid order
(gains outer, masses inner), so the output is the same CSV as the thread
sweep's. A LocalCluster is started unless --scheduler gives the address of a
running one (the workers must then see the same binary: --runner).

    .venv/bin/python scripts/perf/dask_sweep.py --gains 0,0.5,1 --masses 25,50,100
    .venv/bin/python scripts/perf/dask_sweep.py --scheduler tcp://10.0.0.5:8786 ...
    .venv/bin/python scripts/perf/dask_sweep.py --throughput 1000   # 1 vs 2 workers
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
RUNNER = os.environ.get("ACTUATOR_FMUS", str(ROOT / "target" / "release" / "actuator-fmus"))


def fmt(x: float) -> str:
    return repr(float(x))


def run_chunk(runner: str, gain: float, masses: list[float], opts: list[str]) -> list[str]:
    """One task: our runner on one gain and a few masses, in the worker."""
    cmd = [runner, "sweep", "--threads", "1", "--gains", fmt(gain),
           "--masses", ",".join(fmt(m) for m in masses), *opts]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return out.splitlines()[1:]


def sweep(client, gains, masses, opts, runner=RUNNER, chunk=25) -> list[str]:
    """CSV lines (header first) of every grid point, in grid order."""
    futures = []
    for g in gains:
        for i in range(0, len(masses), chunk):
            futures.append(client.submit(run_chunk, runner, g, masses[i:i + chunk], opts, pure=False))
    header = "compensation_gain,load_mass,settling_time,overshoot,final_force,stable,settled"
    rows = [header]
    for rows_of_chunk in client.gather(futures):
        rows.extend(rows_of_chunk)
    return rows


def options(a) -> list[str]:
    opts = ["--stop", fmt(a.stop), "--step", fmt(a.step), "--amplitude", fmt(a.amplitude)]
    return opts + (["--match-mass"] if a.match_mass else [])


def floats(text: str) -> list[float]:
    return [float(x) for x in text.split(",") if x.strip()]


def throughput(runs: int, stop: float, runner: str) -> None:
    """Runs per second with 1 and 2 single-threaded workers (LocalCluster)."""
    from dask.distributed import Client, LocalCluster

    n_g = 40
    gains = [i / (n_g - 1) for i in range(n_g)]
    masses = [25.0 + 75.0 * j / (runs // n_g - 1) for j in range(runs // n_g)]
    opts = ["--stop", fmt(stop)]
    t0 = time.perf_counter()
    subprocess.run([runner, "sweep", "--threads", "2", "--gains", ",".join(map(fmt, gains)),
                    "--masses", ",".join(map(fmt, masses)), *opts], check=True, capture_output=True)
    wall_threads = time.perf_counter() - t0
    print(f"thread sweep (2 threads, one process): {len(gains) * len(masses)} runs of {stop} s "
          f"in {wall_threads:.2f} s = {len(gains) * len(masses) / wall_threads:.0f} runs/s")
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            client.submit(lambda: 0).result()  # workers up
            t0 = time.perf_counter()
            rows = sweep(client, gains, masses, opts, runner)
            wall = time.perf_counter() - t0
        n = len(rows) - 1
        print(f"dask, {workers} worker(s): {n} runs of {stop} s in {wall:.2f} s = {n / wall:.0f} runs/s")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--gains", type=floats, default=[0.0, 0.5, 1.0])
    p.add_argument("--masses", type=floats, default=[25.0, 50.0, 100.0])
    p.add_argument("--match-mass", action="store_true")
    p.add_argument("--amplitude", type=float, default=100.0)
    p.add_argument("--stop", type=float, default=0.3)
    p.add_argument("--step", type=float, default=1e-4)
    p.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster workers")
    p.add_argument("--runner", default=RUNNER, help="actuator-fmus binary as the workers see it")
    p.add_argument("--out", help="CSV file (default: standard output)")
    p.add_argument("--throughput", type=int, metavar="RUNS",
                   help="measure runs/s for 1 and 2 workers on RUNS short runs (--stop, default 0.05 s)")
    a = p.parse_args(argv)
    if a.throughput:
        throughput(a.throughput, a.stop if a.stop != 0.3 else 0.05, a.runner)
        return 0
    from dask.distributed import Client, LocalCluster

    if a.scheduler:
        client = Client(a.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        rows = sweep(client, a.gains, a.masses, options(a), a.runner)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    text = "\n".join(rows) + "\n"
    if a.out:
        Path(a.out).write_text(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
