# Output units (--scale on synth, chain, convert), contact thresholds that follow the body's size,
# and one-line messages that name what is wrong (issue 24, items 8 and 16). Models come from
# tests/interp's CLI fixture (cli_interp_model: an 8-clip reaching family, seed 2).
set(_u ${CMAKE_CURRENT_BINARY_DIR}/units)
set(_m ${PROJECT_BINARY_DIR}/tests/interp/cli_interp/m.gmi)
set(cmu_m ${GMI_MOCAP}/cmu-via-bvh11/scaled_131_01.bvh)

# --scale multiplies every length written (tests/motion's WriteScale test checks forward
# kinematics exactly): the Bandai walk written in metres stands 1.6 m tall, not 160.
# (Each test cleans only its own folder: ctest runs the tests of this file in parallel.)
gmi_cli_test(NAME cli.units.convert_scale ARGS convert ${bandai} ${_u}/walk_m/walk_m.bvh --scale 0.01
             CLEAN ${_u}/walk_m STDOUT_RE "wrote [^\n]*walk_m.bvh: 273 frames at 30 fps"
             EXISTS ${_u}/walk_m/walk_m.bvh PROPERTIES FIXTURES_SETUP cli_units_walk_m)
gmi_cli_test(NAME cli.units.convert_scale_info ARGS info ${_u}/walk_m/walk_m.bvh
             STDOUT_RE "size \\([0-9.]+, 1\\.[0-9]+, [0-9.]+\\)"
             PROPERTIES FIXTURES_REQUIRED cli_units_walk_m)
gmi_cli_test(NAME cli.units.convert_bad_scale ARGS convert ${bandai} ${GMI_CLI_OUT}/never_s.bvh --scale 0
             RC 2 STDERR_ONE_LINE STDERR_RE "--scale[^\n]*expected a finite number > 0, got '0'"
             ABSENT ${GMI_CLI_OUT}/never_s.bvh)
gmi_cli_test(NAME cli.units.synth_scale ARGS synth ${_m} --at 100,80 --scale 0.01 -o ${GMI_CLI_OUT}/s_m.bvh
             STDOUT_RE "wrote [^\n]*s_m.bvh" EXISTS ${GMI_CLI_OUT}/s_m.bvh
             PROPERTIES FIXTURES_REQUIRED cli_interp_model)
gmi_cli_test(NAME cli.units.help ARGS chain --help STDOUT_RE "--scale^^never rotations")

# Contact thresholds: 8 and 30 times the body scale. The Bandai skeleton is the reference (8 cm,
# 30 cm/s); CMU's units are 5.64 cm (8 units were 45 cm: each foot in contact nearly all clip).
gmi_cli_test(NAME cli.units.contacts_bandai ARGS contacts ${bandai}
             STDOUT_RE "thresholds: height 8 units, speed 30 units/s \\(body scale 1: leg 86.9 units\\)")
gmi_cli_test(NAME cli.units.contacts_cmu ARGS contacts ${cmu}
             STDOUT_RE "thresholds: height 1.51 units, speed 5.65 units/s \\(body scale 0.188: leg 16.4 units\\)^^LeftAnkle +12 contacts: .34,90. .124,210. ^^RightAnkle +7 contacts: .0,127. .232,293. ")
gmi_cli_test(NAME cli.units.contacts_cmu_metres ARGS contacts ${cmu_m}
             STDOUT_RE "thresholds: height 0.085 units, speed 0.319 units/s \\(body scale 0.0106: leg 0.924 units\\)")

# Messages.
# Carrying: 6 clips (the minimum was 6, and the first 8 corners shared one put height) gave a
# manifest that build refused; now 7 at least, whose corners span the box.
gmi_cli_test(NAME cli.msg.carry_6_refused ARGS generate carry --samples 6 -o ${_u}/carry6
             RC 2 STDERR_ONE_LINE STDERR_RE "--samples: Value 6 not in range 7 to 1000"
             ABSENT ${_u}/carry6)
gmi_cli_test(NAME cli.msg.carry_7 ARGS generate carry --samples 7 -q -o ${_u}/carry7
             EXISTS ${_u}/carry7/carry.toml PROPERTIES FIXTURES_SETUP cli_units_carry7)
gmi_cli_test(NAME cli.msg.carry_7_builds ARGS build ${_u}/carry7/carry.toml -o ${_u}/carry7.gmi -q
             EXISTS ${_u}/carry7.gmi PROPERTIES FIXTURES_REQUIRED cli_units_carry7)
# 4 clips on 2 axes with p = auto: the count is leave-one-out's folds', said so.
gmi_cli_test(NAME cli.msg.reach_4 ARGS generate reach --samples 4 --seed 2 -q -o ${_u}/reach4
             EXISTS ${_u}/reach4/reach.toml PROPERTIES FIXTURES_SETUP cli_units_reach4)
gmi_cli_test(NAME cli.msg.p_auto_folds ARGS build ${_u}/reach4/reach.toml -o ${_u}/reach4.gmi -q
             RC 1 STDERR_ONE_LINE ABSENT ${_u}/reach4.gmi
             STDERR_RE "reach.toml: p = auto is chosen by leave-one-out, whose folds are built from N - 1 = 3 of the 4 samples[;] 2 control axes need at least D [+] 2 = 4 [(]hint: give at least D [+] 3 = 5 clips, or fix the exponent"
             PROPERTIES FIXTURES_REQUIRED cli_units_reach4)
gmi_cli_test(NAME cli.msg.reach_noise ARGS generate reach --noise-scale 8 -q -o ${_u}/reach_noise8
             RC 1 STDERR_ONE_LINE
             STDERR_RE "inside the generator's range, is out of the body's reach with this clip's noise at noise scale 8 [(]hint: lower --noise-scale")
# Shortest round-trip numbers instead of %f.
gmi_cli_test(NAME cli.msg.tau ARGS reduce ${_m} --tau 1.0000001 -o ${GMI_CLI_OUT}/never_r.toml
             RC 1 STDERR_ONE_LINE STDERR_RE "tau: 1.0000001 is outside .0, 1. "
             ABSENT ${GMI_CLI_OUT}/never_r.toml PROPERTIES FIXTURES_REQUIRED cli_interp_model)
gmi_cli_test(NAME cli.msg.frame_time ARGS convert ${cmu} ${GMI_CLI_OUT}/never_f.bvh --fps 1e7
             RC 1 STDERR_ONE_LINE STDERR_RE "new frame time 1e-07 s"
             ABSENT ${GMI_CLI_OUT}/never_f.bvh)
gmi_cli_test(NAME cli.msg.map_range ARGS map ${_m} --x-range -1e308,1e308 --csv
             RC 1 STDERR_ONE_LINE STDOUT_EMPTY
             STDERR_RE "--x-range: '-1e308,1e308' is too wide: HI - LO overflows"
             PROPERTIES FIXTURES_REQUIRED cli_interp_model)
gmi_cli_test(NAME cli.msg.weights_frame ARGS weights ${_m} --at 100,80 --frame -1
             RC 2 STDERR_ONE_LINE STDERR_RE "--frame: Value -1 not in range 0 to 2147483647 "
             PROPERTIES FIXTURES_REQUIRED cli_interp_model)
foreach(_seed -1 18446744073709551616 1e23)
  gmi_cli_test(NAME cli.msg.seed_${_seed} ARGS generate reach --seed ${_seed} -o ${_u}/seed
               RC 2 STDERR_ONE_LINE ABSENT ${_u}/seed
               STDERR_RE "--seed: expected a whole number from 0 to 18446744073709551615 [(]2\\^64 - 1[)], got '${_seed}'")
endforeach()
gmi_cli_test(NAME cli.msg.seed_max ARGS generate reach --seed 18446744073709551615 --samples 4 -q -o ${_u}/seed_max
             STDOUT_RE "seed 18446744073709551615" CLEAN ${_u}/seed_max)
gmi_cli_test(NAME cli.msg.suggest_separation ARGS suggest ${_m} --separation -1
             RC 1 STDERR_ONE_LINE STDERR_RE "separation: -1 is invalid"
             PROPERTIES FIXTURES_REQUIRED cli_interp_model)
# scales = [1e308, 1e-308]: u = c / scale overflows; the message names the manifest and the key.
set(_scales_toml ${CMAKE_CURRENT_BINARY_DIR}/units_scales.toml)
file(WRITE ${_scales_toml} "[control]\naxes = [\"turn\", \"height\"]\nscales = [1e308, 1e-308]\n")
foreach(_k 0 1 2 3)
  math(EXPR _t "10 * ${_k}")
  file(APPEND ${_scales_toml} "[[clip]]\nfile = \"${_u}/reach4/reach_0${_k}.bvh\"\ncontrol = [${_t}, ${_t}]\n")
endforeach()
gmi_cli_test(NAME cli.msg.scales_overflow ARGS build ${_scales_toml} -o ${_u}/scales.gmi -q
             RC 1 STDERR_ONE_LINE ABSENT ${_u}/scales.gmi
             STDERR_RE "units_scales.toml:[0-9]+: clip 'reach_01': control axis 'height' = 10 is inf times its scale 1e-308.*\\[control\\] scales"
             PROPERTIES FIXTURES_REQUIRED cli_units_reach4)
