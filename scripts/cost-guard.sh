#!/usr/bin/env bash
# The cost guard of the coupled step: valgrind's callgrind counts the instructions of N coupled
# steps of the pilot study in the gust (examples/cost_probe.rs; setup and the steps before the
# gust are not counted) and compares the count per step with benches/cost_baseline.txt. An
# instruction count, not a time: it does not depend on what else runs on the machine. Exits
# non-zero when the count per step grows by more than 10 %.
#
#   scripts/cost-guard.sh            # check against the baseline
#   scripts/cost-guard.sh --update   # measure and rewrite the baseline (commit it)
#
# Needs valgrind (Debian: apt-get install valgrind; .ci/run installs it).
set -euo pipefail
cd "$(dirname "$0")/.."

baseline=benches/cost_baseline.txt
steps=300
max_growth_pct=10

update=false
case "${1:-}" in
    "") ;;
    --update) update=true ;;
    *)
        echo "usage: scripts/cost-guard.sh [--update]" >&2
        exit 2
        ;;
esac
if ! command -v valgrind >/dev/null 2>&1; then
    echo "cost-guard: valgrind not found (Debian: apt-get install valgrind)" >&2
    exit 1
fi

# The release profile, in the workspace's target directory (a second run builds nothing), and no
# features: the probe needs only dhm::coupled, so neither mcap, plotters nor rapier compile. Nothing
# else in CI builds this profile (the wheel's profile and its feature set differ), so in CI this
# builds the dependencies once, in release, with cargo's parallel codegen and no LTO.
start=$SECONDS
cargo build --release --quiet -p dhm --example cost_probe --no-default-features
build_s=$((SECONDS - start))
target_dir=$(cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')
probe="$target_dir/release/examples/cost_probe"

work=$(mktemp -d /tmp/cost-guard.XXXXXXXXXX)
trap 'rm -rf "$work"' EXIT
# The probe runs as ./cost_probe in a directory of a fixed-length name with an empty
# environment: the sizes of the environment, the working directory and the program's path shift
# the stack's alignment, and with it the count by a few 1e-4 (the copies' code paths).
cp "$probe" "$work/cost_probe"
valgrind_bin=$(command -v valgrind)
start=$SECONDS
# Counts only inside steps_in_the_gust (and what it calls): --collect-atstart=no, then collection
# toggled on at its entry and off at its exit.
if ! (cd "$work" && env -i "$valgrind_bin" --tool=callgrind --collect-atstart=no \
    --toggle-collect='*cost_probe*steps_in_the_gust*' --callgrind-out-file=callgrind.out \
    ./cost_probe "$steps" >stdout 2>stderr); then
    cat "$work/stdout" "$work/stderr" >&2
    echo "cost-guard: the probe failed under valgrind" >&2
    exit 1
fi
run_s=$((SECONDS - start))
total=$(sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$work/callgrind.out")
if [ -z "$total" ] || [ "$total" -eq 0 ]; then
    cat "$work/stderr" >&2
    echo "cost-guard: callgrind counted nothing in steps_in_the_gust (was the function renamed or inlined?)" >&2
    exit 1
fi
per_step=$((total / steps))
rustc_version=$(rustc --version)
valgrind_version=$(valgrind --version)
cat "$work/stdout"
echo "cost-guard: $per_step instructions per coupled step ($total in $steps steps;" \
    "build ${build_s} s, callgrind ${run_s} s)"

if $update; then
    commit=$(git rev-parse --short HEAD 2>/dev/null || echo "(none)")
    cat >"$baseline" <<EOF
# Instructions per coupled step of the pilot study in the gust: valgrind's callgrind (Ir) over
# $steps steps from the gust's onset of the built-in scenario's first condition
# (examples/cost_probe.rs), release profile. Checked by scripts/cost-guard.sh in CI (fails when
# a step costs more than $max_growth_pct % more); rewritten by \`scripts/cost-guard.sh --update\`.
# Made on $(date -u +%Y-%m-%d) on top of commit $commit with $valgrind_version and the toolchain
# below (another toolchain moves the count by a few per cent).
instructions_per_step = $per_step
rustc = "$rustc_version"
EOF
    echo "cost-guard: wrote $baseline"
    exit 0
fi

if [ ! -f "$baseline" ]; then
    echo "cost-guard: no $baseline (scripts/cost-guard.sh --update writes it)" >&2
    exit 1
fi
base=$(sed -n 's/^instructions_per_step = *\([0-9]*\).*/\1/p' "$baseline")
base_rustc=$(sed -n 's/^rustc = "\(.*\)"/\1/p' "$baseline")
if [ -z "$base" ]; then
    echo "cost-guard: no 'instructions_per_step = N' line in $baseline" >&2
    exit 1
fi
if [ "$base_rustc" != "$rustc_version" ]; then
    echo "cost-guard: note: the baseline was made with $base_rustc, this is $rustc_version"
fi
ratio=$(awk -v a="$per_step" -v b="$base" 'BEGIN { printf "%.3f", a / b }')
echo "cost-guard: $ratio of the baseline ($base per step, $baseline)"
if [ $((per_step * 100)) -gt $((base * (100 + max_growth_pct))) ]; then
    echo "cost-guard: FAILED: a coupled step costs more than $max_growth_pct % more instructions than the baseline" >&2
    echo "cost-guard: (if that is intended, scripts/cost-guard.sh --update rewrites the baseline)" >&2
    exit 1
fi
if [ $((per_step * 100)) -lt $((base * (100 - max_growth_pct))) ]; then
    echo "cost-guard: note: more than $max_growth_pct % cheaper than the baseline;" \
        "scripts/cost-guard.sh --update keeps the gain guarded"
fi
