#!/usr/bin/env bash
# What each panel of the page costs in the bundle (docs/benchmarks.md,
# "Bundle"): the page is built once whole, then once without each panel
# (its line taken out of App's view in src/ui/mod.rs, so LTO drops all
# the code only it reaches), and once with every optional panel out (the
# designer alone: controls, readouts, the six charts, scenes, link).
# Each build is the web profile plus wasm-opt -Oz, as trunk builds it,
# gzipped at level 9. Works on a copy of HEAD; the checkout is untouched.
#
#   bash scripts/bundle-panels.sh        # ~4 min a build on 2 cores
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
wasm_opt=${WASM_OPT:-$root/tests/e2e/node_modules/.bin/wasm-opt}
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$root/target/bundle-panels}
work=$(mktemp -d)
trap 'git -C "$root" worktree remove --force "$work/tree" >/dev/null 2>&1 || true; rm -rf "$work"' EXIT
git -C "$root" worktree add -q --detach "$work/tree" HEAD
cd "$work/tree"

# name | the App lines to take out (a grep pattern on its view lines)
variants=(
  "whole page|^$"
  "map|map::MapPanel"
  "fit|fit::FitPanel"
  "accuracy|AccuracyPanel"
  "dynamics|DynamicsPanel"
  "tools|ToolsPanel"
  "compare (A/B)|ComparePanel"
  "lessons|TeachingPanel\|WeightLesson\|StabilityLesson"
  "export|ExportPanel"
  "six charts|<Show when=scenes::shows"
  "every optional panel|map::MapPanel\|fit::FitPanel\|AccuracyPanel\|DynamicsPanel\|ToolsPanel\|ComparePanel\|TeachingPanel\|WeightLesson\|StabilityLesson\|ExportPanel"
)
printf '| Built without | wasm, raw | gzipped | the panel costs (gzipped) |\n|---|---|---|---|\n'
whole=
for v in "${variants[@]}"; do
  name=${v%%|*}
  pattern=${v#*|}
  git checkout -q src/ui/mod.rs
  # Only view lines (they start with `<`), never the imports.
  sed -i "/^ *</{/${pattern}/d}" src/ui/mod.rs
  cargo build -q --profile wasm-release --target wasm32-unknown-unknown --bin dea-web 2>"$work/err" ||
    { cat "$work/err" >&2; exit 1; }
  wasm-bindgen --target web --out-dir "$work/out" \
    "$CARGO_TARGET_DIR/wasm32-unknown-unknown/wasm-release/dea-web.wasm"
  "$wasm_opt" -Oz "$work/out/dea-web_bg.wasm" -o "$work/out/opt.wasm"
  raw=$(wc -c <"$work/out/opt.wasm")
  gz=$(gzip -9 -c "$work/out/opt.wasm" | wc -c)
  if [ -z "$whole" ]; then
    whole=$gz
    printf '| nothing (%s) | %s | %s | |\n' "$name" "$raw" "$gz"
  else
    printf '| %s | %s | %s | %s |\n' "$name" "$raw" "$gz" "$((whole - gz))"
  fi
done
