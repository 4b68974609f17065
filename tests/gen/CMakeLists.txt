gmi_test(NAME gmi_gen_tests SOURCES reach_generator_test.cpp carry_test.cpp
  DEPS gmi::gen tomlplusplus::tomlplusplus LABELS gen)

# gmi generate reach through the real executable: the files it writes (and no more), the clip it
# writes reads back; a bad --layout is a usage error (exit 2) naming the option and the value.
if(TARGET gmi)
  set(_g ${CMAKE_CURRENT_BINARY_DIR}/cli_generate_reach)
  gmi_cli_test(NAME cli.generate_reach LABELS gen
               ARGS generate reach --samples 16 --layout scattered --seed 1 -o ${_g}
               CLEAN ${_g}
               STDOUT_RE "wrote 16 clips \\(scattered layout, seed 1, with noise\\)"
               EXISTS ${_g}/reach.toml ${_g}/reach_00.bvh ${_g}/reach_15.bvh
               ABSENT ${_g}/reach_16.bvh
               PROPERTIES FIXTURES_SETUP cli_generated_reach)
  gmi_cli_test(NAME cli.generate_reach_info LABELS gen ARGS info ${_g}/reach_07.bvh
               PROPERTIES FIXTURES_REQUIRED cli_generated_reach)
  gmi_cli_test(NAME cli.generate_reach_no_noise_grid LABELS gen
               ARGS generate reach --samples 10 --layout grid --no-noise -q -o ${_g}_grid
               CLEAN ${_g}_grid
               STDOUT_RE "wrote 9 clips \\(grid layout, seed 1, noise-free\\)[^\n]*\n[^\n]*nearest rectangular grid \\(9\\)"
               EXISTS ${_g}_grid/reach_08.bvh ABSENT ${_g}_grid/reach_09.bvh)
  gmi_cli_test(NAME cli.generate_reach_bad_layout LABELS gen
               ARGS generate reach --layout spiral -o ${_g}_bad RC 2
               OUTPUT_RE "--layout[^\n]*spiral|spiral[^\n]*--layout" ABSENT ${_g}_bad)
  gmi_cli_test(NAME cli.generate_reach_help LABELS gen ARGS generate reach --help
               STDOUT_RE "Example:.*gmi generate reach --samples 16 --layout scattered --seed 1 -o")
endif()
