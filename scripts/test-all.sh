#!/usr/bin/env bash
# The whole test suite — the README's test command. It first installs what is missing
# (scripts/install-tools.sh; NO_INSTALL=1 skips that), so it works on a fresh machine.
#
#   scripts/test-all.sh            # all steps, in order, stopping at the first failure
#   scripts/test-all.sh web        # only the named steps (any of the names below)
#   KEEP_GOING=1 scripts/test-all.sh   # run the later steps after a failure too
#
# Steps: fmt, clippy, core-deps, test, native, web. Everything is built with --release, once:
# `cargo test --release` builds the native release artifacts that `cargo build --release` and the
# Xvfb smoke test then reuse; trunk's wasm32 release build (target/wasm32-unknown-unknown) is the
# only other build. Screenshots of the e2e tests go to $SCREENSHOT_DIR (default target/e2e).
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"

# wasm-opt 132 from npm (binaryen@132, see docs/web.md) and trunk's offline mode.
export PATH="$repo/.tools/node_modules/.bin:${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"
export TRUNK_SKIP_VERSION_CHECK=true
export SCREENSHOT_DIR="${SCREENSHOT_DIR:-$repo/target/e2e}"
target_dir="${CARGO_TARGET_DIR:-target}"

ALL_STEPS=(fmt clippy core-deps test native web)
UI_CRATES='^(egui|eframe|wgpu|winit|web-sys|wasm-bindgen)([-_][A-Za-z0-9_-]*)?$'

step_fmt() {
    # Lists the files that need formatting (the diffs can be thousands of lines).
    if ! cargo fmt --all -- --check --files-with-diff; then
        echo "these files are not rustfmt-formatted: run \`cargo fmt --all\`" >&2
        return 1
    fi
}

step_clippy() {
    cargo clippy --release --all-targets -- -D warnings
}

step_core_deps() {
    # Neither the simulation core (the rkhs-mrac-sim crate) nor the headless CLI build (the app
    # crate without default features) may pull in any UI crate.
    local target tree offenders
    for target in "-p rkhs-mrac-sim" "-p rkhs-mrac --no-default-features"; do
        # shellcheck disable=SC2086 # the target is two or three words on purpose
        tree="$(cargo tree $target -e normal --prefix none)"
        offenders="$(awk '{print $1}' <<<"$tree" | grep -E "$UI_CRATES" | sort -u || true)"
        if [[ -n "$offenders" ]]; then
            echo "cargo tree $target depends on UI crates:" >&2
            sed 's/^/  /' <<<"$offenders" >&2
            return 1
        fi
        echo "cargo tree $target: $(awk '{print $1}' <<<"$tree" | sort -u | wc -l) crates, none of them a UI crate"
    done
}

step_test() {
    cargo test --release
}

step_native() {
    cargo build --release
    tests/e2e/native_smoke.sh "$target_dir/release/rkhs-mrac"
}

step_web() {
    # Where the browser test drags: the "Position" 3D view (orbit camera) in the current layout of
    # src/ui (top of the central panel, left half). The canvas centre is on a time plot that
    # scrolls by itself while the simulation runs, so a drag there proves nothing.
    export DRAG_AT="${DRAG_AT:-0.43,0.30}"
    # (no anyhow backtrace of trunk's own on a compile error: the cargo message is what matters)
    RUST_LIB_BACKTRACE=0 trunk build --release
    check_web_size dist
    tests/e2e/browser.sh dist
}

# The web bundle's limits (issue 11): the wasm as served, and gzipped (gzip -9, as a static host
# would compress it). docs/web.md says what makes up the size and what was cut.
WASM_MAX_BYTES=5000000
WASM_MAX_GZIP_BYTES=2000000

check_web_size() {
    local dir="$1" wasm bytes gzip_bytes
    wasm="$(find "$dir" -maxdepth 1 -name '*_bg.wasm' -print -quit)"
    [[ -n "$wasm" ]] || { echo "no *_bg.wasm in $dir" >&2; return 1; }
    bytes="$(stat -c %s "$wasm")"
    gzip_bytes="$(gzip -9 -c "$wasm" | wc -c)"
    awk -v f="$(basename "$wasm")" -v b="$bytes" -v g="$gzip_bytes" -v mb="$WASM_MAX_BYTES" -v mg="$WASM_MAX_GZIP_BYTES" 'BEGIN {
        printf "web bundle %s: %.2f MB (limit %.2f MB), gzipped %.2f MB (limit %.2f MB)\n", f, b / 1e6, mb / 1e6, g / 1e6, mg / 1e6
    }'
    if ((bytes > WASM_MAX_BYTES || gzip_bytes > WASM_MAX_GZIP_BYTES)); then
        echo "the web bundle is over its size limit: $bytes bytes (max $WASM_MAX_BYTES), gzipped $gzip_bytes (max $WASM_MAX_GZIP_BYTES); see docs/web.md" >&2
        return 1
    fi
}

describe() {
    case "$1" in
        fmt) echo "cargo fmt --all -- --check" ;;
        clippy) echo "cargo clippy --release --all-targets -- -D warnings" ;;
        core-deps) echo "cargo tree of rkhs-mrac-sim and of the headless CLI: no UI crate" ;;
        test) echo "cargo test --release" ;;
        native) echo "cargo build --release + tests/e2e/native_smoke.sh (Xvfb, lavapipe)" ;;
        web) echo "trunk build --release + wasm size limits + tests/e2e/browser.sh dist (headless Chromium)" ;;
    esac
}

# Checks that the tools a step needs are there, so a missing one fails in seconds, not after a build.
preflight() {
    local missing=() s
    have() { command -v "$1" >/dev/null 2>&1; }
    have cargo || missing+=("cargo")
    for s in "$@"; do
        case "$s" in
            fmt) cargo fmt --version >/dev/null 2>&1 || missing+=("rustfmt (rustup component add rustfmt)") ;;
            clippy) cargo clippy --version >/dev/null 2>&1 || missing+=("clippy (rustup component add clippy)") ;;
            native)
                have Xvfb || missing+=("Xvfb (apt: xvfb)")
                have import && have identify || missing+=("import/identify (apt: imagemagick)")
                ;;
            web)
                [[ "$(trunk --version 2>/dev/null)" == "trunk 0.21.14" ]] || missing+=("trunk 0.21.14")
                [[ "$(wasm-bindgen --version 2>/dev/null)" == "wasm-bindgen 0.2.130" ]] ||
                    missing+=("wasm-bindgen 0.2.130 (cargo install wasm-bindgen-cli --version 0.2.130)")
                [[ "$(wasm-opt --version 2>/dev/null)" == *"version 132"* ]] ||
                    missing+=("wasm-opt 132 (npm i --prefix .tools binaryen@132)")
                grep -qx wasm32-unknown-unknown <<<"$(rustup target list --installed 2>/dev/null)" ||
                    missing+=("the wasm32-unknown-unknown target")
                have node || missing+=("node")
                [[ -d tests/browser/node_modules/playwright-core ]] ||
                    missing+=("tests/browser/node_modules (npm ci --prefix tests/browser)")
                [[ -x "${CHROMIUM:-/usr/bin/chromium}" ]] || missing+=("chromium (apt: chromium)")
                have python3 || missing+=("python3")
                ;;
            fmt | clippy | core-deps | test) ;;
            *) echo "test-all.sh: unknown step '$s' (steps: ${ALL_STEPS[*]})" >&2; exit 2 ;;
        esac
    done
    if ((${#missing[@]} > 0)); then
        echo "test-all.sh: missing tools — run scripts/install-tools.sh or install:" >&2
        printf '  - %s\n' "${missing[@]}" >&2
        exit 2
    fi
}

fmt_duration() {
    printf '%dm%02ds' $(($1 / 60)) $(($1 % 60))
}

steps=("$@")
((${#steps[@]} > 0)) || steps=("${ALL_STEPS[@]}")
[[ "${NO_INSTALL:-0}" == 1 ]] || scripts/install-tools.sh
preflight "${steps[@]}"

passed=0
failed=0
summary=()
total_start=$SECONDS
n=${#steps[@]}
i=0
for s in "${steps[@]}"; do
    i=$((i + 1))
    echo
    echo "==> [$i/$n] $s: $(describe "$s")"
    start=$SECONDS
    set +e
    (
        set -euo pipefail
        "step_${s//-/_}"
    )
    status=$?
    set -e
    took=$((SECONDS - start))
    if ((status == 0)); then
        passed=$((passed + 1))
        summary+=("$(printf '  %-10s ok      %s' "$s" "$(fmt_duration "$took")")")
        echo "<== [$i/$n] $s: ok in $(fmt_duration "$took")"
    else
        failed=$((failed + 1))
        summary+=("$(printf '  %-10s FAILED  %s (status %d)' "$s" "$(fmt_duration "$took")" "$status")")
        echo "<== [$i/$n] $s: FAILED (status $status) after $(fmt_duration "$took")" >&2
        [[ "${KEEP_GOING:-0}" == 1 ]] || break
    fi
done

echo
echo "test-all.sh summary (total $(fmt_duration $((SECONDS - total_start)))):"
printf '%s\n' "${summary[@]}"
skipped=$((n - passed - failed))
((skipped == 0)) || echo "  ($skipped later step(s) not run after the failure; KEEP_GOING=1 runs them)"
echo "steps: $passed passed, $failed failed"
((failed == 0))
