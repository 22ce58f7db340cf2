#!/usr/bin/env bash
# The main job: build and package the FMUs, then reproduce the papers'
# experiments with them into report/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
# E1-E8 into report/, their criterion lines teed into report/criteria.txt;
# the last step is scripts/experiments/report.py, which writes report/index.html.
scripts/experiments/run_all.sh report
echo "main: FMUs and systems in dist/, results in report/ (open report/index.html)"
