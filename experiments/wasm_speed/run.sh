#!/usr/bin/env bash
# Builds the page's WebAssembly runtime once per compile-flag variant, each in its own emscripten
# tree (build/wasm-exp-NAME, from scratch, one job), timing the build's CPU, then runs the node
# bench (bench/wasm/synth_bench.mjs) on it against the native runtime. Run from the repository's
# root after `make release` (for gmi_page_reference) and with MODEL a built model:
#   experiments/wasm_speed/run.sh MODEL NAME "release flags" "CXX flags" "link flags" [NAME ...]...
# ("release flags": CMAKE_CXX_FLAGS_RELEASE, CMake's "-O3 -DNDEBUG"; used to compile and link.)
set -euo pipefail
model=$1; shift
export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH}
while [ $# -ge 4 ]; do
  name=$1 release=$2 cxx=$3 link=$4; shift 4
  dir=build/wasm-exp-$name
  rm -rf "$dir"
  emcmake cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=$release" \
    "-DCMAKE_CXX_FLAGS=$cxx" "-DCMAKE_EXE_LINKER_FLAGS=$link" >/dev/null
  start=$(cat /proc/loadavg | cut -d' ' -f1)
  /usr/bin/time -f "%U %S %e" -o "$dir/build-time" cmake --build "$dir" -j 1 >/dev/null
  read -r user sys wall < "$dir/build-time"
  echo "== $name: release '$release' cxx '$cxx' link '$link'"
  echo "build: $(echo "$user + $sys" | bc) s CPU, $wall s wall (load $start)"
  echo "size: wasm $(stat -c %s "$dir/page/gmi_runtime.wasm") bytes, mjs $(stat -c %s "$dir/page/gmi_runtime.mjs") bytes"
  for r in 1 2 3; do
    node bench/wasm/synth_bench.mjs --module "$dir/page" --model "$model" --reference build/release/web/gmi_page_reference
  done
done
