#!/usr/bin/env bash
# Installs what building, serving and testing need, skipping what is there:
# the wasm32 target, wasm-bindgen-cli at the version Cargo.lock pins, trunk,
# Debian's chromium + chromedriver and GNU parallel, and the browser tests'
# node packages (with npm binaryen's wasm-opt for release builds).
# Everything comes from package registries (crates.io, Debian, npm); nothing
# is downloaded from elsewhere at build time.
set -euo pipefail
cd "$(dirname "$0")/.."

say() { printf '[setup] %s\n' "$*"; }

if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  say "adding rust target wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi

# wasm-bindgen-cli must match the wasm-bindgen crate exactly.
wbg=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, ""); print; exit }' Cargo.lock)
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$wbg" ]; then
  say "installing wasm-bindgen-cli $wbg (~3 min)"
  # Not --locked: its lockfile pins a crate version the registry lacks.
  cargo install wasm-bindgen-cli --version "$wbg"
fi

trunk_version=0.21.14   # 0.22 needs a newer rustc than this machine has
if [ "$(trunk --version 2>/dev/null | awk '{print $2}')" != "$trunk_version" ]; then
  say "installing trunk $trunk_version (~10 min)"
  cargo install trunk --version "$trunk_version" --locked
fi

if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then
  say "installing chromium and chromium-driver from Debian"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium chromium-driver
fi

# GNU parallel: tests/batch.rs runs the `parallel --pipe` form of docs/cli.md.
if ! command -v parallel >/dev/null; then
  say "installing GNU parallel from Debian"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends parallel
fi

# The browser tests' node packages: playwright-core, and npm binaryen, whose
# wasm-opt trunk runs on release builds. Pinned to 132 (Trunk.toml [tools]):
# Debian's binaryen 108 silently breaks the app (../shared/TOOLCHAIN.md).
if [ -f tests/e2e/package-lock.json ]; then
  if [ ! -d tests/e2e/node_modules ] || [ ! -x tests/e2e/node_modules/.bin/wasm-opt ] \
     || [ tests/e2e/package-lock.json -nt tests/e2e/node_modules ]; then
    say "installing browser-test node packages (playwright-core, binaryen's wasm-opt)"
    (cd tests/e2e && npm ci --no-audit --no-fund)
  fi
  wasm_opt=$(tests/e2e/node_modules/.bin/wasm-opt --version)
  case "$wasm_opt" in
    *version_132*) ;;
    *) say "unexpected wasm-opt: $wasm_opt (Trunk.toml wants version_132)"; exit 1 ;;
  esac
fi
# Where trunk finds that wasm-opt. Trunk.toml builds offline, and offline
# trunk 0.21 takes a tool only from PATH, at the version [tools] names (its
# download cache, ~/.cache/trunk, is consulted only when it may download).
# So link npm's wasm-opt into the directory trunk is installed in, which is
# on PATH wherever `trunk` runs: `trunk serve --release` then needs no PATH
# prefix. The link points into this checkout; setup run from another
# checkout points it there. A wasm-opt of any other version found first on
# PATH makes trunk stop with "couldn't find the required version", never
# use it.
if [ -x tests/e2e/node_modules/.bin/wasm-opt ]; then
  npm_wasm_opt="$PWD/tests/e2e/node_modules/.bin/wasm-opt"
  link="$(dirname "$(command -v trunk)")/wasm-opt"
  if [ "$(readlink "$link" 2>/dev/null)" != "$npm_wasm_opt" ]; then
    if [ -e "$link" ] && [ ! -L "$link" ]; then
      say "$link exists and is not a link: left alone"
    else
      say "linking $link -> $npm_wasm_opt"
      ln -sfn "$npm_wasm_opt" "$link"
    fi
  fi
  case "$(wasm-opt --version 2>/dev/null)" in
    *version_132*) ;;
    *) say "warning: the wasm-opt first on PATH ($(command -v wasm-opt || echo none)) is not version 132;" \
           "put $(dirname "$link") before it on PATH, or release builds stop" ;;
  esac
fi
say "ready: $(trunk --version), wasm-bindgen $(wasm-bindgen --version | awk '{print $2}'), ${wasm_opt:-no wasm-opt}, $(chromium --version 2>/dev/null | head -1)"
