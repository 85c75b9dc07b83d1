#!/usr/bin/env bash
# The browser test of the example effect (root_spring, behind the cargo
# feature example-effect): builds the page with the feature into
# dist-example/ (dist/ keeps the default build the main suite tests) and
# runs example_effect.test.mjs against it, served by harness.mjs as
# run.sh's tests are (DIST_DIR points it at the other build).
# Usage: tests/e2e/run_example.sh             (from anywhere)
#        SKIP_BUILD=1 tests/e2e/run_example.sh   (reuse dist-example/)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
# The node packages, as run.sh installs them (wasm-opt included).
if [[ ! -x "$here/node_modules/.bin/wasm-opt" || ! -d "$here/node_modules/playwright-core" \
      || "$here/package-lock.json" -nt "$here/node_modules" ]]; then
  (cd "$here" && npm ci --no-audit --no-fund)
fi
export PATH="$here/node_modules/.bin:$PATH"
cd "$root"
if [[ "${SKIP_BUILD:-0}" != 1 ]]; then
  trunk build --release --offline --features example-effect --dist dist-example
fi
cd "$here"
DIST_DIR="$root/dist-example" node --test --test-concurrency=1 example_effect.test.mjs
