# gmi_bench_bvh: BVH parse/write throughput on the largest real BVH file and forward kinematics
# per frame (Bandai 22-joint and CMU 31-joint skeletons). Data: ../shared/data/mocap.
add_executable(gmi_bench_bvh bvh_bench.cpp)
target_link_libraries(gmi_bench_bvh PRIVATE gmi::options gmi::motion benchmark::benchmark)
target_compile_definitions(gmi_bench_bvh PRIVATE GMI_MOCAP_DIR="${PROJECT_SOURCE_DIR}/../shared/data/mocap")
