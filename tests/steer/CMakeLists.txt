# The live steering controller (gmi::Steer, runtime/steer.hpp) on a model of 9 real Bandai walks:
# determinism, a minute of controls changed every frame (finite, in bounds, no pops), planted
# feet, response, the bounds, refused inputs and models. The allocation count of advance() is its
# own binary (the counter replaces malloc: left out of sanitizer builds).
gmi_test(NAME gmi_steer_tests SOURCES steer_test.cpp steer_style_test.cpp DEPS gmi::interp gmi::metrics LABELS steer)
gmi_test(NAME gmi_steer_alloc_tests SOURCES steer_alloc_test.cpp DEPS gmi::interp LABELS steer
         ALLOC_COUNTER)

# gmi steer through the executable, on the 9-walk model tests/runtime builds (runtime_walk_model)
# with the example scripts of examples/steer (its --help's examples): the per-window report, the
# BVH and the picture; a model without gait windows (the reaching model) and bad scripts refused
# with one line, nothing written.
if(TARGET gmi)
  set(_w ${PROJECT_BINARY_DIR}/tests/runtime/work)
  set(_o ${CMAKE_CURRENT_BINARY_DIR}/cli)
  set(_ex ${PROJECT_SOURCE_DIR}/examples/steer)
  gmi_cli_test(NAME cli.steer.help ARGS steer^^--help
               STDOUT_RE "Steer a character live^^Examples:^^gmi steer walk.gmi --script examples/steer/turn.csv -o turn.bvh")
  # Without the orientation warp (--warp 0, the --help's example), the turn's windows are asked for
  # the samples' bound and clamped to it; with it (the default, cli.steer.turn_warp), the window
  # after the request is asked for a small turn (the 10 degrees the windows take) and the warp
  # turns the rest.
  gmi_cli_test(NAME cli.steer.turn
               ARGS steer^^${_w}/walk9.gmi^^--script^^${_ex}/turn.csv^^-o^^${_o}/turn.bvh^^--plot^^${_o}/turn.png^^--warp^^0
               CLEAN ${_o}
               STDOUT_RE "input \\(heading\\)^^\n +1 +0\\.00 +0\\.0 +100\\.0 ^^ 90\\.0 +100\\.0 [^\n]*clamped\n^^foot sliding per contact: planted point \\(toe, else ankle\\) 0\\.[0-9]+, ankle [0-9.]+ \\([0-9]+ contacts\\)\njitter: at the switches [0-9.]+^^rho per frame: mean 0\\.[0-9]+, min [0-9.]+. clamped [0-9]+% of the frames\nwrote [^\n]*turn.bvh: 241 frames at 30 fps, [0-9]+ windows"
               EXISTS ${_o}/turn.bvh ${_o}/turn.png
               PROPERTIES FIXTURES_REQUIRED runtime_walk_model FIXTURES_SETUP steer_cli)
  gmi_cli_test(NAME cli.steer.turn_warp
               ARGS steer^^${_w}/walk9.gmi^^--script^^${_ex}/turn.csv^^-o^^${_o}/turn_warp.bvh
               STDOUT_RE "\n +5 +4\\.50 +90\\.0 +100\\.0 +2[0-9][0-9]\\.[0-9] +-?[0-9]?[0-9]\\.[0-9] [^\n]*-\n^^wrote [^\n]*turn_warp.bvh: 241 frames at 30 fps"
               EXISTS ${_o}/turn_warp.bvh
               PROPERTIES FIXTURES_REQUIRED steer_cli)
  gmi_cli_test(NAME cli.steer.targets_60fps
               ARGS steer^^${_w}/walk9.gmi^^--script^^${_ex}/targets.csv^^-o^^${_o}/targets.bvh^^--fps^^60
               STDOUT_RE "input \\(target\\)[^$]*wrote [^\n]*targets.bvh: 601 frames at 60 fps"
               EXISTS ${_o}/targets.bvh
               PROPERTIES FIXTURES_REQUIRED steer_cli)
  gmi_cli_test(NAME cli.steer.zigzag_resynthesize
               ARGS steer^^${_w}/walk9.gmi^^--script^^${_ex}/zigzag.csv^^-o^^${_o}/zigzag.bvh^^--resynthesize
               STDOUT_RE "input \\(axes\\)[^$]*wrote [^\n]*zigzag.bvh: [0-9]+ frames at 30 fps"
               EXISTS ${_o}/zigzag.bvh
               PROPERTIES FIXTURES_REQUIRED steer_cli)
  gmi_cli_test(NAME cli.steer.not_gait
               ARGS steer^^${_w}/m.gmi^^--script^^${_ex}/turn.csv^^-o^^${_o}/never.bvh
               RC 1 STDERR_ONE_LINE STDOUT_EMPTY ABSENT ${_o}/never.bvh
               STDERR_RE "^gmi: error: steer: model 'reach' has no gait windows"
               PROPERTIES FIXTURES_REQUIRED runtime_model)
  set_tests_properties(cli.steer.not_gait PROPERTIES FIXTURES_REQUIRED "runtime_model;steer_cli")
  gmi_cli_test(NAME cli.steer.script_backwards
               ARGS steer^^${_w}/walk9.gmi^^--script^^${PROJECT_SOURCE_DIR}/tests/data/steer/backwards.csv^^-o^^${_o}/never.bvh
               RC 1 STDERR_ONE_LINE STDOUT_EMPTY ABSENT ${_o}/never.bvh
               STDERR_RE "^gmi: error: [^\n]*backwards[.]csv:4: time 1 is before the previous row's 2"
               PROPERTIES FIXTURES_REQUIRED steer_cli)
  gmi_cli_test(NAME cli.steer.script_nan
               ARGS steer^^${_w}/walk9.gmi^^--script^^${PROJECT_SOURCE_DIR}/tests/data/steer/nan.csv^^-o^^${_o}/never.bvh
               RC 1 STDERR_ONE_LINE STDOUT_EMPTY ABSENT ${_o}/never.bvh
               STDERR_RE "^gmi: error: [^\n]*nan[.]csv:3: 'x' is not a finite number: 'nan'"
               PROPERTIES FIXTURES_REQUIRED steer_cli)
  # A walk that tires (issue 30): the 9-walk model with a declared energy axis of
  # examples/walk-energy.toml, steered by examples/steer/tiring.csv (energy 1 -> 0): every window
  # reports its energy; the 2-axis model refuses the energy column by name.
  set(_e ${CMAKE_CURRENT_BINARY_DIR}/cli-energy)
  gmi_cli_test(NAME cli.steer.energy_model
               ARGS build^^${PROJECT_SOURCE_DIR}/examples/walk-energy.toml^^-o^^${_e}/energy.gmi^^-q
               CLEAN ${_e}
               EXISTS ${_e}/energy.gmi
               PROPERTIES FIXTURES_SETUP steer_energy)
  gmi_cli_test(NAME cli.steer.tiring
               ARGS steer^^${_e}/energy.gmi^^--script^^${_ex}/tiring.csv^^-o^^${_e}/tiring.bvh^^--duration^^16
               STDOUT_RE "input \\(heading\\)^^\n +1 +0\\.00 [^\n]*  energy 1\n^^  energy 0\\.5\n^^  energy 0\n[^$]*wrote [^\n]*tiring.bvh: 481 frames at 30 fps"
               EXISTS ${_e}/tiring.bvh
               PROPERTIES FIXTURES_REQUIRED steer_energy)
  gmi_cli_test(NAME cli.steer.script_declared_unknown
               ARGS steer^^${_w}/walk9.gmi^^--script^^${_ex}/tiring.csv^^-o^^${_o}/never.bvh
               RC 1 STDERR_ONE_LINE STDOUT_EMPTY ABSENT ${_o}/never.bvh
               STDERR_RE "^gmi: error: [^\n]*tiring[.]csv:5: columns after the first three must be the model's declared axes \\(it declares none\\)"
               PROPERTIES FIXTURES_REQUIRED steer_cli)
endif()

# The evaluation on the 26 walks (docs/results.md, "Steering live"): the table's captured row and
# a row of every method for the six scripts (about 2 s); the controller (next stride, the
# orientation warp on) takes the 90-degree turn within two strides (3.31 without the warp, whose
# row is there too).
if(TARGET gmi)
  gmi_cli_test(NAME cli.steer.demo
               ARGS demo^^--steer^^-q^^--data^^${PROJECT_SOURCE_DIR}/../shared/data/mocap/bandai-namco-research-motiondataset^^-o^^${CMAKE_CURRENT_BINARY_DIR}/demo
               CLEAN ${CMAKE_CURRENT_BINARY_DIR}/demo
               STDOUT_RE "\\| captured windows \\(26\\) \\| - \\| 1\\.55 / 1\\.98 \\|^^\\| straight ahead \\| steer \\(next stride\\) \\|^^\\| pointer circling [^\n]*\\| gmi chain \\(same path\\) \\|^^\\| sudden 90-degree turn \\| blend space \\(next stride\\) [^\n]* strides \\|^^\\| sudden 90-degree turn \\| steer \\(next stride\\) \\|[^\n]*\\| [01]\\.[0-9][0-9] strides \\|^^\\| sudden 90-degree turn \\| steer \\(next stride, no warp\\) \\|[^\n]*\\| [3-9]\\.[0-9][0-9] strides \\|"
               EXISTS ${CMAKE_CURRENT_BINARY_DIR}/demo/steer.md)
endif()
