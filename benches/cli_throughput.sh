#!/usr/bin/env bash
# Whole-process throughput of `dea sweep` and `dea batch`, and
# the scipy baseline, in one run. Prints median and p95 over R runs of
# wall time per row (sweep) and designs per second (batch), the median CPU
# time (user + sys of all threads: what the work costs when other
# processes share the cores) and the peak RSS (GNU time's %M). Needs a
# release build of dea (path in $DEA) and, for the baseline, scipy (pip
# install scipy).
#
#   cargo build --release --bin dea && bash benches/cli_throughput.sh
#
# BEFORE=path/to/an/older/dea measures that build too, alternating the two
# run by run (so both see the same load), each line labelled with its
# build.
set -euo pipefail
cd "$(dirname "$0")/.."
DEA=${DEA:-${CARGO_TARGET_DIR:-target}/release/dea}
R=${R:-11}
builds=("$DEA")
[ -n "${BEFORE:-}" ] && builds=("$BEFORE" "$DEA")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# median and p95 (nearest rank) of numbers on stdin
stats() { sort -g | awk '{a[NR]=$1} END {m=a[int((NR+1)/2)]; p=a[int(0.95*NR+0.999)]; printf "%s %s\n", m, p}'; }

run() { # label rows args... : R timed runs of each build, alternating
  local label=$1 rows=$2; shift 2
  local b
  for b in "${!builds[@]}"; do : > "$tmp/t$b"; : > "$tmp/c$b"; : > "$tmp/m$b"; done
  for _ in $(seq "$R"); do
    for b in "${!builds[@]}"; do
      # "$@" with the build's path for the word DEA (stdin redirection
      # needs sh -c).
      local cmd=${*//DEA/\"${builds[$b]}\"}
      /usr/bin/time -f "%e %U %S %M" -o "$tmp/one" sh -c "$cmd" > /dev/null 2>"$tmp/err"
      read -r secs user sys kb < "$tmp/one"
      echo "$secs" >> "$tmp/t$b"; echo "$user $sys" | awk '{print $1 + $2}' >> "$tmp/c$b"
      echo "$kb" >> "$tmp/m$b"
    done
  done
  for b in "${!builds[@]}"; do
    read -r med p95 < <(stats < "$tmp/t$b")
    read -r cmed _ < <(stats < "$tmp/c$b")
    rss=$(sort -n "$tmp/m$b" | tail -1)
    local tag=""
    [ "${#builds[@]}" -gt 1 ] && tag=$([ "$b" = 0 ] && echo " [before]" || echo " [after]")
    awk -v l="$label$tag" -v m="$med" -v p="$p95" -v c="$cmed" -v n="$rows" -v r="$rss" 'BEGIN {
      printf "%-44s median %6.3f s = %6.0f ns/row (%8.0f rows/s), p95 %6.3f s = %6.0f ns/row (%8.0f rows/s), CPU %6.0f ns/row, peak RSS %.1f MB\n",
        l, m, m/n*1e9, n/m, p, p/n*1e9, n/p, c/n*1e9, r/1024 }'
  done
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
for steps in 100000 1000000; do
  for jobs in 1 2; do
    run "sweep 0-20 kV, $steps steps, $jobs job(s)" "$steps" \
      "DEA sweep '' --from 0 --to 20 --steps $steps --jobs $jobs"
  done
done
ls_bytes=$("$DEA" sweep '' --from 0 --to 20 --steps 100000 2>/dev/null | wc -c)
echo "CSV at 100000 steps: $ls_bytes bytes"

# Random valid designs, SI scene, cold solves, full output.
awk 'BEGIN { srand(7); for (i = 0; i < 200000; i++)
  printf "V=%.4g&h_a0=%.4g&l_opp=%.4g&Y=%.4g&eps_r=%.4g\n", 1+14*rand(), 0.1+0.9*rand(), 20+80*rand(), 0.1+0.5*rand(), 2+3*rand() }' > "$tmp/designs"
for jobs in 1 2; do
  run "batch 200000 designs, $jobs job(s)" 200000 "DEA batch --jobs $jobs < \"$tmp/designs\""
done
run "batch --fields theta_deg, 2 jobs" 200000 "DEA batch --fields theta_deg --jobs 2 < \"$tmp/designs\""
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
if python3 -c 'import scipy' 2>/dev/null; then
  python3 benches/scipy_baseline.py 20000
else
  echo "scipy not installed: baseline skipped (pip install scipy)"
fi
