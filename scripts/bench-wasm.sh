#!/usr/bin/env bash
# wasm vs native speed of the simulation core, in one run on one machine.
#
#   scripts/bench-wasm.sh [REPS]        # REPS repetitions per scenario and side (default 7)
#
# Builds the headless CLI (`--no-default-features`) natively and for wasm32-wasip1, then runs
# each scenario of benches/scenarios/ with `rkhs-mrac run`, natively and under node's built-in
# WASI (scripts/wasi-run.mjs), alternating the sides REPS times, and prints per scenario the
# median normalized run time of each side and the ratios to native. Both numbers are the CLI's own
# `metrics.normalized_run_time` (wall time of the integration loop / simulated time; set-up and
# diagnostics are not timed), so both sides time the same loop. The results of the two sides are
# compared too (steady-state error; they differ only in libm's last digits).
#
# Two wasm columns, both with node's default tiering (Liftoff first, TurboFan for hot functions
# later, in the background):
#   wasm       a fresh node process: a 40 s run lasts only 50–200 ms of wall time, much of it
#              before V8 has moved the hot functions to TurboFan — what the first second of a
#              page feels like;
#   wasm-warm  the same run once more in the same process, on a fresh instance of the same
#              compiled module (`wasi-run.mjs --warm 1`): V8 keeps the tiered-up code, so this is
#              the code a page runs for the minutes it is open. **The target of issue 11
#              (wasm/native ≤ 1.25) is judged on this column** (`warm/native`).
#
# Environment:
#   WASM_PROFILE    cargo profile of the wasm build (default `release`; `web` is the page's)
#   NATIVE_PROFILE  cargo profile of the native build (default `release`)
#   WASM_OPT        wasm-opt flags to run on the wasm first, e.g. `-O3` (default: none; wasm-opt
#                   132 from .tools/node_modules/.bin, as the web build uses)
#   SCENARIOS       scenario files to run (default: the three of benches/scenarios/, below)
#
# The native build goes to target/<host triple>/ (an explicit --target), so it leaves the app
# binary in target/release/ alone; the wasm build to target/wasm32-wasip1/. Rust flags of the wasm
# targets (+simd128) come from .cargo/config.toml.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"

reps="${1:-7}"
[[ "$reps" =~ ^[1-9][0-9]*$ ]] || { echo "bench-wasm.sh: REPS must be a positive integer, got '$reps'" >&2; exit 2; }
wasm_profile="${WASM_PROFILE:-release}"
native_profile="${NATIVE_PROFILE:-release}"
# sine__rkhs_cube at d = 0.2 (= scenarios/sine__rkhs_cube.json) and d = 0.02, and the N = 343 cube
# of benches/speed.rs (n = 7 at spacing 0.8/6, ℓ = 2 × spacing, d = 0.02).
scenarios=(benches/scenarios/sine__rkhs_cube__d0.2.json benches/scenarios/sine__rkhs_cube__d0.02.json
    benches/scenarios/sine__rkhs_cube343__tied__d0.02.json)
[[ -z "${SCENARIOS:-}" ]] || read -r -a scenarios <<<"$SCENARIOS"

command -v node >/dev/null || { echo "bench-wasm.sh: needs node (≥ 20, for node:wasi)" >&2; exit 2; }
if ! rustup target list --installed | grep -qx wasm32-wasip1; then
    echo "==> rustup target add wasm32-wasip1"
    rustup target add wasm32-wasip1
fi
host="$(rustc -vV | sed -n 's/^host: //p')"

# `cargo build --profile release` puts its output in .../release, any other profile in .../<name>.
profile_dir() { [[ "$1" == dev ]] && echo debug || echo "$1"; }
target_dir="${CARGO_TARGET_DIR:-target}"
native="$target_dir/$host/$(profile_dir "$native_profile")/rkhs-mrac"
wasm="$target_dir/wasm32-wasip1/$(profile_dir "$wasm_profile")/rkhs-mrac.wasm"

echo "==> building the headless CLI: native ($host, profile $native_profile) and wasm32-wasip1 (profile $wasm_profile)"
start=$SECONDS
cargo build --quiet --no-default-features --bin rkhs-mrac --profile "$native_profile" --target "$host"
echo "    native: $((SECONDS - start)) s"
start=$SECONDS
cargo build --quiet --no-default-features --bin rkhs-mrac --profile "$wasm_profile" --target wasm32-wasip1
echo "    wasm:   $((SECONDS - start)) s, $(stat -c %s "$wasm") bytes"
if [[ -n "${WASM_OPT:-}" ]]; then
    start=$SECONDS
    read -r -a wasm_opt_flags <<<"$WASM_OPT"
    "$repo/.tools/node_modules/.bin/wasm-opt" "${wasm_opt_flags[@]}" "$wasm" -o "$wasm.opt.wasm"
    wasm="$wasm.opt.wasm"
    echo "    wasm-opt ${WASM_OPT}: $((SECONDS - start)) s, $(stat -c %s "$wasm") bytes"
fi

# metrics.normalized_run_time and metrics.steady_state_error of a result JSON on stdin.
metrics() {
    node -e '
        let s = ""; process.stdin.on("data", d => s += d).on("end", () => {
            const m = JSON.parse(s).metrics;
            if (!m.finite) { console.error("the run diverged"); process.exit(1); }
            console.log(m.normalized_run_time, m.steady_state_error);
        });'
}
median() { sort -g | awk '{ x[NR] = $1 } END { print (NR % 2) ? x[(NR + 1) / 2] : (x[NR / 2] + x[NR / 2 + 1]) / 2 }'; }

echo "==> $reps repetitions per scenario and side, alternating; node $(node --version), $(rustc --version | cut -d' ' -f1-2)"
echo "    wasm = a fresh node process (default tiering: Liftoff first, TurboFan later); wasm-warm ="
echo "    the same run again in that process, on the tiered-up module (what an open page runs; the"
echo "    ≤ 1.25 target is judged on warm/native). Medians of normalized run time."
echo
printf '%-32s %10s %10s %10s %12s %12s %13s\n' scenario native wasm wasm-warm wasm/native warm/native "|Δ sse|/sse"
for file in "${scenarios[@]}"; do
    abs="$(cd "$(dirname "$file")" && pwd)/$(basename "$file")"
    dir="$(dirname "$abs")"
    name="$(node -p 'JSON.parse(require("fs").readFileSync(process.argv[1], "utf8")).name' "$abs")"
    native_times=() wasm_times=() warm_times=() native_sse="" wasm_sse=""
    for ((i = 0; i < reps; i++)); do
        read -r t native_sse < <("$native" run "$abs" | metrics)
        native_times+=("$t")
        read -r t wasm_sse < <(node scripts/wasi-run.mjs --dir "$dir" "$wasm" run "$abs" | metrics)
        wasm_times+=("$t")
        read -r t _ < <(node scripts/wasi-run.mjs --warm 1 --dir "$dir" "$wasm" run "$abs" | metrics)
        warm_times+=("$t")
    done
    awk -v name="$name" -v n="$(printf '%s\n' "${native_times[@]}" | median)" \
        -v w="$(printf '%s\n' "${wasm_times[@]}" | median)" -v warm="$(printf '%s\n' "${warm_times[@]}" | median)" \
        -v sn="$native_sse" -v sw="$wasm_sse" 'BEGIN {
        d = sn - sw; if (d < 0) d = -d
        printf "%-32s %10.3e %10.3e %10.3e %12.2f %12.2f %13.1e\n", name, n, w, warm, w / n, warm / n, d / sn
    }'
done
echo "(load average at the end: $(cut -d' ' -f1-3 /proc/loadavg); above ~1 the other processes on the machine disturb the numbers)"
