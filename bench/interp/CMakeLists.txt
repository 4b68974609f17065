add_executable(gmi_bench_interp interp_bench.cpp)
target_link_libraries(gmi_bench_interp PRIVATE gmi::options gmi::interp gmi::gen benchmark::benchmark)
# The reliability map at N = 69 beside one synthesis (issue 13).
add_executable(gmi_bench_reliability_grid reliability_grid_bench.cpp)
target_link_libraries(gmi_bench_reliability_grid PRIVATE gmi::options gmi::interp gmi::gen benchmark::benchmark)
# Aiming (constraint correction at synthesis) against one plain synthesis, per motion (issue 10).
add_executable(gmi_bench_aim aim_bench.cpp)
target_link_libraries(gmi_bench_aim PRIVATE gmi::options gmi::interp gmi::gen benchmark::benchmark)
# The C ABI's synthesis (libgmi.so) beside the C++ Synthesizer's, per output frame (issue 25).
add_executable(gmi_bench_capi capi_bench.cpp)
target_link_libraries(gmi_bench_capi PRIVATE gmi::options gmi::interp gmi::gen gmi_c benchmark::benchmark)
# The live steering controller (issue 26): advance() per character per frame at 60 fps on the
# 26-walk model (median, p99) and a crowd of 1,000 characters on one core.
add_executable(gmi_bench_steer steer_bench.cpp)
target_link_libraries(gmi_bench_steer PRIVATE gmi::options gmi::interp gmi::eval benchmark::benchmark)
target_compile_definitions(gmi_bench_steer PRIVATE GMI_MOCAP_DIR="${PROJECT_SOURCE_DIR}/../shared/data/mocap")
