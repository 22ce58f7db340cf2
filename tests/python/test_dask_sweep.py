"""The Dask sweep (scripts/perf/dask_sweep.py, a LocalCluster of two
workers) and the runner's thread sweep (`actuator-fmus sweep --threads 2`)
give the same summaries on a small grid: same numbers, same verdicts."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
RUNNER = ROOT / "target" / "release" / "actuator-fmus"
sys.path.insert(0, str(ROOT / "scripts" / "perf"))

GAINS = [0.0, 1.0]
MASSES = [25.0, 50.0, 200.0]
OPTS = ["--stop", "0.1"]


@pytest.fixture(scope="module")
def runner():
    if not RUNNER.exists():
        pytest.fail(f"{RUNNER} is missing: run scripts/build.sh first")
    return str(RUNNER)


def test_dask_and_thread_sweeps_agree(runner):
    distributed = pytest.importorskip("dask.distributed")
    import dask_sweep

    threads = subprocess.run(
        [runner, "sweep", "--threads", "2", "--gains", ",".join(map(str, GAINS)),
         "--masses", ",".join(map(str, MASSES)), *OPTS],
        check=True, capture_output=True, text=True).stdout.splitlines()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        rows = dask_sweep.sweep(client, GAINS, MASSES, OPTS, runner, chunk=2)
    assert rows == threads
    assert len(rows) == 1 + len(GAINS) * len(MASSES)
    verdicts = [r.split(",")[-2:] for r in rows[1:]]
    assert all(set(v) <= {"true", "false"} for v in verdicts)
