"""What a user would compare: one HydraulicActuator open-loop scenario
(valve_command 0.05 and a 200 N external force from the initial state,
0.2 s; constant inputs, so that `actuator-fmus run` can drive it from the
command line) simulated, in one run of this script,
  (a) by our FMU through fmpy (FMU2Slave, h = 0.1 ms, default tolerance),
  (b) by our FMU through our runner (`actuator-fmus run`, same step),
  (c) by scipy solve_ivp on the same equations (hydraulic_model.py), at
      the loosest rtol (10^-k) that is at least as accurate as (a),
all scored against Radau at rtol 1e-10. Prints median wall times of 3
runs and the ratios to (b).

    .venv/bin/python scripts/perf/compare_masters.py
"""

from __future__ import annotations

import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import hydraulic_model as hm  # noqa: E402

SCENARIO = [(0.0, 0.05)]
H = 1e-4
RUNNER = hm.ROOT / "target" / "release" / "actuator-fmus"


def median_of(f, n=3):
    walls, last = [], None
    for _ in range(n):
        t0 = time.perf_counter()
        last = f()
        walls.append(time.perf_counter() - t0)
    return statistics.median(walls), last


def main() -> int:
    model = hm.Model(hm.parameters())
    times = np.arange(int(round(hm.STOP / 1e-3)) + 1) * 1e-3
    ref = hm.solve_scipy(model, times, 1e-10, scenario=SCENARIO)
    f_range = float(np.max(np.abs(ref)))

    def err(f):
        return float(np.max(np.abs(f - ref))) / f_range

    fmu = hm.FmpyActuator()
    wall_a, (t, f_a, _) = median_of(lambda: fmu.run(H, None, scenario=SCENARIO))
    fmu.close()
    e_a = err(f_a[::10])

    tmp = Path(tempfile.mkdtemp(prefix="cmp-")) / "run.csv"
    cmd = [str(RUNNER), "run", str(hm.FMU), "--stop", repr(hm.STOP), "--step", repr(H),
           "--set", f"valve_command={SCENARIO[0][1]},external_force={hm.EXTERNAL_FORCE}",
           "--record", "force", "--out", str(tmp)]
    inner = []

    def runner():
        r = subprocess.run(cmd, check=True, capture_output=True, text=True)
        # "... in T ms (loading L ms, initialisation I ms, steps S ms); ..."
        m = re.search(r" in ([0-9.]+) ms \(loading ([0-9.]+) ms, initialisation ([0-9.]+) ms, "
                      r"steps ([0-9.]+) ms\)", r.stderr)
        inner.append(tuple(float(x) for x in m.groups()))
        return np.loadtxt(tmp, delimiter=",", skiprows=1)

    wall_b, data = median_of(runner)
    e_b = err(data[::10, 1])
    inner_b = [statistics.median(x[i] for x in inner) for i in range(4)]

    results_c = {}
    for method in ("RK45", "LSODA", "Radau"):
        for k in range(3, 11):
            rtol = 10.0 ** -k
            wall, f = median_of(lambda: hm.solve_scipy(model, times, rtol, method=method, scenario=SCENARIO))
            results_c[method] = (rtol, wall, err(f))
            if err(f) <= e_a:
                break

    print(f"scenario: valve_command {SCENARIO[0][1]}, external force {hm.EXTERNAL_FORCE} N, "
          f"{hm.STOP} s; error = max |force error| / {f_range:.0f} N at 1 ms points")
    print(f"(a) FMU via fmpy, h 0.1 ms      : {wall_a * 1e3:8.1f} ms  error {e_a:.1e}  "
          f"ratio to (b) {wall_a / wall_b:6.2f}")
    print(f"(b) FMU via actuator-fmus run   : {wall_b * 1e3:8.1f} ms  error {e_b:.1e}  "
          f"(whole process; the runner reports {inner_b[0]:.1f} ms = loading {inner_b[1]:.1f} + "
          f"initialisation {inner_b[2]:.1f} + steps {inner_b[3]:.1f})")
    for method, (rtol, wall, e) in results_c.items():
        print(f"(c) scipy solve_ivp {method:<5} rtol {rtol:.0e}: {wall * 1e3:8.1f} ms  error {e:.1e}  "
              f"ratio to (b) {wall / wall_b:6.2f}, to (a) {wall / wall_a:6.2f}"
              + ("" if e <= e_a else "  (not as accurate as (a) even at rtol 1e-10)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
