"""The runner's cost over the FMUs' own: the whole `actuator-fmus run`
process (start, unzip, load, initialise, step, write the CSV to a pipe)
per step, divided by what a minimal C master (stepbench.c: every FMU's
fmi2DoStep and the connections' fmi2GetReal/fmi2SetReal, nothing recorded)
spends per step on the same FMUs, parameter values and connections: its
steps alone (the doStep cost), its whole process (with the FMUs'
instantiation and initialisation, where the controllers tune), and its
steps with the recorded outputs read by fmi2GetReal after each step (the
FMU's own work of handing out what `run` records). All in CPU
time (user + system), which other jobs on a shared machine disturb far
less than wall time.

Cases: HydraulicForceLoop (dist/HydraulicForceLoop.ssp, its 100 N step)
and HydraulicActuator alone (its default inputs, as the issue measured
it), each with every output recorded and with one; 30,000 steps of 0.1 ms
by default.

    .venv/bin/python scripts/perf/run_overhead.py [--runner BIN ...] [--steps N] [--repeat R]

Prints one table per runner binary: whole run per step, the C master's
steps, whole process, and steps with the outputs read, per step, and the
run's ratios to them (target: at most 2 to the steps); then the run's
split into a fixed cost (the same run with one step) and the cost of a
step beyond it. Each of --repeat rounds (default 5) runs everything once,
one after the other; the ratios are medians of each round's own ratios.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
STEP = 1e-4
SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"


def variables(fmu_dir: Path) -> tuple[str, dict[str, tuple[str, int]], list[str]]:
    """GUID, name -> (type, value reference), and the Real outputs."""
    md = ET.parse(fmu_dir / "modelDescription.xml").getroot()
    out, outputs = {}, []
    for sv in md.iter("ScalarVariable"):
        ty = next(c.tag for c in sv if c.tag in ("Real", "Integer", "Boolean", "Enumeration", "String"))
        out[sv.get("name")] = (ty, int(sv.get("valueReference")))
        if sv.get("causality") == "output":
            outputs.append(sv.get("name"))
    return md.get("guid"), out, outputs


def unpack_fmu(data: bytes, into: Path) -> tuple[Path, str, dict, list[str]]:
    into.mkdir(parents=True)
    fmu = into / "x.fmu"
    fmu.write_bytes(data)
    with zipfile.ZipFile(fmu) as z:
        z.extractall(into)
    lib = next((into / "binaries" / "linux64").glob("*.so"))
    guid, vars_, outputs = variables(into)
    return lib, guid, vars_, outputs


def ssv_parameters(root: ET.Element, component: str):
    for p in root.iter(f"{SSV}Parameter"):
        name = p.get("name")
        name = name[len(component) + 1:] if name.startswith(component + ".") else name
        value = next(iter(p))
        yield name, value.tag.replace(SSV, ""), value.get("value")


def plan_of_ssp(ssp: Path, tmp: Path) -> tuple[list[str], list[str]]:
    """stepbench plan lines (without steps) and every output: (component.variable, its read line)."""
    lines, outputs, index = [], [], {}
    with zipfile.ZipFile(ssp) as z:
        ssd = ET.fromstring(z.read("SystemStructure.ssd"))
        comps = list(ssd.iter(f"{SSD}Component"))
        infos = []
        for i, c in enumerate(comps):
            name = c.get("name")
            lib, guid, vars_, outs = unpack_fmu(z.read(c.get("source")), tmp / name)
            lines.append(f"fmu {name} {lib} {guid} file://{tmp / name / 'resources'}")
            index[name] = i
            infos.append(vars_)
            outputs += [(f"{name}.{o}", f"read {i} {vars_[o][1]}") for o in outs]
        for i, c in enumerate(comps):
            for binding in c.iter(f"{SSD}ParameterBinding"):
                src = binding.get("source")
                root = ET.fromstring(z.read(src)) if src else binding
                for name, ty, value in ssv_parameters(root, c.get("name")):
                    kind, vr = infos[i][name]
                    if ty == "Real":
                        lines.append(f"real {i} {vr} {value}")
                    elif ty == "Boolean":
                        lines.append(f"boolean {i} {vr} {1 if value in ('true', '1') else 0}")
                    else:
                        lines.append(f"integer {i} {vr} {value}")
        for k in ssd.iter(f"{SSD}Connection"):
            a, b = index[k.get("startElement")], index[k.get("endElement")]
            va = infos[a][k.get("startConnector")][1]
            vb = infos[b][k.get("endConnector")][1]
            lines.append(f"link {a} {va} {b} {vb}")
    return lines, outputs


def plan_of_actuator(fmu: Path, tmp: Path) -> tuple[list[str], list[str]]:
    lib, guid, vars_, outputs = unpack_fmu(fmu.read_bytes(), tmp / "plant")
    reads = [(o, f"read 0 {vars_[o][1]}") for o in outputs]
    return [f"fmu plant {lib} {guid} file://{tmp / 'plant' / 'resources'}"], reads


def median_cpu(cmd: list[str], repeat: int) -> float:
    """Median CPU time (user + system) of the whole process."""
    cpus = []
    for _ in range(repeat):
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        # Read the CSV as a consumer would (a pipe, not a file).
        while p.stdout.read(1 << 16):
            pass
        p.stdout.close()
        _, status, usage = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
        if p.returncode != 0:
            raise SystemExit(f"{cmd} failed ({p.returncode})")
        cpus.append(usage.ru_utime + usage.ru_stime)
    return statistics.median(cpus)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runner", action="append", type=Path,
                    help="actuator-fmus binaries to compare (default: target/release/actuator-fmus)")
    ap.add_argument("--steps", type=int, default=30_000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    runners = args.runner or [ROOT / "target" / "release" / "actuator-fmus"]
    stop = args.steps * STEP
    tmp = Path(tempfile.mkdtemp(prefix="run-overhead-"))
    bench = tmp / "stepbench"
    subprocess.run(["cc", "-O2", "-o", bench, Path(__file__).with_name("stepbench.c"), "-ldl"], check=True)

    ssp, fmu = DIST / "HydraulicForceLoop.ssp", DIST / "HydraulicActuator.fmu"
    loop_plan, loop_outputs = plan_of_ssp(ssp, tmp / "loop")
    act_plan, act_outputs = plan_of_actuator(fmu, tmp / "actuator")
    def reading(outputs, names=None):
        return [line for o, line in outputs if names is None or o in names]

    # (name, plan, run's target, run's options, the recorded outputs' read lines)
    cases = [
        (f"HydraulicForceLoop, every output ({len(loop_outputs)})", loop_plan, [ssp], [],
         reading(loop_outputs)),
        ("HydraulicForceLoop, plant.force", loop_plan, [ssp], ["--record", "plant.force"],
         reading(loop_outputs, {"plant.force"})),
        (f"HydraulicActuator, every output ({len(act_outputs)})", act_plan, [fmu], [],
         reading(act_outputs)),
        ("HydraulicActuator, force", act_plan, [fmu], ["--record", "force"],
         reading(act_outputs, {"force"})),
    ]

    def plan_file(plan: list[str]) -> Path:
        path = tmp / f"plan-{len(list(tmp.glob('plan-*')))}.txt"
        path.write_text("\n".join([f"steps {args.steps}", f"step {STEP!r}", f"stop {stop!r}"] + plan) + "\n")
        return path

    def c_steps(path: Path) -> float:
        """The C master's CPU time a step in its step loop."""
        out = subprocess.run([bench, path], check=True, capture_output=True, text=True).stdout.split()
        return float(out[3]) * 1e-9

    def run_cmd(runner: Path, target: list[Path], extra: list[str], until: float) -> list[str]:
        return [str(runner), "run", str(target[0]), *map(str, target[1:]),
                "--stop", repr(until), "--step", repr(STEP), *extra]

    # Every round measures the C master and each runner one after the
    # other, and the ratios are taken within a round: the load of a shared
    # machine changes over minutes, and a ratio of two numbers measured
    # minutes apart would mostly show that change.
    print(f"{args.steps} steps of {STEP} s, CPU time, {args.repeat} rounds, medians; "
          "C master = every fmi2DoStep + connections, nothing recorded")
    results = {}
    for name, plan, target, extra, reads in cases:
        plain, read = plan_file(plan), plan_file(plan + reads)
        rounds = []
        for _ in range(args.repeat):
            c = c_steps(plain)
            c_whole = median_cpu([str(bench), str(plain)], 1) / args.steps
            c_read = c_steps(read)
            runs = []
            for runner in runners:
                whole = median_cpu(run_cmd(runner, target, extra, stop), 1)
                fixed = median_cpu(run_cmd(runner, target, extra, STEP), 1)
                runs.append((whole / args.steps, fixed))
            rounds.append((c, c_whole, c_read, runs))
        results[name] = rounds
    med = statistics.median
    for k, runner in enumerate(runners):
        print(f"\nrunner {runner}")
        split = []
        print("| case | run, whole process | C master, steps | ratio | C master, whole process | ratio "
              "| C master, steps + reading the outputs | ratio |")
        print("|---|---:|---:|---:|---:|---:|---:|---:|")
        for name, rounds in results.items():
            run = [r[3][k][0] for r in rounds]
            cells = [f"{med(run) * 1e6:.2f} µs"]
            for j in range(3):
                cells += [f"{med(r[j] for r in rounds) * 1e6:.2f} µs",
                          f"{med(r[3][k][0] / r[j] for r in rounds):.2f}"]
            print(f"| {name} | " + " | ".join(cells) + " |")
            fixed = med(r[3][k][1] for r in rounds)
            per_step = med((r[3][k][0] * args.steps - r[3][k][1]) / args.steps for r in rounds)
            split.append(f"{name}: fixed {fixed * 1e3:.1f} ms, then {per_step * 1e6:.2f} µs a step")
        print("\n".join(["", *split]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
