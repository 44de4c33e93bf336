#!/usr/bin/env bash
# Native smoke test of the visualiser: runs the binary with no arguments (= the desktop app) in a
# private Xvfb display on software Vulkan (lavapipe), waits until a screenshot of the screen is
# non-blank, and saves it.
#
#   tests/e2e/native_smoke.sh [BINARY]       # default: target/release/rkhs-mrac
#
# Builds nothing. Needs Xvfb (xvfb), import/identify (imagemagick), mesa-vulkan-drivers.
# Environment (optional): SCREENSHOT_DIR (default target/e2e), SMOKE_TIMEOUT (s, default 120),
# SMOKE_MIN_COLOURS (unique colours of a non-blank screen, default 8), WGPU_BACKEND (default vulkan).
# Always stops the app and Xvfb.
set -euo pipefail

bin="${1:-target/release/rkhs-mrac}"
screenshot_dir="${SCREENSHOT_DIR:-target/e2e}"
timeout_s="${SMOKE_TIMEOUT:-120}"
min_colours="${SMOKE_MIN_COLOURS:-8}"
settle_s=2

fail() {
    echo "native_smoke.sh: FAILED: $*" >&2
    exit 1
}

[[ -x "$bin" ]] || fail "$bin is not an executable (build it first: cargo build --release)"
for tool in Xvfb import identify; do
    command -v "$tool" >/dev/null || fail "$tool is not installed (apt-get install xvfb imagemagick)"
done
mkdir -p "$screenshot_dir"

work="$(mktemp -d)"
xvfb_pid=""
app_pid=""

stop() { # stop PID: TERM, then KILL after 5 s
    local pid="$1"
    [[ -n "$pid" ]] || return 0
    kill -0 "$pid" 2>/dev/null || { wait "$pid" 2>/dev/null || true; return 0; }
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 1 50); do
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.1
    done
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
}
cleanup() {
    stop "$app_pid"
    stop "$xvfb_pid"
    rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

show_app_output() {
    echo "---- app stderr (last 60 lines) ----" >&2
    tail -n 60 "$work/app.err" >&2 || true
    echo "---- app stdout (last 20 lines) ----" >&2
    tail -n 20 "$work/app.out" >&2 || true
    echo "------------------------------------" >&2
}

# Xvfb picks a free display itself and writes its number to fd 3.
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp -br -noreset \
    3>"$work/display" >"$work/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 1 100); do
    [[ -s "$work/display" ]] && break
    kill -0 "$xvfb_pid" 2>/dev/null || { cat "$work/xvfb.log" >&2; fail "Xvfb exited at start"; }
    sleep 0.1
done
[[ -s "$work/display" ]] || { cat "$work/xvfb.log" >&2; fail "Xvfb did not start within 10 s"; }
display=":$(tr -d '[:space:]' <"$work/display")"
echo "native_smoke.sh: Xvfb on display $display"

mkdir -p "$work/xdg-runtime" "$work/data" "$work/config" "$work/cache"
chmod 700 "$work/xdg-runtime"
env -u WAYLAND_DISPLAY \
    DISPLAY="$display" \
    WGPU_BACKEND="${WGPU_BACKEND:-vulkan}" \
    XDG_RUNTIME_DIR="$work/xdg-runtime" \
    XDG_DATA_HOME="$work/data" \
    XDG_CONFIG_HOME="$work/config" \
    XDG_CACHE_HOME="$work/cache" \
    "$bin" >"$work/app.out" 2>"$work/app.err" </dev/null &
app_pid=$!
echo "native_smoke.sh: started $bin (pid $app_pid)"

screenshot() { # screenshot FILE -> prints the number of unique colours (0 on failure)
    if DISPLAY="$display" import -window root "png:$1" 2>>"$work/import.log"; then
        identify -format '%k' "$1" 2>>"$work/import.log" || echo 0
    else
        echo 0
    fi
}

start=$SECONDS
colours=0
while (( SECONDS - start < timeout_s )); do
    if ! kill -0 "$app_pid" 2>/dev/null; then
        status=0
        wait "$app_pid" || status=$?
        app_pid=""
        show_app_output
        fail "the app exited with status $status before showing a window"
    fi
    colours="$(screenshot "$work/shot.png")"
    if (( colours >= min_colours )); then
        break
    fi
    sleep 1
done
if (( colours < min_colours )); then
    show_app_output
    cp "$work/shot.png" "$screenshot_dir/native-timeout.png" 2>/dev/null || true
    fail "the screen stayed blank ($colours unique colours < $min_colours) for ${timeout_s} s"
fi
echo "native_smoke.sh: first non-blank frame after $((SECONDS - start)) s ($colours colours)"

# Let it settle, then the screenshot we keep; the app must still be running.
sleep "$settle_s"
kill -0 "$app_pid" 2>/dev/null || { show_app_output; fail "the app exited right after showing its window"; }
out="$screenshot_dir/native.png"
colours="$(screenshot "$out")"
(( colours >= min_colours )) || { show_app_output; fail "the screen went blank again ($colours colours)"; }
if grep -qi 'panicked' "$work/app.err"; then
    show_app_output
    fail "the app printed a panic"
fi
echo "native_smoke.sh: passed — $colours unique colours; screenshot $out"
