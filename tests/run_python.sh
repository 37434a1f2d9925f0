#!/usr/bin/env bash
# Build the test FMUs (the default scene's rod, FMI 2.0 and FMI 3.0) and run the Python (fmpy +
# pytest) FMU tests.
#   tests/run_python.sh [pytest args...]
# The virtual environment lives in target/pyvenv (created on first use; fmpy, pytest, Dask and
# matplotlib from PyPI, see tests/python/requirements.txt), with the sweep package (sweep/,
# `thermoflex-sweep`) installed into it; the sweep tests run the thermoflex binary of this
# build ($THERMOFLEX).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
venv="$repo/target/pyvenv"
if [ ! -x "$venv/bin/python" ]; then
    if ! python3 -m venv "$venv"; then
        apt-get install -y python3-venv
        python3 -m venv "$venv"
    fi
fi
if ! "$venv/bin/python" -c "import fmpy, pytest, distributed, matplotlib, wheel" 2>/dev/null; then
    "$venv/bin/pip" install -q -r "$repo/tests/python/requirements.txt"
fi
"$venv/bin/pip" install -q --no-deps --no-build-isolation -e "$repo/sweep"
target_dir="$(cd "$repo" && cargo metadata --format-version 1 --no-deps | "$venv/bin/python" -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')"
export THERMOFLEX="$target_dir/debug/thermoflex"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
(cd "$repo" && cargo run -q --example make_test_fmu -- "$tmp/slider_crank_heated.fmu" --fmi3 "$tmp/slider_crank_heated_fmi3.fmu")
cd "$repo/tests/python"
THERMOFLEX_TEST_FMU="$tmp/slider_crank_heated.fmu" THERMOFLEX_TEST_FMU3="$tmp/slider_crank_heated_fmi3.fmu" \
    "$venv/bin/python" -m pytest -q -p no:cacheprovider "$@"
