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
endif()
# The picture test draws text through Cairo: fontconfig's process-wide cache is not freed at exit.
set_tests_properties(gmi_chain_tests PROPERTIES ENVIRONMENT
                     "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
