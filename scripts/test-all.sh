#!/usr/bin/env bash
# Every test of the project: the Rust workspace, then the pilot study's MCAP logs (written by
# tests/pilot_gust.rs) read back with an independent reader, Python's `mcap` package.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --workspace

# A host that embeds only the human and the coupling builds without the study, figures, MCAP
# and rapier features (no plotters, no mcap).
cargo check -p dhm --lib --no-default-features --quiet

venv=target/venv-test
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet --disable-pip-version-check "mcap==1.3.1"
fi
logs=(target/test-out/pilot_gust/*.mcap)
if [ ! -e "${logs[0]}" ]; then
    echo "test-all: no MCAP logs under target/test-out/pilot_gust (tests/pilot_gust.rs writes them)" >&2
    exit 1
fi
passed=0
failed=0
for f in "${logs[@]}"; do
    if "$venv/bin/python" tests/check_mcap.py "$f" --signals 5000 --tf 500 --scene 5; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
    fi
done
echo "check_mcap: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
