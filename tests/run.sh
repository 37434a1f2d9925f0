#!/usr/bin/env bash
# Runs every test: formatting and lints, the Rust suite (unit, integration, doc tests,
# examples built) and, when present, the Python/fmpy suite in its own venv. This is the README's test command and
# what .ci/run runs.
set -euo pipefail
cd "$(dirname "$0")/.."
# Formatting (rustfmt.toml) and lints, warnings as errors (allows are in Cargo.toml's
# [lints] with their reasons).
cargo fmt --all --check
cargo clippy --all-targets -- -D warnings
# Build every target first (the same profile and features `cargo test` uses, so nothing is
# built twice): the CLI tests (check, fmu) and the FMU tests load
# target/debug/libthermoflex.so, which `cargo test` alone does not put there.
cargo build --all-targets
cargo test --no-fail-fast
if [ -f tests/run_python.sh ]; then
  bash tests/run_python.sh
fi
