"""Sweep throughput, measured in one run: designs per second of
`actuator-fmus sweep` on 1 and 2 threads and of the Dask entry point
(scripts/perf/dask_sweep.py) on a LocalCluster of 2 single-threaded worker
processes, for the E2 loop (HydraulicForceLoop.ssp) and the SEA loop
(SeaImpedanceLoop.ssp), 1000 designs each; the ratios; the Dask overhead
per design; and where one design's time goes (the sweep's own timing line,
reused instances against --fresh ones, and on 2 threads summed over both:
how many FMU initialisations they did and how many saved states one thread
passed to the other); and the CPU an idle cluster takes.

    .venv/bin/python scripts/perf/sweep_benchmark.py [--designs 1000] [--repeat 3]

Each wall time is the best of --repeat rounds, each round running the three
in turn, the Dask sweep on a cluster started for it (dask_sweep.local_cluster,
with its QUIET settings; an idle cluster takes CPU that a 2-thread sweep
beside it would lose, so none is alive during the thread sweeps). The
machine is shared: the load average is printed, and for the best rounds the
CPU that other processes used meanwhile, in cores. Dask overhead per
design = 2 x (Dask wall - 2-thread wall) / designs: the core time Dask adds
to the same designs on the same two cores (tasks, transfers, each worker's
runner process loading the system and initialising its own FMU states,
the cluster's own CPU), against the
time of one design on one thread (1-thread wall / designs).
"""

from __future__ import annotations

import argparse
import math
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "perf"))
import dask_sweep  # noqa: E402
import psutil  # noqa: E402  (a dependency of dask.distributed)

RUNNER = str(ROOT / "target" / "release" / "actuator-fmus")


def loops(n: int) -> dict[str, list[str]]:
    a = max(2, round(math.sqrt(n * 40 / 25)))
    b = max(2, n // a)
    return {
        "E2 (HydraulicForceLoop, 0.3 s)": [
            str(ROOT / "dist" / "HydraulicForceLoop.ssp"),
            "--vary", f"ctrl.compensation_gain=0:1:{a}", "--vary", f"plant.load_mass=25:100:{b}",
            "--metric", "settling_time(plant.force,reference.signal)",
            "--metric", "overshoot(plant.force,reference.signal)"],
        "SEA (SeaImpedanceLoop, 0.5 s)": [
            str(ROOT / "dist" / "SeaImpedanceLoop.ssp"),
            "--vary", f"ctrl.natural_frequency=10:20:{a}", "--vary", f"ctrl.gain_scale=0.5:1.2:{b}",
            "--metric", "overshoot(plant.joint_angle,reference.signal)",
            "--metric", "settling_time(plant.joint_angle,reference.signal)"],
    }


TIMING = re.compile(
    r"(?:sweep|serve): (?P<n>\d+) designs .* in (?P<wall>[\d.]+) s = [\d.]+ designs/s; (?P<failed>\d+) failed; "
    r"per design: reset (?P<reset>[\d.]+) ms, initialisation (?P<init>[\d.]+) ms \((?P<inits>\d+) FMU "
    r"initialisations, (?P<restored>\d+) restored from saved states, (?P<passed>\d+) saved states passed "
    r"between threads\), steps (?P<steps>[\d.]+) ms, "
    r"metrics (?P<metrics>[\d.]+) ms; loading (?P<loading>[\d.]+) ms per thread")


def cpu_seconds() -> tuple[float, float]:
    """Busy CPU seconds of the whole machine, and of this process with its
    children (ended ones and live ones, the Dask workers)."""
    t = psutil.cpu_times()
    busy = t.user + t.nice + t.system + t.irq + t.softirq
    me = psutil.Process()
    c = me.cpu_times()
    ours = c.user + c.system + c.children_user + c.children_system
    for child in me.children(recursive=True):
        try:
            c = child.cpu_times()
        except psutil.NoSuchProcess:
            continue
        ours += c.user + c.system + c.children_user + c.children_system
    return busy, ours


def timed(run):
    """(wall time, cores other processes used meanwhile, run's result)."""
    busy0, ours0 = cpu_seconds()
    t0 = time.perf_counter()
    result = run()
    wall = time.perf_counter() - t0
    busy1, ours1 = cpu_seconds()
    return wall, max(0.0, (busy1 - busy0) - (ours1 - ours0)) / wall, result


def thread_sweep(args: list[str], threads: int, *extra: str) -> tuple[float, dict, str, float]:
    """(wall, the sweep's timing line, CSV, cores other processes used)."""
    wall, other, r = timed(lambda: subprocess.run(
        [RUNNER, "sweep", *args, "--threads", str(threads), *extra], capture_output=True, text=True, check=True))
    m = TIMING.search(r.stderr)
    if not m:
        raise RuntimeError(f"no timing line in: {r.stderr[-500:]}")
    return wall, {k: float(v) for k, v in m.groupdict().items()}, r.stdout, other


def dask_sweep_on_new_cluster(args: list[str]) -> tuple[float, float, str, dict]:
    """(wall, cores other processes used, CSV, the workers' runner processes' timing lines
    summed) of the Dask sweep on a cluster started for it (its start not timed). The thread
    sweeps run while no cluster exists: an idle one takes CPU (see idle_cluster_cores) that the
    2-thread sweep, using both cores, would lose."""
    with dask_sweep.local_cluster(2) as client:
        wall, other, text = timed(lambda: dask_sweep.sweep(client, args, RUNNER, keep_servers=True))
        lines = [x for w in client.run(dask_sweep.close_servers).values() for x in w]
    parts = [{k: float(v) for k, v in TIMING.search(x).groupdict().items()} for x in lines]
    total = {k: sum(p[k] * (p["n"] if k in PER_DESIGN else 1) for p in parts) for k in parts[0]}
    for k in PER_DESIGN:
        total[k] /= total["n"]
    return wall, other, text, total


PER_DESIGN = ("reset", "init", "steps", "metrics")


def idle_cluster_cores(settings: dict, seconds: float = 5.0) -> float:
    """Cores an idle cluster with these Dask settings uses: the scheduler's and client's
    heartbeats and ticks in this process, the nannies' and workers' in theirs."""
    with dask_sweep.local_cluster(2, settings):
        time.sleep(1)
        before = cpu_seconds()[1]
        time.sleep(seconds)
        return (cpu_seconds()[1] - before) / seconds


def load() -> str:
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--designs", type=int, default=1000)
    p.add_argument("--repeat", type=int, default=3)
    a = p.parse_args(argv)

    print(f"load average at start: {load()}")
    for name, args in loops(a.designs).items():
        one, two, dask = [], [], []
        for _ in range(a.repeat):
            one.append(thread_sweep(args, 1))
            two.append(thread_sweep(args, 2))
            dask.append(dask_sweep_on_new_cluster(args))
        w1, t1, csv1, o1 = min(one, key=lambda r: r[0])
        w2, t2, csv2, o2 = min(two, key=lambda r: r[0])
        wd, od, text, td = min(dask, key=lambda r: r[0])
        n = int(t1["n"])
        assert csv1 == csv2 == text, f"{name}: the sweeps' CSVs differ"
        # Fresh instances for every design, on a tenth of the designs.
        fresh_args = [*args, "--range", f"0:{max(1, n // 10)}"]
        fresh, reused = [], []
        for _ in range(a.repeat):
            fresh.append(thread_sweep(fresh_args, 1, "--fresh"))
            reused.append(thread_sweep(fresh_args, 1))
        wf, tf, _, _ = min(fresh, key=lambda r: r[0])
        wr, tr, _, _ = min(reused, key=lambda r: r[0])
        per1 = w1 / n * 1e3
        overhead = 2 * (wd - w2) / n * 1e3
        print(f"\n{name}: {n} designs ({int(t1['failed'])} failed), one CSV, identical from all three "
              f"(load average after these runs: {load()}; other processes used {o1:.2f} / {o2:.2f} / "
              f"{od:.2f} cores during the best 1-thread / 2-thread / Dask rounds)")
        print(f"  1 thread          {w1:6.2f} s  {n / w1:7.1f} designs/s")
        print(f"  2 threads         {w2:6.2f} s  {n / w2:7.1f} designs/s  = {w1 / w2:.2f} x 1 thread")
        print(f"  Dask, 2 workers   {wd:6.2f} s  {n / wd:7.1f} designs/s  = {w1 / wd:.2f} x 1 thread, "
              f"{w2 / wd:.2f} x 2 threads")
        print(f"  Dask overhead per design: {overhead:.3f} ms = {overhead / per1 * 100:.1f} % of one design "
              f"({per1:.3f} ms on 1 thread; negative: Dask was the faster)")
        k = len(dask_sweep.guided_chunks(n, 2, n // int(args[2].rsplit(":", 1)[1])))
        extra = td["init"] - t1["init"]
        print(f"    {k} chunks; the workers' runner processes, summed over both: loading {td['loading']:.1f} ms "
              f"= {td['loading'] / n:.3f} ms per design ({td['loading'] / n / per1 * 100:.1f} %), "
              f"initialisation {td['init']:.3f} ms per design ({int(td['inits'])} FMU initialisations; 1 thread: "
              f"{int(t1['inits'])}, {t1['init']:.3f} ms: {extra / per1 * 100:+.1f} %), steps {td['steps']:.3f} ms "
              f"(1 thread: {t1['steps']:.3f} ms)")
        print(f"  one design (1 thread, reused instances): reset {t1['reset']:.3f} ms, initialisation "
              f"{t1['init']:.3f} ms ({int(t1['inits'])} FMU initialisations, {int(t1['restored'])} restored), "
              f"steps {t1['steps']:.3f} ms, metrics {t1['metrics']:.3f} ms; loading {t1['loading']:.1f} ms "
              f"once per thread")
        print(f"  2 threads, summed over both: initialisation {t2['init']:.3f} ms per design "
              f"({int(t2['inits'])} FMU initialisations, 1 thread: {int(t1['inits'])}; "
              f"{int(t2['passed'])} saved states passed between threads), steps {t2['steps']:.3f} ms "
              f"(1 thread: {t1['steps']:.3f} ms)")
        m = int(tf["n"])
        print(f"  first {m} designs, fresh instances: {wf / m * 1e3:.2f} ms per design (initialisation "
              f"{tf['init']:.3f} ms); reused: {wr / m * 1e3:.2f} ms (initialisation {tr['init']:.3f} ms) "
              f"= {wf / wr:.2f} x faster")
    print(f"\nan idle 2-worker LocalCluster uses {idle_cluster_cores(dask_sweep.QUIET) * 100:.1f} % of a core "
          f"(with Dask's default settings: {idle_cluster_cores({}) * 100:.1f} %)")
    print(f"load average at the end: {load()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
