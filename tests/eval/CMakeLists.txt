# Real-data regression on the Bandai walks: Release only (label slow; the sanitizer build does not
# compile it).
if(NOT GMI_SANITIZE)
  gmi_test(NAME gmi_walk_tests SOURCES walk_test.cpp DEPS gmi::eval LABELS eval slow)
endif()
# Ground truth of the demo family against a per-pose synthesis at unseen targets.
gmi_test(NAME gmi_ground_truth_tests SOURCES ground_truth_test.cpp DEPS gmi::interp gmi::gen LABELS eval)
# Issue 30: the style demo's gait measures on a real walk (one BVH of ../shared).
gmi_test(NAME gmi_style_tests SOURCES style_test.cpp DEPS gmi::eval LABELS eval)
# The expected error (issue 31): the conformal quantile, Spearman, the closed-form leave-one-out
# deviation against an explicit solve, and the intervals against the reaching family's truth.
gmi_test(NAME gmi_expected_error_tests SOURCES expected_error_test.cpp DEPS gmi::eval gmi::gen
         LABELS eval)

# The reliability tools through the real executable (issue 13): gmi map and gmi variogram on a
# small generated family, their figures, numbers and errors (exit 1, one line, nothing written).
if(TARGET gmi)
  set(_r ${CMAKE_CURRENT_BINARY_DIR}/cli_reliability)
  gmi_cli_test(NAME cli.reliability.family
               ARGS generate reach --samples 8 --seed 2 -q -o ${_r}/fam
               CLEAN ${_r} EXISTS ${_r}/fam/reach.toml
               PROPERTIES FIXTURES_SETUP cli_rel_family)
  gmi_cli_test(NAME cli.reliability.build ARGS build ${_r}/fam/reach.toml -o ${_r}/m.gmi -q
               EXISTS ${_r}/m.gmi
               PROPERTIES FIXTURES_REQUIRED cli_rel_family FIXTURES_SETUP cli_rel_model)
  # The expected error (issue 31): printed by gmi synth, calibrated by gmi eval's leave-one-out.
  gmi_cli_test(NAME cli.synth.expected_error ARGS synth ${_r}/m.gmi --at 100,100 -o ${_r}/e.bvh
               STDOUT_RE "expected error: pose [0-9.e+-]+ \\(80% interval [0-9.e+-]+ to [0-9.e+-]+, cm\\), effector position [0-9.e+-]+ \\(80% interval [0-9.e+-]+ to [0-9.e+-]+, cm\\), measured miss [0-9.e+-]+\n"
               EXISTS ${_r}/e.bvh PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  # At a sample: the model's measured reproduction error of it (under 0.01 cm on this family).
  gmi_cli_test(NAME cli.synth.expected_error_at_sample ARGS synth ${_r}/m.gmi --at 0,200 -o ${_r}/s.bvh
               STDOUT_RE "rho = 1\\.0000\nexpected error: pose 0\\.00[0-9]+ \\(80% interval 0\\.00[0-9]+ to 0\\.00[0-9]+, cm\\)"
               PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.eval.expected_error ARGS eval ${_r}/fam/reach.toml --samples 5 -q
               STDOUT_RE "expected pose error: Spearman -?[0-9.]+ with the measured one, 80% intervals cover [0-9]+% of the 8 samples[^\n]*; rho: Spearman -?[0-9.]+\nexpected effector position error: Spearman"
               PROPERTIES FIXTURES_REQUIRED cli_rel_family)
  gmi_cli_test(NAME cli.reduce.max_error ARGS reduce ${_r}/fam/reach.toml --max-error 1e9 -q -o ${_r}/red.toml
               STDOUT_RE "expected error\n   1  [^\n]+ [0-9.e+-]+\n^^stopped: D \\+ 2 = 4 samples remain"
               EXISTS ${_r}/red.toml PROPERTIES FIXTURES_REQUIRED cli_rel_family)
  gmi_cli_test(NAME cli.reduce.max_error_tight ARGS reduce ${_r}/fam/reach.toml --max-error 1e-9 -q -o ${_r}/red0.toml
               STDOUT_RE "stopped: the best remaining candidate's expected pose error [0-9.e+-]+ > 1e-09\nkept 8 of 8"
               PROPERTIES FIXTURES_REQUIRED cli_rel_family)
  gmi_cli_test(NAME cli.reduce.max_error_bad ARGS reduce ${_r}/fam/reach.toml --max-error 0 -q -o ${_r}/never.toml
               RC 2 ABSENT ${_r}/never.toml STDERR_RE "--max-error: expected an error > 0 in the clips' units, got '0'"
               PROPERTIES FIXTURES_REQUIRED cli_rel_family)
  gmi_cli_test(NAME cli.reduce.max_error_and_tau ARGS reduce ${_r}/fam/reach.toml --max-error 2 --tau 0.8 -q -o ${_r}/never.toml
               RC 2 ABSENT ${_r}/never.toml STDERR_RE "--tau excludes --max-error"
               PROPERTIES FIXTURES_REQUIRED cli_rel_family)
  gmi_cli_test(NAME cli.map.expected_error ARGS map ${_r}/m.gmi --expected-error --resolution 30 -o ${_r}/expected.png
               STDERR_RE "wrote [^\n]*expected.png: 30 x 30 cells, expected_error from [0-9.]+ to [0-9.]+"
               EXISTS ${_r}/expected.png PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.map.expected_error_csv ARGS map ${_r}/m.gmi --expected-error --resolution 5 --x-range 0,220 --y-range 0,200 --csv
               STDOUT_RE "^turn,height,expected_error\n22,20,[0-9.]+\n66,20,"
               PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.suggest.error_after ARGS suggest ${_r}/m.gmi --criterion error-after --count 2 --csv
               STDOUT_RE "^rank,turn,height,rho,min_after,mean_after,nu_after,error_after,loo_after,distance,expected_after\n1,[^\n]*,[0-9.e+-]+\n2,"
               PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.map.help ARGS map --help
               STDOUT_RE "Example[s]*:^^gmi map reach.gmi -o map.png^^--fix^^--csv")
  gmi_cli_test(NAME cli.map.png ARGS map ${_r}/m.gmi --resolution 40 -o ${_r}/map.png
               STDERR_RE "wrote [^\n]*map.png: 40 x 40 cells, rho from 0\\.[0-9]+ to 0\\.[0-9]+"
               EXISTS ${_r}/map.png PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.map.svg ARGS map ${_r}/m.gmi --axes height,turn --resolution 20 -o ${_r}/map.svg
               EXISTS ${_r}/map.svg PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.map.csv ARGS map ${_r}/m.gmi --resolution 5 --x-range 0,220 --y-range 0,200 --csv
               STDOUT_RE "^turn,height,rho\n22,20,0\\.[0-9]+\n66,20,"
               PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.map.bad_axis ARGS map ${_r}/m.gmi --axes 0,5 -o ${_r}/never.png RC 1
               STDERR_RE "^gmi: error: --axes: '5' is not an axis of the model [(]hint: the axes are 0 = turn, 1 = height[)]"
               STDERR_ONE_LINE ABSENT ${_r}/never.png PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.map.same_axes ARGS map ${_r}/m.gmi --axes turn,0 -o ${_r}/never.png RC 1
               STDERR_RE "grid axis_x, axis_y: both are axis 0" STDERR_ONE_LINE ABSENT ${_r}/never.png
               PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.map.bad_extension ARGS map ${_r}/m.gmi -o ${_r}/never.pdf RC 1
               STDERR_RE "-o: '[^']*never.pdf' is neither .png nor .svg" STDERR_ONE_LINE
               ABSENT ${_r}/never.pdf PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.map.error ARGS map ${_r}/m.gmi --resolution 30 --error --error-resolution 5 -q -o ${_r}/map-error.png
               STDERR_RE "wrote [^\n]*map-error.png: 30 x 30 cells, rho from [0-9.]+ to [0-9.]+[;] control error from [0-9.e+-]+ to [0-9.e+-]+"
               EXISTS ${_r}/map-error.png PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.map.error_csv ARGS map ${_r}/m.gmi --resolution 2 --error --error-resolution 2 --error-levels 1,2 -q --csv
               STDOUT_RE "^turn,height,rho\n([^\n]+\n)+turn,height,error\n[0-9.e+-]+,[0-9.e+-]+,[0-9.e+-]+\n"
               PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.map.error_bad_levels ARGS map ${_r}/m.gmi --error --error-levels 3,2 -o ${_r}/never.png RC 1
               STDERR_RE "^gmi: error: --error-levels: '3,2' is not ascending and positive" STDERR_ONE_LINE
               ABSENT ${_r}/never.png PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.map.error_levels_alone ARGS map ${_r}/m.gmi --error-levels 1,2 -o ${_r}/never.png RC 1
               STDERR_RE "--error-levels: given without --error" STDERR_ONE_LINE
               ABSENT ${_r}/never.png PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.map.bad_range ARGS map ${_r}/m.gmi --x-range 5,1 -o ${_r}/never.png RC 1
               STDERR_RE "--x-range: needs LO,HI with LO < HI" STDERR_ONE_LINE
               ABSENT ${_r}/never.png PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  # A one-axis model (issue 24: no --axes given used to fail with "'1' is not an axis"): rho along
  # the axis as a line; 1 at each of the four sticks' controls 0, 10, 20, 30.
  set(_s ${CMAKE_CURRENT_BINARY_DIR}/cli_one_axis)
  gmi_cli_test(NAME cli.map.one_axis_build
               ARGS build ${PROJECT_SOURCE_DIR}/tests/data/interp/sticks/sticks.toml -q -o ${_s}/sticks.gmi
               CLEAN ${_s} EXISTS ${_s}/sticks.gmi PROPERTIES FIXTURES_SETUP cli_one_axis)
  gmi_cli_test(NAME cli.map.one_axis ARGS map ${_s}/sticks.gmi -o ${_s}/line.png
               STDERR_RE "wrote [^\n]*line.png: 200 points along a, rho from 0\\.[0-9]+ to 0\\.[0-9]+"
               EXISTS ${_s}/line.png PROPERTIES FIXTURES_REQUIRED cli_one_axis)
  gmi_cli_test(NAME cli.map.one_axis_csv ARGS map ${_s}/sticks.gmi --axes a --x-range 0,30 --resolution 4 --csv
               STDOUT_RE "^a,rho\n0,1\\.000000\n10,1\\.000000\n20,1\\.000000\n30,1\\.000000\n$"
               PROPERTIES FIXTURES_REQUIRED cli_one_axis)
  gmi_cli_test(NAME cli.map.one_axis_fix ARGS map ${_s}/sticks.gmi --fix 0=1 -o ${_s}/never.png RC 1
               STDERR_RE "^gmi: error: --fix: the model has one axis: nothing to hold fixed" STDERR_ONE_LINE
               ABSENT ${_s}/never.png PROPERTIES FIXTURES_REQUIRED cli_one_axis)
  gmi_cli_test(NAME cli.variogram.help ARGS variogram --help
               STDOUT_RE "Examples:^^gmi variogram reach.gmi --manifest fam/reach.toml --frame 40 -o v40.png^^--over-time")
  gmi_cli_test(NAME cli.variogram.frame
               ARGS variogram ${_r}/m.gmi --manifest ${_r}/fam/reach.toml --frame 10 -q -o ${_r}/v10.png
               STDERR_RE "wrote [^\n]*v10.png: 28 pairs at frame 10"
               EXISTS ${_r}/v10.png PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.variogram.json
               ARGS variogram ${_r}/m.gmi --manifest ${_r}/fam/reach.toml --frame 10 -q --json
               STDOUT_RE "\"frame\": 10,^^\"pairwise\": true^^\"theta2\": [0-9.e+-]+^^\"pairs\": .^^\"gamma\": "
               PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.variogram.over_time
               ARGS variogram ${_r}/m.gmi --over-time --csv -o ${_r}/theta.svg
               STDOUT_RE "^frame,theta0,theta1,theta2,p,sill\n0,0,[0-9.e+-]+,[0-9.e+-]+,"
               EXISTS ${_r}/theta.svg PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.variogram.bad_frame
               ARGS variogram ${_r}/m.gmi --manifest ${_r}/fam/reach.toml --frame 999 -o ${_r}/never.png RC 1
               STDERR_RE "^gmi: error: frame 999: outside the model's aligned frames .0, [0-9]+[)]"
               STDERR_ONE_LINE ABSENT ${_r}/never.png PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.variogram.nothing_to_draw ARGS variogram ${_r}/m.gmi -o ${_r}/never.png RC 1
               STDERR_RE "pass --frame F or --over-time" STDERR_ONE_LINE ABSENT ${_r}/never.png
               PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  # Issue 24: without --manifest, the embedded manifest's relative clip paths resolve against the
  # manifest's folder recorded at build time, not the current folder (the test runs in another:
  # cli_elsewhere); main said "<manifest>:19: clip 'reach_00': cannot load: <cwd>/reach_00.bvh".
  set(_elsewhere ${CMAKE_CURRENT_BINARY_DIR}/cli_elsewhere)
  file(MAKE_DIRECTORY ${_elsewhere})
  gmi_cli_test(NAME cli.variogram.embedded_manifest_from_another_folder
               ARGS variogram ${_r}/m.gmi --frame 10 -q --json
               STDOUT_RE "\"frame\": 10,^^\"pairwise\": true^^\"pairs\": ."
               PROPERTIES FIXTURES_REQUIRED cli_rel_model WORKING_DIRECTORY ${_elsewhere})
  # A clip gone since the build: the message names the recorded manifest and the clip's path in
  # its folder (a family of its own, one clip removed after the build).
  set(_g ${CMAKE_CURRENT_BINARY_DIR}/cli_paths)
  gmi_cli_test(NAME cli.paths.family ARGS generate reach --samples 8 --seed 2 -q -o ${_g}/fam
               CLEAN ${_g} EXISTS ${_g}/fam/reach.toml PROPERTIES FIXTURES_SETUP cli_paths_family)
  gmi_cli_test(NAME cli.paths.build ARGS build ${_g}/fam/reach.toml -o ${_g}/m.gmi -q
               EXISTS ${_g}/m.gmi
               PROPERTIES FIXTURES_REQUIRED cli_paths_family FIXTURES_SETUP cli_paths_model)
  add_test(NAME cli.paths.remove_clip COMMAND ${CMAKE_COMMAND} -E rm ${_g}/fam/reach_03.bvh)
  set_tests_properties(cli.paths.remove_clip PROPERTIES LABELS cli
                       FIXTURES_REQUIRED cli_paths_model FIXTURES_SETUP cli_paths_removed)
  gmi_cli_test(NAME cli.paths.missing_clip_names_the_manifest
               ARGS variogram ${_g}/m.gmi --frame 10 -q --json RC 1 STDERR_ONE_LINE STDOUT_EMPTY
               STDERR_RE "^gmi: error: ${_g}/fam/reach.toml:[0-9]+: clip 'reach_03': cannot load: ${_g}/fam/reach_03.bvh: cannot open"
               PROPERTIES FIXTURES_REQUIRED cli_paths_removed
                          WORKING_DIRECTORY ${_elsewhere})
endif()
# Greedy reduction, capture suggestions and the reliability figures on a small generated family.
gmi_test(NAME gmi_reliability_tools_tests SOURCES reliability_tools_test.cpp DEPS gmi::eval gmi::gen LABELS eval)
if(TARGET gmi)
  set(_r ${CMAKE_CURRENT_BINARY_DIR}/cli_reliability)
  gmi_cli_test(NAME cli.reduce.help ARGS reduce --help
               STDOUT_RE "Examples:^^gmi reduce fam/reach.toml --tau 0.85 -o fam/reduced.toml")
  gmi_cli_test(NAME cli.reduce.run ARGS reduce ${_r}/fam/reach.toml --tau 0.99 -q -o ${_r}/reduced.toml
               STDOUT_RE "stopped: the best remaining candidate has rho = 0\\.[0-9]+ < tau = 0.99^^kept 8 of 8 samples"
               EXISTS ${_r}/reduced.toml PROPERTIES FIXTURES_REQUIRED cli_rel_family)
  gmi_cli_test(NAME cli.reduce.bad_tau ARGS reduce ${_r}/fam/reach.toml --tau 1.5 -o ${_r}/never.toml RC 1
               STDERR_RE "^gmi: error: tau: 1.5[0-9]* is outside .0, 1." STDERR_ONE_LINE
               ABSENT ${_r}/never.toml PROPERTIES FIXTURES_REQUIRED cli_rel_family)
  gmi_cli_test(NAME cli.suggest.help ARGS suggest --help STDOUT_RE "Examples:^^gmi suggest reach.gmi --count 5")
  gmi_cli_test(NAME cli.suggest.csv ARGS suggest ${_r}/m.gmi --count 3 --csv
               STDOUT_RE "^rank,turn,height,rho,min_after,mean_after,nu_after,error_after,loo_after,distance\n1,[0-9.e+-]+,[0-9.e+-]+,[01]\\.[0-9]+,[01]\\.[0-9]+,[01]\\.[0-9]+,[0-9.e+-]+,[0-9.e+-]+,[0-9.e+-]+,[0-9.e+-]+\n2,[^\n]*\n3,"
               PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.suggest.lowest ARGS suggest ${_r}/m.gmi --count 3 --criterion lowest --csv
               STDOUT_RE "^rank,turn,height,rho\n1,[0-9.e+-]+,[0-9.e+-]+,[01]\\.[0-9]+\n2,[^\n]*\n3,"
               PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.suggest.table ARGS suggest ${_r}/m.gmi --count 2
               STDOUT_RE "^rank +turn \\[deg\\] +height \\[cm\\] +rho +min after^^[(][0-9]+ candidates near the samples' hull[;] [0-9]+ grid points beyond it left out[)]"
               PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  gmi_cli_test(NAME cli.suggest.bad_count ARGS suggest ${_r}/m.gmi --count 0 RC 1
               STDERR_RE "suggest count: 0[;] need 1 to 1000" STDERR_ONE_LINE
               PROPERTIES FIXTURES_REQUIRED cli_rel_model)
endif()
if(TARGET gmi)
  set(_r ${CMAKE_CURRENT_BINARY_DIR}/cli_reliability)
  gmi_cli_test(NAME cli.eval.help ARGS eval --help
               STDOUT_RE "Examples:^^gmi eval fam/reach.toml --samples 200 --plots fam/eval")
  gmi_cli_test(NAME cli.eval.model ARGS eval ${_r}/m.gmi --samples 20 -q
               STDOUT_RE "at 20 random targets^^[|] all [|] 20 [|] [0-9.]+ [|] [0-9.]+ [|]^^Pearson.error, rho. = -?[0-9.]+"
               PROPERTIES FIXTURES_REQUIRED cli_rel_model)
  # Every mode from the same manifest at the same targets (the numbers' equality with single-mode
  # runs: tests/eval/reliability_tools_test.cpp, Compare.RowsAreTheSingleModeRuns). Label slow: it
  # builds five models, 32 s in the sanitizer run, whose coverage of compare_modes is that test.
  gmi_cli_test(NAME cli.eval.compare LABELS slow ARGS eval ${_r}/fam/reach.toml --samples 10 -q --compare
               STDOUT_RE "at 10 random targets, rho from the per-pose model:^^[|] per-pose [|] all [|] 10 [|] [0-9.]+ [|] [0-9.]+ [|]^^[|] per-element [|] all [|] 10 [|]^^[|] rbf [|] all [|] 10 [|]^^[|] trend [|] all [|] 10 [|]^^[|] blend-space [|] all [|] 10 [|]^^Pearson correlation of error with rho: per-pose -?[0-9.]+[;]^^leave-one-out"
               PROPERTIES FIXTURES_REQUIRED cli_rel_family)
  # Issue 24: a model's embedded manifest finds its relative clips from any folder (main refused
  # it: "clip 'reach_00': cannot load: <cwd>/reach_00.bvh"). Label slow: five models, as above.
  gmi_cli_test(NAME cli.eval.compare_model_relative_clips LABELS slow
               ARGS eval ${_r}/m.gmi --samples 10 -q --compare
               STDOUT_RE "at 10 random targets, rho from the per-pose model:^^[|] per-pose [|] all [|] 10 [|]"
               PROPERTIES FIXTURES_REQUIRED cli_rel_model WORKING_DIRECTORY ${_elsewhere})
  gmi_cli_test(NAME cli.eval.manifest ARGS eval ${_r}/fam/reach.toml --samples 10 -q --plots ${_r}/eval
               STDOUT_RE "leave-one-out .p = [^)]+.: pose error^^[|] reach_07 [|] [0-9.]+ [|]"
               EXISTS ${_r}/eval/loo.png ${_r}/eval/error-vs-rho.png
               PROPERTIES FIXTURES_REQUIRED cli_rel_family)
endif()

# Issue 32: gmi demo --walk and gmi eval on the manifest it writes print one pose error, the mean
# over the 26 walks (2.17292 cm: the demo's 2.17, eval's 2.173), and eval the per-walk figure of
# tests/eval/walk_test.cpp (Walk.GmiEvalAndGmiDemoWalkGiveALeftOutWalkOnePoseError). Release
# only (label slow): the per-pose leave-one-out of 26 real walks, twice.
if(TARGET gmi)
  set(_w ${CMAKE_CURRENT_BINARY_DIR}/cli_walk)
  gmi_cli_test(NAME cli.demo.walk_pose_error LABELS slow
               ARGS demo --walk --modes per-pose -q -o ${_w}
                    --data ${PROJECT_SOURCE_DIR}/../shared/data/mocap/bandai-namco-research-motiondataset
               STDOUT_RE "[|] mode [|] pose error cm [|]^^[|] per-pose [|] 2[.]17 [|]"
               CLEAN ${_w} EXISTS ${_w}/walk.toml ${_w}/table.csv
               PROPERTIES FIXTURES_SETUP cli_walk_demo)
  gmi_cli_test(NAME cli.eval.walk_pose_error LABELS slow
               ARGS eval ${_w}/walk.toml --samples 1 -q
               STDOUT_RE "leave-one-out .p = 0[.]5.: pose error, file units^^[|] dataset-2_walk-turn-left_normal_012 [|] 1[.]259 [|]^^mean over samples: 2[.]173\n"
               PROPERTIES FIXTURES_REQUIRED cli_walk_demo)
endif()

# Issue 30: the style axis. gmi demo --walk --style on a reduced subset (6 walks of each style:
# forward and left measured, energy declared per group), per style and overall, the normal walks
# from the other two styles, the in-between energies at forward 210, left 0 cm beside each style's
# own model there (a model of its 6 walks alone, forward and left) and the 5 walks nearest, each
# style's cadence spread and the figure; the full run (74 walks) is docs/results.md's. Release
# only (label slow): 14 s there. Its options need --walk and --style (usage errors).
if(TARGET gmi)
  set(_st ${CMAKE_CURRENT_BINARY_DIR}/cli_style)
  gmi_cli_test(NAME cli.demo.walk_style LABELS slow
               ARGS demo --walk --style --per-style 6 --modes per-pose -q -o ${_st}
                    --data ${PROJECT_SOURCE_DIR}/../shared/data/mocap/bandai-namco-research-motiondataset
               STDOUT_RE "[|] per-pose [|] all [|] 18 [|] [0-9.]+ [|]^^[|] per-pose [|] exhausted [|] 6 [|]^^[|] per-pose [|] normal [|] 6 [|]^^[|] per-pose [|] active [|] 6 [|]^^Per-pose axis factors .forward, left, energy.^^The normal clips from the exhausted and active clips only .a model of those 12^^[|] energy 0[.]25 [|] 210[.][0-9], -?[01][.][0-9] [|]^^[|] exhausted's own model .6 clips. [|] 210[.][0-9], -?[01][.][0-9] [|]^^[|] normal's own model .6 clips. [|] 210[.][0-9], -?[01][.][0-9] [|]^^[|] active's own model .6 clips. [|] 210[.][0-9], -?[01][.][0-9] [|]^^[|] captured active .5 clips, mean. [|]^^Cadence over all the clips of each style, mean .sd. .bootstrap 95% interval of the mean.: exhausted [0-9.]+ .[0-9.]+. .[0-9.]+, [0-9.]+.; normal"
               CLEAN ${_st}
               EXISTS ${_st}/walk-style.toml ${_st}/walk-style.gmi ${_st}/table.md ${_st}/styles.png
                      ${_st}/styles/energy-0.75.bvh)
  # Without --modes: every mode but per-element (its 74-walk leave-one-out takes about 20 min),
  # per-pose's rows followed by rbf's.
  gmi_cli_test(NAME cli.demo.walk_style_default_modes LABELS slow
               ARGS demo --walk --style --per-style 3 -q -o ${_st}-default
                    --data ${PROJECT_SOURCE_DIR}/../shared/data/mocap/bandai-namco-research-motiondataset
               STDOUT_RE "[|] per-pose [|] active [|] 3 [|][^\n]*\n[|] rbf [|] all [|] 9 [|]^^[|] trend [|] all [|] 9 [|]^^[|] blend-space [|] all [|] 9 [|]"
               CLEAN ${_st}-default)
  gmi_cli_test(NAME cli.demo.style_needs_walk ARGS demo --style RC 2 STDERR_ONE_LINE
               STDERR_RE "--style requires --walk")
  gmi_cli_test(NAME cli.demo.per_style_needs_style ARGS demo --walk --per-style 3 RC 2
               STDERR_ONE_LINE STDERR_RE "--per-style requires --style")
  gmi_cli_test(NAME cli.demo.style_not_footprints ARGS demo --walk --style --footprints RC 2
               STDERR_ONE_LINE STDERR_RE "--footprints excludes --style")
endif()
