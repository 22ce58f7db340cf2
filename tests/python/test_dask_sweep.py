"""The Dask entry point (scripts/perf/dask_sweep.py) on a LocalCluster of
two worker processes returns the thread sweep's CSV byte for byte: a grid
on the hydraulic force loop with a design that fails (an FMU refusing its
load mass), split into chunks of 2 so that every worker runs several tasks
and the rows of different tasks are put back in order; and a Latin
hypercube on the SEA loop through the script's command line. Each worker
thread runs its chunks in one runner process (`sweep --serve`)."""

import subprocess
import sys

import pytest

from conftest import DIST, ROOT

RUNNER = ROOT / "target" / "release" / "actuator-fmus"
sys.path.insert(0, str(ROOT / "scripts" / "perf"))

GRID = [str(DIST / "HydraulicForceLoop.ssp"),
        "--vary", "ctrl.compensation_gain=0,1", "--vary", "plant.load_mass=25,-1,200",
        "--metric", "settling_time(plant.force,reference.signal)",
        "--metric", "overshoot(plant.force,reference.signal)", "--metric", "final(plant.force)",
        "--stop", "0.1"]
LHS = [str(DIST / "SeaImpedanceLoop.ssp"),
       "--vary", "ctrl.natural_frequency=8:20", "--vary", "ctrl.gain_scale=0.5:1.5",
       "--samples", "7", "--seed", "3", "--metric", "overshoot(plant.joint_angle,reference.signal)",
       "--stop", "0.2"]


@pytest.fixture(scope="module")
def runner():
    if not RUNNER.exists():
        pytest.fail(f"{RUNNER} is missing: run scripts/build.sh first")
    return str(RUNNER)


def thread_sweep(runner, args):
    return subprocess.run([runner, "sweep", *args, "--threads", "2"],
                          check=True, capture_output=True, text=True).stdout


def test_dask_and_thread_sweeps_give_the_same_bytes(runner):
    pytest.importorskip("dask.distributed")
    import dask_sweep

    expected = thread_sweep(runner, GRID)
    with dask_sweep.local_cluster(2) as client:
        got = dask_sweep.sweep(client, GRID, runner, chunk=2, keep_servers=True)
        # One runner process per worker thread, whatever the number of chunks.
        servers = client.run(lambda dask_worker: [s.proc.pid for _, s in
                                                  getattr(dask_worker, "actuator_fmus_servers", {}).values()])
        got_again = dask_sweep.sweep(client, GRID, runner, chunk=1, keep_servers=True)
        servers_again = client.run(lambda dask_worker: [s.proc.pid for _, s in
                                                        getattr(dask_worker, "actuator_fmus_servers", {}).values()])
        assert dask_sweep.sweep(client, GRID, runner) == expected
        left = client.run(lambda dask_worker: list(getattr(dask_worker, "actuator_fmus_servers", {})))
    assert got == expected
    assert got_again == expected
    assert all(len(pids) <= 1 for pids in servers.values()) and sum(map(len, servers.values())) >= 1
    # The same sweep again reuses the processes (their FMU states restored).
    assert all(set(servers_again[w]) >= set(servers[w]) for w in servers)
    # Without keep_servers they are stopped at the end.
    assert all(not pids for pids in left.values())
    lines = got.splitlines()
    assert len(lines) == 1 + 2 * 3
    # The refused mass is an error row; the others have metrics.
    failed = [line for line in lines[1:] if ",-1," in line]
    assert len(failed) == 2 and all("load_mass" in line for line in failed)
    assert all(line.endswith(",") for line in lines[1:] if ",-1," not in line)


def test_the_script_writes_the_thread_sweeps_csv(runner, tmp_path):
    pytest.importorskip("dask.distributed")
    out = tmp_path / "dask.csv"
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "perf" / "dask_sweep.py"),
                        "--workers", "2", "--chunk", "3", "--runner", runner, "--out", str(out), *LHS],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert out.read_bytes().decode() == thread_sweep(runner, LHS)
    assert "dask sweep: 7 designs on 2 worker(s)" in r.stderr


def test_a_runner_process_that_died_is_replaced_and_errors_name_the_cause(runner):
    # Outside a Dask worker (here) the processes are kept per thread too.
    import dask_sweep

    rows = thread_sweep(runner, GRID).splitlines(keepends=True)
    first = dask_sweep.run_chunk(runner, GRID, 1, 4)
    assert first == "".join(rows[2:5])
    proc = dask_sweep.server(runner, GRID).proc
    proc.kill()
    proc.wait()
    assert dask_sweep.run_chunk(runner, GRID, 1, 4) == first
    assert dask_sweep.server(runner, GRID).proc.pid != proc.pid
    bad = [GRID[0], "--vary", "plant.nosuch=1,2", "--metric", "final(plant.force)"]
    with pytest.raises(RuntimeError, match='plant .HydraulicActuator. has no variable "nosuch"'):
        dask_sweep.describe(runner, bad)
    for _, s in dask_sweep._LOCAL_SERVERS.values():
        s.close()
