gmi_test(NAME gmi_interp_tests SOURCES manifest_test.cpp interp_test.cpp
  DEPS gmi::interp gmi::eval LABELS interp)

# Hostile input (manifests, model files, extrapolation) and the fuzz corpus replayed through the
# readers (tests/data/fuzz/<reader>/: every file must be read or refused with gmi::Error).
gmi_test(NAME gmi_hostile_tests SOURCES hostile_test.cpp ../fuzz/replay_test.cpp
  DEPS gmi::interp LABELS interp)
target_include_directories(gmi_hostile_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)

# The interpolator's commands through the real executable: build, model, synth, weights, and their
# errors (out of bounds, wrong dimension, damaged model file), each with its exit code and message.
if(TARGET gmi)
  set(_d ${CMAKE_CURRENT_BINARY_DIR}/cli_interp)
  add_test(NAME cli.interp.build_synth_weights_model
    COMMAND sh -c "rm -rf \"$1\" && \"$0\" generate reach --samples 8 --seed 2 -q -o \"$1/fam\" && \"$0\" build \"$1/fam/reach.toml\" -o \"$1/m.gmi\" -q && \"$0\" model \"$1/m.gmi\" && \"$0\" synth \"$1/m.gmi\" --at 100,80 -o \"$1/s.bvh\" && \"$0\" info \"$1/s.bvh\" > /dev/null && \"$0\" weights \"$1/m.gmi\" --at 100,80 --frame 10 --csv && echo CHECKS_OK"
            $<TARGET_FILE:gmi> ${_d}/ok)
  set_tests_properties(cli.interp.build_synth_weights_model PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "model 'reach': mode per-pose.*wrote .*s.bvh: [0-9]+ frames at 30 fps, reliability rho = 0\\.[0-9]+.*frame,rho,reach_00.*\n10,[0-9.]+,.*CHECKS_OK")
  add_test(NAME cli.interp.errors
    COMMAND sh -c "rm -rf \"$1\" && \"$0\" generate reach --samples 8 --seed 2 -q -o \"$1/fam\" && \"$0\" build \"$1/fam/reach.toml\" -o \"$1/m.gmi\" -q || exit 9; \"$0\" synth \"$1/m.gmi\" --at 400,80 -o \"$1/x.bvh\" 2>&1; echo \"exit=$?\"; \"$0\" synth \"$1/m.gmi\" --at 1,2,3 -o \"$1/x.bvh\" 2>&1; echo \"exit=$?\"; printf 'GMIMODELxx' > \"$1/bad.gmi\"; \"$0\" model \"$1/bad.gmi\" 2>&1; echo \"exit=$?\"; test ! -e \"$1/x.bvh\" && echo NOTHING_WRITTEN"
            $<TARGET_FILE:gmi> ${_d}/err)
  set_tests_properties(cli.interp.errors PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "gmi: error: --at: outside the samples' bounds by [0-9.]+% .*allow-extrapolation.*exit=1.*has 3 value\\(s\\), the model has 2 axes \\(turn,height\\).*exit=1.*bad.gmi: truncated model file.*exit=1.*NOTHING_WRITTEN")
endif()
