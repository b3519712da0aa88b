#!/usr/bin/env bash
# Every test of the project: the Rust workspace; the live view (feature `live`); the embed-only
# build; the pilot study's MCAP logs (written by tests/pilot_gust.rs) read back with an
# independent reader, Python's `mcap` with its protobuf support, and converted to a Rerun
# recording that rerun-sdk loads; then the Python module built once with maturin into the test
# venv and its pytest suite.
set -euo pipefail
cd "$(dirname "$0")/.."

# The Python module is built (once, in release) by maturin below, not by cargo test. The live
# view's WebSocket server (tokio) is behind the feature `live`: on here, so that one build serves
# every test, tests/live.rs among them.
cargo test --workspace --exclude dhm-py --features dhm/live

# A host that embeds only the human and the coupling builds without the study, figures, MCAP
# and rapier features (no plotters, no mcap).
cargo check -p dhm --lib --no-default-features --quiet

venv=target/venv-test
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
# mcap and mcap-protobuf-support: the independent MCAP reader and decoder; rerun-sdk: the Rerun
# converter and its check; maturin builds the module; pin (Pinocchio) is the independent
# reference of the algorithm tests, and example-robot-data ships the third-party URDFs they read
# (UR5, Talos, G1, Solo 12, Panda, an ISB human); dask/distributed, pandas and mypy serve the
# Python tests of their features.
"$venv/bin/pip" install --quiet --disable-pip-version-check "mcap==1.6.0" "mcap-protobuf-support==0.6.0" "rerun-sdk==0.46.1" \
    "maturin>=1.9,<2" "numpy>=2.0,<3" "pytest>=8" "pandas>=2" "dask[distributed]>=2024.1" "pin>=3" "example-robot-data==6.0.0" "mypy>=1.10"
logs=(target/test-out/pilot_gust/*.mcap)
if [ ! -e "${logs[0]}" ]; then
    echo "test-all: no MCAP logs under target/test-out/pilot_gust (tests/pilot_gust.rs writes them)" >&2
    exit 1
fi
passed=0
failed=0
for f in "${logs[@]}"; do
    if "$venv/bin/python" tests/check_mcap.py "$f" --signals 5000 --tf 500 --scene 5 --duration 5 --max-mb 7.5; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
    fi
done
echo "check_mcap: $passed passed, $failed failed"
[ "$failed" -eq 0 ]

# Rerun: one condition's log converted to .rrd (scripts/mcap_to_rerun.py) and loaded back with
# rerun-sdk: the frames, the bodies, every signal, the time range.
"$venv/bin/python" tests/check_rerun.py "${logs[0]}" --duration 5

# The Python module: one build, installed into the venv, then its tests.
rm -rf target/wheels
# The tests check what the module does, not how fast: the release profile (its dependencies
# shared with the cost guard's release build) instead of the published wheel's fat-LTO `wheel`
# profile (pyproject.toml), which takes minutes longer to link and gives the same numbers.
"$venv/bin/maturin" build --quiet --profile release -m crates/dhm-py/Cargo.toml -o target/wheels -i "$venv/bin/python"
"$venv/bin/pip" install --quiet --disable-pip-version-check --force-reinstall --no-deps target/wheels/dhm-*.whl
(cd crates/dhm-py && "../../$venv/bin/python" -m pytest -q tests)
