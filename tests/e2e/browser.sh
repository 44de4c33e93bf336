#!/usr/bin/env bash
# Browser end-to-end test of the web build: serves DIST on 127.0.0.1 (a free port) and runs
# tests/browser/browser_test.mjs (Playwright + headless Debian Chromium) against it.
#
#   tests/e2e/browser.sh [DIST]        # default: dist (from `trunk build --release`)
#
# Needs: python3, node, `npm ci` done in tests/browser, /usr/bin/chromium (or $CHROMIUM).
# Screenshots go to $SCREENSHOT_DIR (default target/e2e/); the test's other knobs (DRAG_AT, ...)
# are passed through from the environment — see the header of browser_test.mjs.
# Builds and installs nothing. The server is always stopped.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
dist="${1:-dist}"

fail() {
    echo "browser.sh: FAILED: $*" >&2
    exit 1
}

[[ -f "$dist/index.html" ]] || fail "$dist/index.html does not exist (run \`trunk build --release\` first)"
compgen -G "$dist/*.wasm" >/dev/null || fail "$dist has no .wasm file (incomplete trunk build?)"
[[ -d "$repo/tests/browser/node_modules/playwright-core" ]] ||
    fail "tests/browser/node_modules is missing: run \`npm ci --prefix tests/browser\` (or .ci/run)"
command -v node >/dev/null || fail "node is not installed"
command -v python3 >/dev/null || fail "python3 is not installed"

export SCREENSHOT_DIR="${SCREENSHOT_DIR:-target/e2e}"
mkdir -p "$SCREENSHOT_DIR"

work="$(mktemp -d)"
server_pid=""
cleanup() {
    if [[ -n "$server_pid" ]] && kill -0 "$server_pid" 2>/dev/null; then
        kill "$server_pid" 2>/dev/null || true
        wait "$server_pid" 2>/dev/null || true
    fi
    rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

SERVE_QUIET="${SERVE_QUIET:-1}" python3 "$repo/tests/e2e/serve.py" "$dist" "$work/port" \
    2>"$work/server.log" &
server_pid=$!

for _ in $(seq 1 100); do
    [[ -s "$work/port" ]] && break
    kill -0 "$server_pid" 2>/dev/null || { cat "$work/server.log" >&2; fail "the static server exited"; }
    sleep 0.1
done
[[ -s "$work/port" ]] || { cat "$work/server.log" >&2; fail "the static server did not start within 10 s"; }
port="$(cat "$work/port")"
url="http://127.0.0.1:$port/"
echo "browser.sh: serving $dist at $url"

status=0
node "$repo/tests/browser/browser_test.mjs" "$url" || status=$?
if [[ $status -ne 0 ]]; then
    echo "browser.sh: static server log (last 30 lines):" >&2
    tail -n 30 "$work/server.log" >&2 || true
    fail "the browser test exited with status $status (screenshots in $SCREENSHOT_DIR)"
fi
echo "browser.sh: passed (screenshots in $SCREENSHOT_DIR)"
