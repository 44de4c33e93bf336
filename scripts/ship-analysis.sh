#!/usr/bin/env bash
# Regenerates the Analysis tab's shipped results, assets/analysis/*.csv (README, docs/sweeps.md):
# runs every experiment's sweep file with the release CLI at the file's full horizon, then keeps
# the columns the tab shows (examples/ship_analysis.rs). Takes about half a minute on 2 cores.
#
#   scripts/ship-analysis.sh             # --jobs 1: clean run times for the run-time experiment
#   JOBS=2 scripts/ship-analysis.sh      # faster; the run times then include the contention
#
# No test runs this: tests/shipped_analysis.rs recomputes a sample of the shipped points and fails
# when they no longer equal the stored numbers — then run this script and commit the files.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
jobs="${JOBS:-1}"

cargo build --release --bin rkhs-mrac --example ship_analysis
cli="${CARGO_TARGET_DIR:-target}/release/rkhs-mrac"
tool="${CARGO_TARGET_DIR:-target}/release/examples/ship_analysis"

results="$(mktemp -d)"
trap 'rm -rf "$results"' EXIT

for file in $("$tool" list); do
    log="$results/${file%.json}.log"
    if ! "$cli" sweep "sweeps/$file" --jobs "$jobs" --force --out "$results/${file%.json}" \
        >"$log" 2>&1; then
        cat "$log" >&2
        exit 1
    fi
    echo "ran sweeps/$file"
done

cpu="$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2 | xargs || true)"
machine="$(nproc)-core $(uname -m)${cpu:+ $cpu}"
"$tool" prune --results "$results" --tool "$("$cli" --version)" --date "$(date -u +%F)" \
    --machine "$machine" --jobs "$jobs"
