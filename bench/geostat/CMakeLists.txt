add_executable(gmi_bench_geostat geostat_bench.cpp)
target_link_libraries(gmi_bench_geostat PRIVATE gmi::options gmi::geostat benchmark::benchmark)
# The long check of write_shortest against std::to_chars (not a benchmark of Google Benchmark's:
# a plain program, exit status 1 on a mismatch).
add_executable(gmi_shortest_check shortest_check.cpp)
target_link_libraries(gmi_shortest_check PRIVATE gmi::options gmi::geostat)
