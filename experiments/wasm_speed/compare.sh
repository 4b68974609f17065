#!/usr/bin/env bash
# The variants that run.sh built, benched in turn (ROUNDS rounds, alternating, so that the
# machine's load falls on all alike): per variant the smallest WebAssembly and native times per
# motion over the rounds and their ratio.
#   experiments/wasm_speed/compare.sh MODEL NAME... (build/wasm-exp-NAME)
set -euo pipefail
model=$1; shift
rounds=${ROUNDS:-5}
declare -A wasm native
for r in $(seq "$rounds"); do
  for name in "$@"; do
    out=$(node bench/wasm/synth_bench.mjs --module "build/wasm-exp-$name/page" --model "$model" \
          --reference build/release/web/gmi_page_reference)
    w=$(sed -n 's/^wasm synthesis: \([0-9.]*\) ms per motion.*/\1/p' <<<"$out")
    n=$(sed -n 's/^native synthesis: \([0-9.]*\) ms per motion.*/\1/p' <<<"$out")
    wasm[$name]="${wasm[$name]:-} $w"
    native[$name]="${native[$name]:-} $n"
  done
done
echo "load $(cut -d' ' -f1-3 /proc/loadavg), $rounds rounds"
for name in "$@"; do
  wmin=$(tr ' ' '\n' <<<"${wasm[$name]}" | grep . | sort -g | head -1)
  nmin=$(tr ' ' '\n' <<<"${native[$name]}" | grep . | sort -g | head -1)
  echo "$name: wasm min $wmin ms per motion (all:${wasm[$name]}), native min $nmin, ratio $(echo "scale=2; $wmin / $nmin" | bc)"
done
