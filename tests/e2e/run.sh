#!/usr/bin/env bash
# Builds the app (release, offline, through wasm-opt -Oz) and runs the
# browser tests in headless chromium against that optimised build. The
# tests serve dist/ themselves on a free loopback port.
# Usage: tests/e2e/run.sh            (from anywhere)
#        SKIP_BUILD=1 tests/e2e/run.sh   (reuse dist/)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
# The node packages first: they include the wasm-opt trunk runs (npm
# binaryen, pinned in package.json; Debian's binaryen breaks the app, see
# ../shared/TOOLCHAIN.md), so its node_modules/.bin goes first on PATH.
if [[ ! -x "$here/node_modules/.bin/wasm-opt" || ! -d "$here/node_modules/playwright-core" \
      || "$here/package-lock.json" -nt "$here/node_modules" ]]; then
  (cd "$here" && npm ci --no-audit --no-fund)
fi
export PATH="$here/node_modules/.bin:$PATH"
cd "$root"
if [[ "${SKIP_BUILD:-0}" != 1 ]]; then
  trunk build --release --offline
  # The CLI, for the test that compares its θ with the page's.
  cargo build --release --bin dea
fi
cd "$here"
node --test --test-concurrency=1 app.test.mjs link.test.mjs issue12.test.mjs scenes.test.mjs materials.test.mjs accuracy.test.mjs tools.test.mjs fit_ab.test.mjs map.test.mjs theta_p.test.mjs newuser.test.mjs truth.test.mjs truth2.test.mjs truth3.test.mjs truth3b.test.mjs truth4.test.mjs dynamics.test.mjs
