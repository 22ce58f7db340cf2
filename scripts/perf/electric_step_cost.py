"""ElectricActuator's doStep(0.1 ms) through its C ABI, as the minimal C
master stepbench.c measures it (CPU time of the steps alone): the defaults,
every drive effect on, and optionally an earlier build's defaults, run in
interleaved rounds so that the load of a shared machine falls on all alike.

    .venv/bin/python scripts/perf/electric_step_cost.py [--baseline DIR_OR_FMU] [--repeat R] [--steps N]

The current build is target/release/libElectricActuator.so with
modelDescription/ElectricActuator.xml (build it first: `cargo build
--release -p electric_actuator`). --baseline is an earlier
ElectricActuator.fmu or its unpacked directory (e.g. from `git worktree
add` at an older commit and `scripts/build.sh`). Defaults: 12 V on
`voltage`; every effect: the values of ELECTRIC_EVERY_EFFECT in
benches/fmus.rs, current mode, 5 A on `current_reference`. Prints each
case's median and range over the rounds, and the targets' ratios (issue
21: defaults within 1.1x of the model before the effects, every effect
within 5x the defaults) as medians and ranges of the per-round ratios.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
STEP = 1e-4
VOLTAGE = 12.0
EVERY_EFFECT = {
    "winding_inductance": 0.5e-3,
    "drive_mode": 2,
    "current_reference": 5.0,
    "current_limit": 20.0,
    "torque_t1": 15.0,
    "torque_t2": 40.0,
    "stiffness_k2": 3.5e4,
    "stiffness_k3": 4.5e4,
    "hysteresis_loss": 2.9089e-4,
    "no_load_running_torque": 0.05,
    "no_load_starting_torque": 0.08,
    "gear_efficiency": 0.8,
    "resistance_temperature_coefficient": 3.93e-3,
}


def model_description(path: Path) -> tuple[str, dict[str, tuple[str, int]]]:
    """GUID and name -> (plan type, value reference)."""
    md = ET.parse(path).getroot()
    types = {"Real": "real", "Integer": "integer", "Enumeration": "integer", "Boolean": "boolean"}
    out = {}
    for sv in md.iter("ScalarVariable"):
        ty = next((types[c.tag] for c in sv if c.tag in types), None)
        if ty:
            out[sv.get("name")] = (ty, int(sv.get("valueReference")))
    return md.get("guid"), out


def baseline(path: Path, tmp: Path) -> tuple[Path, Path, Path]:
    """Library, modelDescription.xml and resources of an FMU or its directory."""
    if path.is_file():
        with zipfile.ZipFile(path) as z:
            z.extractall(tmp / "baseline")
        path = tmp / "baseline"
    lib = next((path / "binaries" / "linux64").glob("*.so"), None)
    if lib is None:
        sys.exit(f"electric_step_cost: no binaries/linux64/*.so in {path}")
    return lib, path / "modelDescription.xml", path / "resources"


def plan(lib: Path, md: Path, resources: Path, values: dict, steps: int) -> str:
    guid, variables = model_description(md)
    lines = [f"steps {steps}", f"stop {steps * STEP}", f"step {STEP}",
             f"fmu ElectricActuator {lib} {guid} {resources.as_uri()}"]
    for name, value in values.items():
        if name not in variables:
            sys.exit(f"electric_step_cost: {md} has no variable {name}")
        ty, vr = variables[name]
        lines.append(f"{ty} 0 {vr} {value}")
    return "\n".join(lines) + "\n"


def ns_per_step(stepbench: Path, plan_file: Path) -> float:
    out = subprocess.run([stepbench, plan_file], check=True, capture_output=True, text=True).stdout
    return float(out.split("ns_per_step")[1])


def summary(xs: list[float]) -> str:
    return f"{statistics.median(xs):8.3g} ({min(xs):.3g}-{max(xs):.3g})"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--baseline", type=Path, help="an earlier ElectricActuator.fmu or its unpacked directory")
    ap.add_argument("--repeat", type=int, default=7, help="interleaved rounds (default 7)")
    ap.add_argument("--steps", type=int, default=200_000, help="steps of 0.1 ms per run (default 200,000)")
    args = ap.parse_args()
    lib = ROOT / "target" / "release" / "libElectricActuator.so"
    if not lib.exists():
        sys.exit(f"electric_step_cost: {lib} missing: cargo build --release -p electric_actuator")
    md = ROOT / "modelDescription" / "ElectricActuator.xml"
    with tempfile.TemporaryDirectory() as t:
        tmp = Path(t)
        stepbench = tmp / "stepbench"
        subprocess.run(["cc", "-O2", "-o", stepbench, ROOT / "scripts" / "perf" / "stepbench.c", "-ldl"], check=True)
        (tmp / "resources").mkdir()
        cases = {}
        if args.baseline:
            cases["before (defaults)"] = plan(*baseline(args.baseline, tmp), {"voltage": VOLTAGE}, args.steps)
        cases["defaults"] = plan(lib, md, tmp / "resources", {"voltage": VOLTAGE}, args.steps)
        cases["every effect"] = plan(lib, md, tmp / "resources", {"voltage": VOLTAGE, **EVERY_EFFECT}, args.steps)
        files = {}
        for i, (name, text) in enumerate(cases.items()):
            files[name] = tmp / f"case{i}.plan"
            files[name].write_text(text)
        times = {name: [] for name in cases}
        for r in range(args.repeat):
            for name in cases:
                times[name].append(ns_per_step(stepbench, files[name]))
            print(f"round {r + 1}/{args.repeat}: " + ", ".join(f"{n} {times[n][-1]:.0f} ns" for n in cases),
                  file=sys.stderr)
    print(f"doStep({STEP * 1e3:g} ms), ns per step, CPU time, median (range) of {args.repeat} interleaved rounds")
    for name, xs in times.items():
        print(f"  {name:18} {summary(xs)}")

    def ratio(a: str, b: str, target: float) -> None:
        rs = [x / y for x, y in zip(times[a], times[b])]
        verdict = "met" if statistics.median(rs) <= target else "NOT met"
        print(f"  {a} / {b}: {summary(rs)}  target <= {target:g}: {verdict}")

    print("ratios per round, median (range)")
    if args.baseline:
        ratio("defaults", "before (defaults)", 1.1)
    ratio("every effect", "defaults", 5.0)


if __name__ == "__main__":
    main()
