#!/usr/bin/env bash
# Runs every libFuzzer harness for SECONDS each: fuzz/run.sh BUILD_DIR SECONDS [READER...]
# The growing corpus lives in BUILD_DIR/corpus/<reader> (seeded from tests/data/fuzz/<reader>, which
# is only read); crashes go to BUILD_DIR/crashes/<reader>/. Exit status 1 when any harness crashed.
# Every crash found is to become a file in tests/data/fuzz/<reader>/ (replayed by 'make test').
# -timeout=60: on a loaded machine a unit can wait seconds for the CPU; a real hang still shows.
set -uo pipefail
build=$1
seconds=$2
shift 2
readers=("$@")
[ ${#readers[@]} -eq 0 ] && readers=(bvh manifest model csv gltf)
here=$(cd "$(dirname "$0")" && pwd)
status=0
for r in "${readers[@]}"; do
  mkdir -p "$build/corpus/$r" "$build/crashes/$r"
  dict=()
  [ -f "$here/$r.dict" ] && dict=(-dict="$here/$r.dict")
  echo "== fuzz_$r for ${seconds} s"
  "$build/fuzz/fuzz_$r" "${dict[@]}" -max_total_time="$seconds" -max_len=65536 -timeout=60 \
    -rss_limit_mb=2560 -print_final_stats=1 -artifact_prefix="$build/crashes/$r/" \
    "$build/corpus/$r" "$here/../tests/data/fuzz/$r" 2>&1 | tee "$build/fuzz_$r.log" |
    grep -E "^(stat::|==|SUMMARY|INFO: Seed|#[0-9]+ +DONE)" || true
  # slow-unit-* files only mark the slowest input so far; crash-, leak-, timeout-, oom- are failures.
  if ls "$build/crashes/$r"/crash-* "$build/crashes/$r"/leak-* "$build/crashes/$r"/timeout-* \
    "$build/crashes/$r"/oom-* >/dev/null 2>&1; then
    echo "fuzz_$r: crash files in $build/crashes/$r" >&2
    status=1
  fi
done
exit $status
