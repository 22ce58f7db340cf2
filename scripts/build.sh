#!/usr/bin/env bash
# Build every FMU and package it as dist/<Name>.fmu (and every system as
# dist/<System>.ssp), each archive with binaries/linux64/<Name>.so and, where
# the cross toolchain is installed (scripts/setup.sh does it), also
# binaries/win64/<Name>.dll and binaries/aarch64-linux/<Name>.so
# (scripts/cross.sh, docs/platforms.md; CROSS=0 builds linux64 only). Also the
# fmi2-export crate's example FMU, unpacked into target/example-fmu/FirstOrder.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release --workspace
platforms=()
if [ "${CROSS:-1}" = 0 ]; then
    echo "build: CROSS=0: linux64 binaries only"
elif cross=$(scripts/cross.sh); then
    [ -z "$cross" ] || mapfile -t platforms <<<"$cross"
else
    echo "build: the cross build failed (above): the archives hold linux64 binaries only" >&2
fi
target/release/actuator-fmus package --lib-dir target/release "${platforms[@]}" --out dist
cargo build --release -p fmi2-export --features xml --examples
target/release/examples/first_order_files target/release/examples/libfirst_order.so \
    target/example-fmu/FirstOrder >/dev/null
