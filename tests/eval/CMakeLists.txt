gmi_test(NAME gmi_eval_tests SOURCES reach_generator_test.cpp
  DEPS gmi::eval tomlplusplus::tomlplusplus LABELS eval)
# Real-data regression on the Bandai walks: Release only (label slow; the sanitizer run skips it).
# One label only: gtest_discover_tests would read a second one as a property name.
gmi_test(NAME gmi_walk_tests SOURCES walk_test.cpp DEPS gmi::eval LABELS slow)

# gmi generate reach through the real executable: files written, exit code 0 (CHECKS_OK is printed
# only when every check passed: PASS_REGULAR_EXPRESSION alone ignores the exit code); a bad
# --layout is a usage error (exit code 2) whose message names the option and the value.
if(TARGET gmi)
  set(_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_generate_reach)
  add_test(NAME cli.generate_reach
    COMMAND sh -c "rm -rf \"$1\" && \"$0\" generate reach --samples 16 --layout scattered --seed 1 -o \"$1\" && test -f \"$1/reach.toml\" && test -f \"$1/reach_00.bvh\" && test -f \"$1/reach_15.bvh\" && test ! -e \"$1/reach_16.bvh\" && \"$0\" info \"$1/reach_07.bvh\" > /dev/null && echo CHECKS_OK"
            $<TARGET_FILE:gmi> ${_gen_dir})
  set_tests_properties(cli.generate_reach PROPERTIES LABELS "eval;cli"
    PASS_REGULAR_EXPRESSION "wrote 16 clips \\(scattered layout, seed 1, with noise\\).*CHECKS_OK")
  add_test(NAME cli.generate_reach_no_noise_grid
    COMMAND sh -c "rm -rf \"$1\" && \"$0\" generate reach --samples 10 --layout grid --no-noise -q -o \"$1\" && test -f \"$1/reach_08.bvh\" && test ! -e \"$1/reach_09.bvh\" && echo CHECKS_OK"
            $<TARGET_FILE:gmi> ${_gen_dir}_grid)
  set_tests_properties(cli.generate_reach_no_noise_grid PROPERTIES LABELS "eval;cli"
    PASS_REGULAR_EXPRESSION "wrote 9 clips \\(grid layout, seed 1, noise-free\\).*nearest rectangular grid \\(9\\).*CHECKS_OK")
  add_test(NAME cli.generate_reach_bad_layout
    COMMAND sh -c "\"$0\" generate reach --layout spiral -o \"$1\" 2>&1; rc=$?; echo \"exit=$rc\"; test $rc -eq 2"
            $<TARGET_FILE:gmi> ${_gen_dir}_bad)
  set_tests_properties(cli.generate_reach_bad_layout PROPERTIES LABELS "eval;cli"
    PASS_REGULAR_EXPRESSION "--layout.*spiral.*exit=2|spiral.*--layout.*exit=2")
  add_test(NAME cli.generate_reach_help
    COMMAND $<TARGET_FILE:gmi> generate reach --help)
  set_tests_properties(cli.generate_reach_help PROPERTIES LABELS "eval;cli"
    PASS_REGULAR_EXPRESSION "Example:.*gmi generate reach --samples 16 --layout scattered --seed 1 -o")
endif()

# Pose error, jitter and body joints (eval/motion_metrics.hpp) on a real walk and the generator.
gmi_test(NAME gmi_metrics_tests SOURCES motion_metrics_test.cpp DEPS gmi::eval LABELS eval)

# Ground truth of the demo family against a per-pose synthesis at unseen targets.
gmi_test(NAME gmi_ground_truth_tests SOURCES ground_truth_test.cpp DEPS gmi::eval LABELS eval)
