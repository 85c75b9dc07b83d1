#!/usr/bin/env bash
# What the page downloads (docs/benchmarks.md, "Bundle"): the release web
# build (scripts/build-web.sh: wasm-split, wasm-bindgen, wasm-opt -Oz),
# then each module gzipped at level 9: the designer's module, loaded
# first, and the chunks of each panel, fetched after the first frame.
# A panel's chunk holds the code only that panel reaches; the shared
# chunks hold code two or more panels reach and the designer does not.
#
#   bash scripts/bundle-panels.sh        # one release build
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
TRUNK_PROFILE=release TRUNK_STAGING_DIR="$stage" bash "$root/scripts/build-web.sh" >/dev/null
pkg="$stage/pkg"
gz() { gzip -9 -c "$1" | wc -c; }

printf '| Module | wasm, raw | gzipped |\n|---|---|---|\n'
printf '| the designer (first download) | %s | %s |\n' \
  "$(wc -c <"$pkg/dea-web_bg.wasm")" "$(gz "$pkg/dea-web_bg.wasm")"
total=0
for f in "$pkg"/split_*.wasm; do
  name=$(basename "$f" .wasm)
  name=${name#split_}
  g=$(gz "$f")
  total=$((total + g))
  printf '| %s | %s | %s |\n' "${name//_/ }" "$(wc -c <"$f")" "$g"
done
shared_raw=0 shared_gz=0 n=0
for f in "$pkg"/chunk_*.wasm; do
  [ -e "$f" ] || continue
  shared_raw=$((shared_raw + $(wc -c <"$f")))
  shared_gz=$((shared_gz + $(gz "$f")))
  n=$((n + 1))
done
total=$((total + shared_gz))
printf '| %s shared chunks | %s | %s |\n' "$n" "$shared_raw" "$shared_gz"
printf '| every panel (after the first frame) | | %s |\n' "$total"
