# The experiment programs (experiments/README.md): one folder per question, each with its README
# (the question, the command, the result, the decision). Not timing benchmarks (those are in
# bench/) and not tests: no target of the default build, `make test` or `make bench` compiles
# them. `make experiments`, or the target `experiments` of a configured tree, builds them all:
#   cmake --build build/release --target experiments
# Each program is then build/release/experiments/<folder>/gmi_experiment_<folder>.
# experiments/common: headers the programs share; they
# also use the benchmarks' reaching-family helper (bench/common/reach_samples.hpp).
add_custom_target(experiments)

# gmi_experiment(<folder> <libraries...>): the program <folder>/<folder>_experiment.cpp.
function(gmi_experiment name)
  add_executable(gmi_experiment_${name} EXCLUDE_FROM_ALL ${name}/${name}_experiment.cpp)
  target_include_directories(gmi_experiment_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common
                                                            ${PROJECT_SOURCE_DIR}/bench/common)
  target_link_libraries(gmi_experiment_${name} PRIVATE gmi::options ${ARGN})
  set_target_properties(gmi_experiment_${name} PROPERTIES
                        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_dependencies(experiments gmi_experiment_${name})
endfunction()

# Issue 10 (reaching acceptance): rho against the error after aiming, one non-stationary term.
gmi_experiment(aim_rho gmi::eval)
# Issue 10: the reach demo's modes judged on every body joint against the noise-free truth.
gmi_experiment(body_truth gmi::eval)
# Issue 10: the turn embedded on its circle, (R sin, R cos, height).
gmi_experiment(embed gmi::eval)
# Issue 10: foot sliding of the walk demo at the ankle and the toe, captured, locked and raw.
gmi_experiment(foot_contact gmi::eval gmi::plot)
# Issue 10: the samples blended in global (chain-free) rotation space.
gmi_experiment(global_blend gmi::eval)
# Issue 10: the oracle bound of any blend of the samples.
gmi_experiment(oracle_blend gmi::eval)
# Issue 10: blend weights fitted through the decoder to joint positions predicted in position space.
gmi_experiment(position_fit gmi::eval)
# Issue 10: the rbf baseline's support radius against the paper's RBF figures.
gmi_experiment(rbf_support gmi::eval)
# Issue 13: the suggest criteria against a random capture.
gmi_experiment(suggest gmi::eval)
# Issue 26: the steering controller's orientation warp against the 90-degree turn's response.
gmi_experiment(steer_warp gmi::eval)
# Issue 11: the closed-form leave-one-out's choices against the fold-by-fold ones.
gmi_experiment(loo_choice gmi::interp gmi::gen)
# Issue 31: the expected error's definitions against rho, reaching demo and walks.
gmi_experiment(expected_error gmi::eval)
# Issue 30: the style axis's misses: the oracle blend of the extremes, cadence, the ankle.
gmi_experiment(style_axis gmi::eval gmi::plot)
