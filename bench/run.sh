#!/usr/bin/env bash
# Runs every benchmark program of a Release build and prints one summary table:
#   bash bench/run.sh [build/release] [extra Google Benchmark flags...]
# Each program writes Google Benchmark JSON (--benchmark_out) into $GMI_BENCH_OUT (default
# <build>/bench/results); the table is made from those files by python3 (or jq when python3 is
# missing; with neither, the programs' own console tables are all there is). Times are CPU times.
set -euo pipefail
build=${1:-build/release}
out=${GMI_BENCH_OUT:-$build/bench/results}
mkdir -p "$out"
found=0
for exe in "$build"/bench/*/gmi_bench_*; do
  [ -x "$exe" ] || continue
  found=1
  name=$(basename "$exe")
  echo "== $name" >&2
  "$exe" --benchmark_counters_tabular=true --benchmark_out="$out/$name.json" \
    --benchmark_out_format=json "${@:2}" >&2
done
[ "$found" = 1 ] || { echo "no benchmark programs under $build/bench" >&2; exit 1; }

if command -v python3 >/dev/null 2>&1; then
  python3 - "$out" <<'EOF'
import glob, json, os, sys

rows = {}
for path in sorted(glob.glob(os.path.join(sys.argv[1], "gmi_bench_*.json"))):
    try:
        with open(path) as f:
            doc = json.load(f)
    except ValueError:  # a program whose filter matched nothing writes an empty file
        continue
    for b in doc.get("benchmarks", []):
        if b.get("run_type", "iteration") == "iteration":
            rows[b["name"]] = b

SCALE = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}

def cpu(name, unit):
    """CPU time of a benchmark in `unit` ("us", "ms"), or None."""
    b = rows.get(name)
    return None if b is None else b["cpu_time"] * SCALE[b["time_unit"]] / SCALE[unit]

def counter(name, key, scale=1.0):
    b = rows.get(name)
    return None if b is None or key not in b else b[key] * scale

def fmt(v, digits=3):
    return "-" if v is None else f"{v:.{digits}g}"

def ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b

print()
print("Synthesis, one frame's pose vector after set_control (us CPU; per-pose reuses the kernel")
print("that set_control evaluated for the timing: see the whole-motion table below)")
print(f"{'N':>6} {'per-pose':>10} {'rbf':>10} {'floor':>10} {'pose/rbf':>9} {'pose/floor':>10} {'per-elem':>10}")
for n in (16, 69, 256, 1024):
    pp = cpu(f"BM_SynthFrame/per_pose/{n}", "us")
    rb = cpu(f"BM_SynthFrame/rbf/{n}", "us")
    fl = cpu(f"BM_FloorKernel/{n}", "us")
    pe = cpu(f"BM_SynthFrame/per_element/{n}", "us")
    if pp is None and rb is None and fl is None:
        continue
    print(f"{n:>6} {fmt(pp):>10} {fmt(rb):>10} {fmt(fl):>10} {fmt(ratio(pp, rb)):>9} "
          f"{fmt(ratio(pp, fl)):>10} {fmt(pe):>10}")

print()
print("Synthesis, a whole motion (set_control and every frame's pose), per frame (us CPU)")
print(f"{'N':>6} {'per-pose':>10} {'rbf':>10} {'floor':>10} {'pose/rbf':>9} {'pose/floor':>10}")
for n in (16, 69, 256):
    pp = counter(f"BM_SynthMotionPerFrame/per_pose/{n}", "per_frame", 1e6)
    rb = counter(f"BM_SynthMotionPerFrame/rbf/{n}", "per_frame", 1e6)
    fl = counter(f"BM_FloorMotionPerFrame/{n}", "per_frame", 1e6)
    if pp is None and rb is None and fl is None:
        continue
    print(f"{n:>6} {fmt(pp):>10} {fmt(rb):>10} {fmt(fl):>10} {fmt(ratio(pp, rb)):>9} "
          f"{fmt(ratio(pp, fl)):>10}")

print()
print("Build, per frame (ms; N = 69)")
for label, name in (("per-pose, p fixed", "BM_BuildPerFrame/per_pose/69"),
                    ("rbf, p fixed", "BM_BuildPerFrame/rbf/69"),
                    ("per-pose, p by leave-one-out", "BM_BuildPerFrameAutoP/69")):
    print(f"  {label:<30} {fmt(counter(name, 'per_frame', 1e3)):>8}")

print()
print("Aiming, one motion of the 16-clip reaching family (us CPU; plain = synthesize + measure)")
for mode in ("per_pose", "rbf"):
    pl = cpu(f"BM_PlainMotion/{mode}", "us")
    am = cpu(f"BM_AimedMotion/{mode}", "us")
    mo = counter(f"BM_AimedMotion/{mode}", "motions")
    print(f"  {mode:<10} plain {fmt(pl):>8}  aimed {fmt(am):>8}  ratio {fmt(ratio(am, pl)):>6}"
          f"  motions per aimed target {fmt(mo)}")

print()
print("BVH (largest file)")
for label, name in (("parse MB/s", "BM_BvhParseLargest"), ("write MB/s", "BM_BvhWriteLargest")):
    print(f"  {label:<30} {fmt(counter(name, 'bytes_per_second', 1e-6)):>8}")

print()
print("Geostat")
for p in (0, 5, 10, 15, 20):
    v = cpu(f"BM_FitVariogram/{p}", "us")
    if v is not None:
        print(f"  {'fit_variogram N=69 p=' + str(p / 10):<30} {fmt(v):>8} us")
for n in (69, 256, 1024, 2000):
    v = cpu(f"BM_LeaveOneOut/{n}", "ms")
    if v is not None:
        print(f"  {'leave-one-out N=' + str(n) + ' (N folds)':<30} {fmt(v):>8} ms")
for n in (60, 256):
    v = cpu(f"BM_KrigeBatch10000Forms/pred_var/{n}", "ms")
    if v is not None:
        print(f"  {'krige 10,000 queries N=' + str(n):<30} {fmt(v):>8} ms  (prediction + variance,"
              f" gmi geostat krige's path; max diff from the LU solve: variance"
              f" {fmt(counter(f'BM_KrigeBatch10000Forms/pred_var/{n}', 'dvar'))} x sill)")
for n in (60, 256):
    v = cpu(f"BM_KrigeBatch10000/{n}", "ms")
    if v is not None:
        print(f"  {'  by the weights N=' + str(n):<30} {fmt(v):>8} ms  (LU solve per query: weights,"
              f" multipliers, variance; what --weights adds)")
EOF
elif command -v jq >/dev/null 2>&1; then
  echo
  echo "name, cpu_time, time_unit (jq; install python3 for the summary table)"
  jq -r '.benchmarks[] | select((.run_type // "iteration") == "iteration")
         | "\(.name)\t\(.cpu_time)\t\(.time_unit)"' "$out"/gmi_bench_*.json
fi
