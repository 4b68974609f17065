#!/usr/bin/env bash
# CPU time of one command line run by two or more executables, interleaved (A B A B ...) so that
# the machine's drift falls on all of them alike: per executable the median and the minimum of
# perf's task-clock (ms). How docs/architecture.md's "Process start" and the README's
# before/after figures of gmi's start and of `gmi geostat krige` were measured.
#   bash bench/ab_cpu.sh ROUNDS "ARGUMENTS" EXECUTABLE...
# e.g., in a folder with bench/geostat/krige_vs_gstat.sh's points.csv and query.csv:
#   bash bench/ab_cpu.sh 60 "geostat krige points.csv --query query.csv --universal --p 1.5 \
#     --theta 0,0.23988743079393393,1.1113742330605019" /tmp/gmi-before build/release/apps/gmi/gmi
# Needs perf (Debian: linux-perf). Output goes to a temporary file; the current folder is kept.
set -euo pipefail
[ $# -ge 3 ] || { sed -n '2,12p' "$0" >&2; exit 2; }
rounds=$1 args=$2
shift 2
command -v perf >/dev/null || { echo "perf not found (apt-get install linux-perf)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for _ in $(seq "$rounds"); do
  for exe in "$@"; do
    # shellcheck disable=SC2086  # the arguments are one string split on purpose
    perf stat -x, -e task-clock -o "$tmp/perf" -- "$exe" $args >"$tmp/out" 2>/dev/null
    echo "$exe $(awk -F, '/task-clock/ { print $1 }' "$tmp/perf")"
  done
done >"$tmp/runs"
for exe in "$@"; do
  awk -v e="$exe" '$1 == e { print $2 }' "$tmp/runs" | sort -g |
    awk -v e="$exe" '{ v[NR] = $1 } END { printf "%-40s median %7.2f ms  min %7.2f ms  (%d runs)\n", e, v[int((NR + 1) / 2)], v[1], NR }'
done
