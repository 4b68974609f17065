# gmi_bench_align: pose-distance cost matrix and DTW for two real 300-frame clips, and the whole
# alignment of the 26 group-A Bandai walks to a reference. Data: ../shared/data/mocap.
add_executable(gmi_bench_align align_bench.cpp)
target_link_libraries(gmi_bench_align PRIVATE gmi::options gmi::align benchmark::benchmark)
target_compile_definitions(gmi_bench_align PRIVATE GMI_MOCAP_DIR="${PROJECT_SOURCE_DIR}/../shared/data/mocap")
