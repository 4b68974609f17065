#!/usr/bin/env bash
# Runs every benchmark program of a Release build: bash bench/run.sh build/release
set -euo pipefail
build=${1:-build/release}
found=0
for exe in "$build"/bench/*/gmi_bench_*; do
  [ -x "$exe" ] || continue
  found=1
  echo "== $(basename "$exe")"
  "$exe" --benchmark_counters_tabular=true "${@:2}"
done
[ "$found" = 1 ] || { echo "no benchmark programs under $build/bench" >&2; exit 1; }
