#!/usr/bin/env bash
# Build every FMU and package it as dist/<Name>.fmu.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release --workspace
target/release/actuator-fmus package --lib-dir target/release --out dist
