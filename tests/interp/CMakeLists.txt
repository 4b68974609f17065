gmi_test(NAME gmi_interp_tests SOURCES manifest_test.cpp manifest_writer_test.cpp interp_test.cpp
  kernel_test.cpp baselines_test.cpp reliability_tools_test.cpp footprints_test.cpp
  keyframes_test.cpp aim_test.cpp closed_loo_test.cpp repeated_takes_test.cpp declared_axes_test.cpp
  DEPS gmi::interp gmi::gen gmi::metrics LABELS interp)
# The reliability tests again on the baseline instruction set: GMI_NO_AVX2 keeps the fallbacks of
# the AVX2 kernels (src/geostat/quadratic_forms.cpp, src/geostat/vector_exp.cpp).
if(TARGET gmi_interp_tests)
  add_test(NAME gmi_interp_tests_no_avx2
           COMMAND gmi_interp_tests --gtest_color=no --gtest_filter=Reliabilit*)
  set_tests_properties(gmi_interp_tests_no_avx2 PROPERTIES LABELS interp ENVIRONMENT GMI_NO_AVX2=1)
endif()

# Hostile input (manifests, model files, extrapolation) and the fuzz corpus replayed through the
# readers (tests/data/fuzz/<reader>/: every file must be read or refused with gmi::Error).
gmi_test(NAME gmi_hostile_tests SOURCES hostile_test.cpp ../fuzz/replay_test.cpp
  DEPS gmi::interp LABELS interp)
if(TARGET gmi_hostile_tests)
  target_include_directories(gmi_hostile_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
endif()

# The interpolator's commands through the real executable: build, model, synth, weights, and their
# errors (out of bounds, wrong dimension, damaged model file), each with its exit code and message.
if(TARGET gmi)
  set(_d ${CMAKE_CURRENT_BINARY_DIR}/cli_interp)
  gmi_cli_test(NAME cli.interp.generate ARGS generate reach --samples 8 --seed 2 -q -o ${_d}/fam
               CLEAN ${_d} EXISTS ${_d}/fam/reach.toml
               PROPERTIES FIXTURES_SETUP cli_interp_family)
  gmi_cli_test(NAME cli.interp.build ARGS build ${_d}/fam/reach.toml -o ${_d}/m.gmi -q
               EXISTS ${_d}/m.gmi
               PROPERTIES FIXTURES_REQUIRED cli_interp_family FIXTURES_SETUP cli_interp_model)
  # Without -q: the summary line and where the time went.
  # Issue 30: the manifest reference's example of a declared axis runs: 9 real walks, forward
  # and left measured, energy declared per [[group]]; gmi model marks the declared axis, and an
  # aimed synthesis between the styles keeps energy at 0.25.
  set(_we ${PROJECT_SOURCE_DIR}/examples/walk-energy.toml)
  gmi_cli_test(NAME cli.interp.declared_build ARGS build ${_we} -o ${_d}/energy.gmi -q
               EXISTS ${_d}/energy.gmi
               PROPERTIES FIXTURES_REQUIRED cli_interp_family FIXTURES_SETUP cli_interp_energy)
  gmi_cli_test(NAME cli.interp.declared_model ARGS model ${_d}/energy.gmi
               STDOUT_RE "control axes: forward .cm., left .cm., energy .declared.^^  energy +bounds .0, 1., scale 0[.]433"
               PROPERTIES FIXTURES_REQUIRED cli_interp_energy)
  gmi_cli_test(NAME cli.interp.declared_aim ARGS synth ${_d}/energy.gmi --at 210,0,0.25 --aim
                    -o ${_d}/tired.bvh
               STDOUT_RE "achieved 210,[-0-9.e]+,0[.]25 "
               EXISTS ${_d}/tired.bvh PROPERTIES FIXTURES_REQUIRED cli_interp_energy)
  gmi_cli_test(NAME cli.interp.build_timing ARGS build ${_d}/fam/reach.toml -o ${_d}/m15.gmi --p 1.5
               STDOUT_RE "wrote [^\n]*m15.gmi: 8 samples, [0-9]+ frames, [0-9]+ channels, mode per-pose, p = 1.5\n  [0-9.]+ s in all: reading and aligning [0-9.]+ s, choosing p 0\\.00 s, kernels [0-9.]+ s \\([0-9.]+ ms per frame\\)"
               EXISTS ${_d}/m15.gmi
               PROPERTIES FIXTURES_REQUIRED cli_interp_family)
  gmi_cli_test(NAME cli.interp.model ARGS model ${_d}/m.gmi
               STDOUT_RE "model 'reach': mode per-pose"
               PROPERTIES FIXTURES_REQUIRED cli_interp_model)
  gmi_cli_test(NAME cli.interp.synth ARGS synth ${_d}/m.gmi --at 100,80 -o ${_d}/s.bvh
               STDOUT_RE "wrote [^\n]*s.bvh: [0-9]+ frames at 30 fps, reliability rho = 0\\.[0-9]+"
               EXISTS ${_d}/s.bvh
               PROPERTIES FIXTURES_REQUIRED cli_interp_model FIXTURES_SETUP cli_interp_synth)
  gmi_cli_test(NAME cli.interp.synth_aim ARGS synth ${_d}/m.gmi --at 100,80 --aim 3 -o ${_d}/s_aim.bvh
               STDOUT_RE "reliability rho = 0\\.[0-9]+\naimed: [1-4] motions synthesized, kept #[0-3]; control used [-0-9.e]+,[-0-9.e]+, achieved [-0-9.e]+,[-0-9.e]+ \\(miss [-0-9.e]+ of the axes' ranges; plain [-0-9.e]+\\)"
               EXISTS ${_d}/s_aim.bvh
               PROPERTIES FIXTURES_REQUIRED cli_interp_model)
  # --positions: every joint's global position, frame by frame (tests/python compares them with
  # the Python package's to 1e-9 cm); refused when it names the BVH output itself, nothing written.
  gmi_cli_test(NAME cli.interp.synth_positions ARGS synth ${_d}/m.gmi --at 100,80 -o ${_d}/sp.bvh
               --positions ${_d}/sp.csv
               EXISTS ${_d}/sp.bvh ${_d}/sp.csv
               PROPERTIES FIXTURES_REQUIRED cli_interp_model)
  gmi_cli_test(NAME cli.interp.synth_positions_is_output ARGS synth ${_d}/m.gmi --at 100,80
               -o ${_d}/spo.bvh --positions ${_d}/spo.bvh
               RC 1 STDERR_ONE_LINE ABSENT ${_d}/spo.bvh
               STDERR_RE "gmi: error: --positions: is the same file as --output"
               PROPERTIES FIXTURES_REQUIRED cli_interp_model)
  gmi_cli_test(NAME cli.interp.synth_info ARGS info ${_d}/s.bvh
               PROPERTIES FIXTURES_REQUIRED cli_interp_synth)
  gmi_cli_test(NAME cli.interp.weights ARGS weights ${_d}/m.gmi --at 100,80 --frame 10 --csv
               STDOUT_RE "frame,rho,reach_00[^\n]*\n10,[0-9.]+,"
               PROPERTIES FIXTURES_REQUIRED cli_interp_model)
  # Errors: exit 1, the message, nothing written.
  gmi_cli_test(NAME cli.interp.synth_out_of_bounds ARGS synth ${_d}/m.gmi --at 400,80 -o ${_d}/x.bvh
               RC 1 STDERR_ONE_LINE ABSENT ${_d}/x.bvh
               STDERR_RE "gmi: error: --at: outside the samples' bounds by [0-9.]+% [^\n]*allow-extrapolation"
               PROPERTIES FIXTURES_REQUIRED cli_interp_model)
  gmi_cli_test(NAME cli.interp.synth_wrong_dimension ARGS synth ${_d}/m.gmi --at 1,2,3 -o ${_d}/x3.bvh
               RC 1 STDERR_ONE_LINE ABSENT ${_d}/x3.bvh
               STDERR_RE "has 3 value\\(s\\), the model has 2 axes \\(turn,height\\)"
               PROPERTIES FIXTURES_REQUIRED cli_interp_model)
  gmi_cli_test(NAME cli.build.help ARGS build --help
               STDOUT_RE "Examples:^^gmi generate reach -o fam && gmi build fam/reach.toml -o reach.gmi")
  gmi_cli_test(NAME cli.interp.truncated_model ARGS model ${PROJECT_SOURCE_DIR}/tests/data/interp/truncated.gmi
               RC 1 STDERR_ONE_LINE STDERR_RE "truncated.gmi: truncated model file")
endif()

# Allocation-free per-frame synthesis: every heap allocation inside the guarded region is counted
# (ALLOC_COUNTER: Release tree only); the model is built by the library.
gmi_test(NAME gmi_interp_alloc_tests SOURCES synth_alloc_test.cpp DEPS gmi::interp LABELS interp
         ALLOC_COUNTER)
