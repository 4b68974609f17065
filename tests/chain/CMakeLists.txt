# Footstep chains on a model of 9 real Bandai walks (3 straight, 3 turning left, 3 right; built
# once per binary): one segment is the segment, joins continuous in position and velocity, the
# polyline reaches its end, paths that cannot be cut and extrapolated segments under --strict.
gmi_test(NAME gmi_chain_tests SOURCES chain_test.cpp DEPS gmi::chain LABELS chain)

# gmi chain through the executable: help, and a model that is not a gait model (the reaching
# model of tests/interp's CLI fixture) refused with one line, nothing written.
if(TARGET gmi)
  gmi_cli_test(NAME cli.chain.help ARGS chain^^--help
               STDOUT_RE "Chain two-stride segments^^--path^^--strict^^--segments^^--open-loop")
  set(_m ${PROJECT_BINARY_DIR}/tests/interp/cli_interp/m.gmi)
  set(_o ${CMAKE_CURRENT_BINARY_DIR}/never.bvh)
  gmi_cli_test(NAME cli.chain.not_gait ARGS chain^^${_m}^^--path^^${PROJECT_SOURCE_DIR}/tests/data/chain/s-curve.csv^^-o^^${_o}
               RC 1 STDERR_ONE_LINE STDOUT_EMPTY ABSENT ${_o}
               STDERR_RE "gmi: error: chain: model 'reach' is not a gait model"
               PROPERTIES FIXTURES_REQUIRED cli_interp_model)
  # Issue 30: a walk that tires, on the 9-walk model of examples/walk-energy.toml (forward, left
  # measured, energy declared; tests/interp's CLI fixture): each segment's energy printed as the
  # path gives it; a two-column path on that model refused with one line.
  set(_e ${PROJECT_BINARY_DIR}/tests/interp/cli_interp/energy.gmi)
  set(_tire ${CMAKE_CURRENT_BINARY_DIR}/tire)
  gmi_cli_test(NAME cli.chain.style_along_the_way
               ARGS chain^^${_e}^^--path^^${PROJECT_SOURCE_DIR}/tests/data/chain/tiring.csv^^-o^^${_tire}/tire.bvh
               CLEAN ${_tire} EXISTS ${_tire}/tire.bvh
               STDOUT_RE "  1 +230[.]0 +0[.]0 [^
]*  energy 1
^^  6 +205[.]0 +0[.]0 [^
]*  energy 0
"
               PROPERTIES FIXTURES_REQUIRED cli_interp_energy)
  gmi_cli_test(NAME cli.chain.style_columns_missing
               ARGS chain^^${_e}^^--path^^${PROJECT_SOURCE_DIR}/tests/data/chain/turns.csv^^-o^^${_o}
               RC 1 STDERR_ONE_LINE STDOUT_EMPTY ABSENT ${_o}
               STDERR_RE "turns[.]csv: the path gives 0 declared value[(]s[)] per row, model 'walk-energy' has 1 declared axis/axes [(]energy[)]"
               PROPERTIES FIXTURES_REQUIRED cli_interp_energy)
  # Issue 24, item 15: inputs refused before the model is walked (any model: these come first),
  # one line naming the option or the CSV line, nothing written. --track naming -o's or --plot's
  # file was silently overwritten; --segments with a displacement list silently ignored; a 1e300
  # row or --start 1e308,1e308 ended in "bvh write: frame 0 holds a non-finite number".
  set(_data ${PROJECT_SOURCE_DIR}/tests/data/chain)
  gmi_cli_test(NAME cli.chain.track_is_output
               ARGS chain^^${_m}^^--path^^${_data}/turns.csv^^-o^^${_o}^^--track^^${_o}
               RC 1 STDERR_ONE_LINE STDOUT_EMPTY ABSENT ${_o}
               STDERR_RE "^gmi: error: --track: names the file of -o [(][^\n]*never[.]bvh[)]"
               PROPERTIES FIXTURES_REQUIRED cli_interp_model)
  set(_t ${CMAKE_CURRENT_BINARY_DIR}/never-track.svg)
  gmi_cli_test(NAME cli.chain.track_is_plot
               ARGS chain^^${_m}^^--path^^${_data}/turns.csv^^-o^^${_o}^^--track^^${_t}^^--plot^^${_t}
               RC 1 STDERR_ONE_LINE STDOUT_EMPTY ABSENT ${_o} ${_t}
               STDERR_RE "^gmi: error: --track: names the file of --plot"
               PROPERTIES FIXTURES_REQUIRED cli_interp_model)
  gmi_cli_test(NAME cli.chain.segments_with_displacements
               ARGS chain^^${_m}^^--path^^${_data}/turns.csv^^-o^^${_o}^^--segments^^8
               RC 1 STDERR_ONE_LINE STDOUT_EMPTY ABSENT ${_o}
               STDERR_RE "^gmi: error: --segments: [^\n]*turns[.]csv is a displacement list: it walks one segment per row"
               PROPERTIES FIXTURES_REQUIRED cli_interp_model)
  gmi_cli_test(NAME cli.chain.start_beyond_range
               ARGS chain^^${_m}^^--path^^${_data}/turns.csv^^-o^^${_o}^^--start^^1e308,1e308
               RC 1 STDERR_ONE_LINE STDOUT_EMPTY ABSENT ${_o}
               STDERR_RE "^gmi: error: --start: '1e308,1e308' is beyond [+]-1e9"
               PROPERTIES FIXTURES_REQUIRED cli_interp_model)
  gmi_cli_test(NAME cli.chain.row_beyond_range
               ARGS chain^^${_m}^^--path^^${_data}/huge-row.csv^^-o^^${_o}
               RC 1 STDERR_ONE_LINE STDOUT_EMPTY ABSENT ${_o}
               STDERR_RE "^gmi: error: [^\n]*huge-row[.]csv:4: 'forward' = 1e[+]300 is beyond [+]-1e9"
               PROPERTIES FIXTURES_REQUIRED cli_interp_model)
endif()
# The picture test draws text through Cairo: fontconfig's process-wide cache is not freed at exit.
if(TARGET gmi_chain_tests)
  set_tests_properties(gmi_chain_tests PROPERTIES ENVIRONMENT
                       "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endif()
