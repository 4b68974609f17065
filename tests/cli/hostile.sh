#!/bin/sh
# Hostile input through the real gmi executable (issue "Hostile input"): hostile.sh GMI DATA OUT CASE
# DATA is tests/data, OUT a scratch folder of this case (emptied first). Prints "PASS CASE" when every
# check holds, else what failed (and exits 1). One CTest test per case (tests/cli/hostile.cmake).
set -u
gmi=$1 data=$2 out=$3 case=$4
rm -rf "$out" && mkdir -p "$out"
bad() { echo "FAIL $case: $*"; exit 1; }
# run EXPECTED_RC cmd...: runs gmi, keeps stdout/stderr in $out/so, $out/se.
run() {
  want=$1; shift
  "$gmi" "$@" > "$out/so" 2> "$out/se"; rc=$?
  [ "$rc" = "$want" ] || bad "exit $rc (expected $want) for: $* -- stderr: $(cat "$out/se")"
}
has() { grep -q -e "$2" "$out/$1" || bad "$1 lacks '$2': $(cat "$out/$1")"; }
one_line() { [ "$(wc -l < "$out/se")" = 1 ] || bad "stderr is not one line: $(cat "$out/se")"; }
sticks() { cp -r "$data/interp/sticks" "$out/fam" && "$gmi" build "$out/fam/sticks.toml" -o "$out/m.gmi" -q || bad "build"; }
valid="$data/bvh/valid_minimal.bvh"

case $case in
  dev_full)  # the device used to be replaced by a regular file and "wrote /dev/full" printed
    [ -c /dev/full ] || { echo "PASS $case (no /dev/full)"; exit 0; }
    run 1 convert "$valid" /dev/full; has se "/dev/full: write error"; one_line
    [ -s "$out/so" ] && bad "printed: $(cat "$out/so")"
    [ -c /dev/full ] || bad "/dev/full is no longer a device" ;;
  dev_null)
    run 0 convert "$valid" /dev/null; [ -c /dev/null ] || bad "/dev/null replaced" ;;
  read_devices)  # /dev/zero and /dev/urandom used to be read up to 4 GB
    for d in /dev/zero /dev/urandom; do
      run 1 info "$d"; has se "$d: is not a regular file"; one_line
      run 1 model "$d"; has se "$d: is not a regular file"
      run 1 build "$d" -o "$out/x.gmi"; has se "$d: is not a regular file"
    done
    printf '[control]\naxes = ["a"]\n' > "$out/dev.toml"
    for i in 1 2 3; do printf '[[clip]]\nname = "z%s"\nfile = "/dev/zero"\ncontrol = [%s]\n' $i $i >> "$out/dev.toml"; done
    run 1 build "$out/dev.toml" -o "$out/x.gmi"; has se "/dev/zero: is not a regular file" ;;
  folder_is_not_empty_file)
    run 1 info "$data"; has se "is a folder, not a file"; one_line ;;
  output_is_input)  # 'gmi build m.toml -o m.toml' used to replace the manifest with the model
    sticks; cp "$out/fam/sticks.toml" "$out/before.toml"
    run 1 build "$out/fam/sticks.toml" -o "$out/fam/sticks.toml"; has se "names an input"; one_line
    cmp -s "$out/fam/sticks.toml" "$out/before.toml" || bad "manifest changed"
    run 1 build "$out/fam/sticks.toml" -o "$out/fam/s0.bvh"; has se "names an input"
    run 1 synth "$out/m.gmi" --at 10 -o "$out/m.gmi"; has se "names an input"
    "$gmi" model "$out/m.gmi" > /dev/null || bad "model damaged"
    cp "$valid" "$out/v.bvh"; run 1 convert "$out/v.bvh" "$out/./v.bvh"; has se "names an input" ;;
  no_empty_folder_left)  # a failed convert used to leave an empty newdir
    long=$(printf 'x%.0s' $(seq 1 300))
    run 1 convert "$valid" "$out/newdir/deeper/$long.bvh"
    [ -e "$out/newdir" ] && bad "newdir left behind"; true ;;
  unknown_command)  # said "A subcommand is required"
    run 2 heatmap; has se "unknown command 'heatmap'; the commands are: info, convert,"; has se "synth"; one_line ;;
  synth_heading)  # nan/inf/1e308 wrote -nan into the BVH
    sticks
    for h in nan inf -inf; do run 2 synth "$out/m.gmi" --at 10 --heading "$h" -o "$out/h.bvh"; has se "heading"; done
    [ -e "$out/h.bvh" ] && bad "written"
    run 0 synth "$out/m.gmi" --at 10 --heading 1e308 -o "$out/h.bvh"
    run 0 info "$out/h.bvh"; grep -qi nan "$out/h.bvh" && bad "NaN in the output"; true ;;
  synth_margin)  # nan disabled the bounds check, -1 rejected in-bounds points
    sticks
    run 2 synth "$out/m.gmi" --at 10 --margin nan -o "$out/x.bvh"; has se "margin"
    run 2 synth "$out/m.gmi" --at 10 --margin -1 -o "$out/x.bvh"; has se "margin"
    run 1 synth "$out/m.gmi" --at 100 --margin 0 -o "$out/x.bvh"; has se "outside the samples' bounds" ;;
  synth_extrapolated_length)  # --at 1e7 gave 2.8 million frames, 1e8 bad_alloc, 1e10 two frames
    sticks
    for a in 1e7 1e8 1e10 -1e10; do
      run 0 synth "$out/m.gmi" --at="$a" --allow-extrapolation -o "$out/x.bvh"
      case $a in -*) ;; *) has se "predicted length .* clamped to [0-9]* frames" ;; esac
      n=$(sed -n 's/.*: \([0-9]*\) frames at.*/\1/p' "$out/so")
      [ "$n" -ge 3 ] && [ "$n" -le 37 ] || bad "$n frames at $a (samples have 6 to 12)"
    done
    # So far out that nothing sensible can be predicted: refused, nothing written (never NaN).
    rm -f "$out/x.bvh"; run 1 synth "$out/m.gmi" --at 1e300 --allow-extrapolation -o "$out/x.bvh"
    has se "too far to extrapolate"; [ -e "$out/x.bvh" ] && bad "written"; true ;;
  weights_frame)  # --frame -1 printed every frame
    sticks
    run 2 weights "$out/m.gmi" --at 10 --frame -1; has se "frame"
    run 0 weights "$out/m.gmi" --at 10 --frame 0 --csv
    [ "$(wc -l < "$out/so")" = 2 ] || bad "expected a header and one frame: $(cat "$out/so")" ;;
  build_p_hint)  # hinted "write it like 210,40"
    sticks
    run 2 build "$out/fam/sticks.toml" -o "$out/p.gmi" --p abc
    has se "'abc' is not a variogram exponent"; has se "use sph"; one_line
    grep -q "210,40" "$out/se" && bad "vector hint"; true ;;
  quiet_is_quiet)  # warnings printed under -q
    cp -r "$data/interp/sticks" "$out/fam"
    run 0 build "$out/fam/sticks.toml" -o "$out/q.gmi" --mode per-element; has se "warning"
    run 0 build "$out/fam/sticks.toml" -o "$out/q.gmi" --mode per-element -q
    [ -s "$out/se" ] && bad "stderr under -q: $(cat "$out/se")"; true ;;
  info_json_utf8)  # "[json.exception.type_error.316] invalid UTF-8 byte"
    run 0 info "$data/bvh/valid_latin1_name.bvh" --json
    has so '"name": "Sp.*ine"'; grep -q "json.exception" "$out/se" && bad "json exception"; true ;;
  nul_in_message)  # the NUL byte cut the message
    run 1 info "$data/bvh/err_nul_byte.bvh"; has se "found '0\\\\x00x' in frame 1, channel Hips.Yposition; expected a number"; one_line ;;
  frame_time)  # 1e308 gave "duration inf s", 4.9e-324 "inf fps"
    run 1 info "$data/bvh/err_frame_time_huge.bvh"; has se "err_frame_time_huge.bvh:9: frame time '1e308'"
    run 1 convert "$data/bvh/err_frame_time_denormal.bvh" "$out/c.bvh"; has se "frame time '4.9e-324'"
    [ -e "$out/c.bvh" ] && bad "written"; true ;;
  convert_fps)  # --fps 1e7 allocated 48 GB, 1e9 grew until killed
    for f in 1e7 1e9; do
      run 1 convert "$data/interp/sticks/s0.bvh" "$out/f.bvh" --fps "$f"; has se "resample: new frame time"; one_line
    done
    [ -e "$out/f.bvh" ] && bad "written"; true ;;
  align_max_run)  # 1073741824: signed overflow; 99999999: 448 GB
    for L in 1073741824 99999999 64; do
      run 2 align "$data/interp/sticks/s0.bvh" "$data/interp/sticks/s1.bvh" --max-run "$L"; has se "max-run"
    done
    run 0 align "$data/interp/sticks/s0.bvh" "$data/interp/sticks/s1.bvh" --max-run 63 ;;
  manifest_max_run)
    cp -r "$data/interp/sticks" "$out/fam"; printf '[alignment]\nmax_run = 1073741824\n' >> "$out/fam/sticks.toml"
    run 1 build "$out/fam/sticks.toml" -o "$out/x.gmi"; has se "sticks.toml:[0-9]*: 'max_run' = 1073741824 is out of range"; one_line ;;
  *) bad "unknown case" ;;
esac
echo "PASS $case"
