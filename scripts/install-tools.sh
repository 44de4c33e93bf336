#!/usr/bin/env bash
# Installs what the test suite needs and is missing — and only that — on a machine that has the
# Rust toolchain (rustup, cargo), node/npm and python3 (a fresh CI machine): Debian packages for
# software rendering and the browser, the wasm32 target, trunk and wasm-bindgen-cli from crates.io,
# wasm-opt 132 and the browser test's packages from npm. A second run finds everything and takes
# seconds. Called by scripts/test-all.sh (the README's test command) and by .ci/run.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"

cargo_bin="${CARGO_HOME:-$HOME/.cargo}/bin"
export PATH="$repo/.tools/node_modules/.bin:$cargo_bin:$PATH"
export DEBIAN_FRONTEND=noninteractive

ci_start=$SECONDS
timed() { # timed LABEL COMMAND... — runs COMMAND, prints how long it took
    local label="$1" start=$SECONDS
    shift
    echo "==> install: $label"
    "$@"
    echo "<== install: $label done in $((SECONDS - start)) s"
}

sudo_cmd=()
if [[ $EUID -ne 0 ]]; then
    command -v sudo >/dev/null && sudo_cmd=(sudo -E) || { echo "install-tools.sh: not root and no sudo" >&2; exit 1; }
fi

# 1. Debian packages: software rendering (Xvfb + lavapipe/llvmpipe), screenshots, the browser,
#    GNU parallel (tests/cluster.rs runs sweep shards with it, as docs/cluster.md does).
apt_packages=(xvfb mesa-vulkan-drivers libvulkan1 libgl1-mesa-dri libegl1 libxkbcommon-x11-0 x11-apps parallel
    imagemagick chromium)
apt_missing=()
for p in "${apt_packages[@]}"; do
    dpkg -s "$p" >/dev/null 2>&1 || apt_missing+=("$p")
done
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
    apt_missing+=(nodejs npm) # the machine normally has node 20 + npm 11; Debian's is the fallback
fi
if ((${#apt_missing[@]} > 0)); then
    apt_install() {
        "${sudo_cmd[@]}" apt-get update -qq
        "${sudo_cmd[@]}" apt-get install -y -qq -o Dpkg::Use-Pty=0 "${apt_missing[@]}" >/dev/null
    }
    timed "apt-get install ${apt_missing[*]}" apt_install
else
    echo "==> install: Debian packages already installed"
fi

# 2. Rust: components and the wasm32 target.
installed_components="$(rustup component list --installed 2>/dev/null || true)"
for component in rustfmt clippy; do
    grep -q "^$component" <<<"$installed_components" ||
        timed "rustup component add $component" rustup component add "$component"
done
installed_targets="$(rustup target list --installed)"
if ! grep -qx wasm32-unknown-unknown <<<"$installed_targets"; then
    timed "rustup target add wasm32-unknown-unknown" rustup target add wasm32-unknown-unknown
else
    echo "==> install: wasm32-unknown-unknown already installed"
fi

# 3. trunk and wasm-bindgen-cli from crates.io, with a faster-to-compile release profile.
fast_profile=(env CARGO_PROFILE_RELEASE_LTO=false CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16
    CARGO_PROFILE_RELEASE_OPT_LEVEL=1)
if [[ "$(trunk --version 2>/dev/null)" != "trunk 0.21.14" ]]; then
    timed "cargo install trunk 0.21.14" \
        "${fast_profile[@]}" cargo install trunk --version 0.21.14 --locked --force
else
    echo "==> install: trunk 0.21.14 already installed"
fi
if [[ "$(wasm-bindgen --version 2>/dev/null)" != "wasm-bindgen 0.2.130" ]]; then
    # NOT --locked: a dependency locked by wasm-bindgen-cli 0.2.130 is missing from the registry.
    timed "cargo install wasm-bindgen-cli 0.2.130" \
        "${fast_profile[@]}" cargo install wasm-bindgen-cli --version 0.2.130 --force
else
    echo "==> install: wasm-bindgen 0.2.130 already installed"
fi

# 4. wasm-opt 132 (npm binaryen@132 into .tools/; Debian's binaryen 108 breaks the wasm).
wasm_opt_version="$("$repo/.tools/node_modules/.bin/wasm-opt" --version 2>/dev/null || true)"
if [[ "$wasm_opt_version" != *"version 132"* ]]; then
    timed "npm binaryen@132 into .tools" \
        npm install --prefix "$repo/.tools" --no-audit --no-fund --loglevel=error binaryen@132
else
    echo "==> install: wasm-opt 132 already in .tools"
fi

# 5. The browser test's packages (playwright-core without a browser download, pngjs), unless they
#    were installed from this very lock file.
lock="$repo/tests/browser/package-lock.json"
stamp="$repo/tests/browser/node_modules/.installed-from-package-lock.json"
if ! cmp -s "$lock" "$stamp" 2>/dev/null; then
    timed "npm ci in tests/browser" \
        npm ci --prefix "$repo/tests/browser" --no-audit --no-fund --loglevel=error
    cp "$lock" "$stamp"
else
    echo "==> install: tests/browser/node_modules match package-lock.json"
fi

echo "==> install: all done in $((SECONDS - ci_start)) s"

