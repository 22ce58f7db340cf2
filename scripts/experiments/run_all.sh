#!/usr/bin/env bash
# Run every experiment of docs/model-reference.md (E1-E8) into OUT_DIR (default report/),
# keeping the criterion lines the scripts print in OUT_DIR/criteria.txt,
# then the design study (two sweeps of 1200 designs, a few seconds), then
# write OUT_DIR/index.html. Needs scripts/build.sh to have run.
# scripts/main.sh runs it on report/; tests/python/test_report.py on a
# temporary folder with DESIGN_STUDY=small (8 x 6 designs per map; the
# default is full).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-report}
mkdir -p "$out"
crit="$out/criteria.txt"
: > "$crit"
py=.venv/bin/python
run() { PYTHONUNBUFFERED=1 "$py" "$@" | tee -a "$crit"; }
run scripts/experiments/e1_stiffness.py dist/HydraulicActuator.fmu "$out"
# Not an experiment of the papers: HydraulicActuator's datasheet curves (a few seconds).
run scripts/experiments/hydraulic_characterisation.py dist/HydraulicActuator.fmu "$out"
# Nor is ElectricActuator's drive characterisation (catalogue, datasheet and amplifier curves; E3 on a realistic drive).
run scripts/experiments/electric_characterisation.py dist "$out"
# Nor is the hydraulic system kit: cylinder on a load mass, loops on a power unit (a few seconds).
run scripts/experiments/hydraulic_system.py target/release/actuator-fmus dist "$out"
run scripts/experiments/sea_figures.py target/release/actuator-fmus "$out"
run scripts/experiments/sea_cosim_figures.py dist "$out"
run scripts/experiments/seed000_figures.py target/release/actuator-fmus dist "$out"
run scripts/experiments/design_study.py target/release/actuator-fmus dist "$out" --size "${DESIGN_STUDY:-full}"
"$py" scripts/experiments/report.py "$out"
