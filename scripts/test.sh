#!/usr/bin/env bash
# Every test: formatting, lints, Rust unit and integration tests, and the
# fmpy test suite against the packaged FMUs.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
cargo fmt --all -- --check
cargo clippy --release --workspace --all-targets -- -D warnings
target/release/actuator-fmus model-description --check
cargo test --release --workspace
# The export crate on its own, without the models or the tools.
cargo test --release -p fmi2-export
.venv/bin/python -m pytest -q tests/python
