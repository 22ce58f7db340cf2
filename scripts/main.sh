#!/usr/bin/env bash
# The main job: build and package the FMUs, then reproduce the papers'
# experiments with them into report/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
mkdir -p report
.venv/bin/python scripts/experiments/e1_stiffness.py dist/HydraulicActuator.fmu report
.venv/bin/python scripts/experiments/sea_figures.py target/release/actuator-fmus report
.venv/bin/python scripts/experiments/sea_cosim_figures.py dist report
.venv/bin/python scripts/experiments/seed000_figures.py target/release/actuator-fmus dist report
echo "main: FMUs in dist/, results in report/"
