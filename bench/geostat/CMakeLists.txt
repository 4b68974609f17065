add_executable(gmi_bench_geostat geostat_bench.cpp)
target_link_libraries(gmi_bench_geostat PRIVATE gmi::options gmi::geostat benchmark::benchmark)
