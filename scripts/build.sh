#!/usr/bin/env bash
# Build every FMU and package it as dist/<Name>.fmu (and every system as
# dist/<System>.ssp); also the fmi2-export crate's example FMU, unpacked
# into target/example-fmu/FirstOrder.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release --workspace
target/release/actuator-fmus package --lib-dir target/release --out dist
cargo build --release -p fmi2-export --features xml --examples
target/release/examples/first_order_files target/release/examples/libfirst_order.so \
    target/example-fmu/FirstOrder >/dev/null
