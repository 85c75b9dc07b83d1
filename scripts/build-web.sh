#!/usr/bin/env bash
# The page's wasm: cargo build → wasm-split → wasm-bindgen → wasm-opt.
#
# Trunk runs this as its post_build hook (Trunk.toml) and serves what it
# writes into the staging directory's pkg/: the designer's module
# (dea-web_bg.wasm, loaded by index.html) and one chunk for each panel's
# `#[lazy]` builder (src/ui/mod.rs), fetched when the panel is built.
# wasm-split moves into a chunk all the code only that panel reaches, so
# the first download is the designer alone (docs/benchmarks.md, Bundle).
# Trunk's own rust pipeline has no step between cargo and wasm-bindgen,
# where the split must run, so the page's wasm is built here.
#
#   TRUNK_PROFILE   release: the wasm-release profile and wasm-opt -Oz
#                   (npm binaryen 132, tests/e2e/node_modules); else dev
#   DEA_FEATURES    cargo features, e.g. example-effect
#   TRUNK_STAGING_DIR  where trunk stages dist/ (default: dist)
#
# By hand: TRUNK_PROFILE=release bash scripts/build-web.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
stage=${TRUNK_STAGING_DIR:-$root/dist}
out="$stage/pkg"
target_dir=${CARGO_TARGET_DIR:-$root/target}

if [ "${TRUNK_PROFILE:-debug}" = release ]; then
  profile=wasm-release
else
  profile=dev
fi
features=()
[ -n "${DEA_FEATURES:-}" ] && features=(--features "$DEA_FEATURES")

# The split reads the linker's relocations (.cargo/config.toml passes
# --emit-relocs for wasm32).
cargo build --profile "$profile" --target wasm32-unknown-unknown --bin dea-web "${features[@]}"
dir=$([ "$profile" = dev ] && echo debug || echo "$profile")
wasm="$target_dir/wasm32-unknown-unknown/$dir/dea-web.wasm"

rm -rf "$out"
mkdir -p "$out"
# The chunks and their loader (__wasm_split.js, which imports initSync
# from ./dea-web.js), and the designer's module for wasm-bindgen. The
# chunks link to the designer's function table, so wasm-bindgen must keep
# the linker's exports (__indirect_function_table among them).
wasm-split-cli --target web --out-name dea-web "$wasm" "$out"
wasm-bindgen --target web --no-typescript --keep-lld-exports --out-dir "$out" --out-name dea-web "$out/dea-web.wasm"
rm "$out/dea-web.wasm"

if [ "$profile" = wasm-release ]; then
  wasm_opt=${WASM_OPT:-$root/tests/e2e/node_modules/.bin/wasm-opt}
  # Pinned: Debian's binaryen 108 silently breaks the app
  # (../shared/TOOLCHAIN.md); scripts/setup.sh installs npm's 132.
  case "$("$wasm_opt" --version)" in
    *version_132*) ;;
    *) echo "build-web: $wasm_opt is not binaryen 132 (run scripts/setup.sh)" >&2; exit 1 ;;
  esac
  # The designer's module and each chunk (a chunk's imports and exports,
  # by which it links to the designer's, are kept by wasm-opt).
  for f in "$out"/*.wasm; do
    "$wasm_opt" -Oz "$f" -o "$f" 2> >(grep -v 'unknown name subsection' >&2)
  done
fi
