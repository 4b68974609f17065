add_executable(gmi_bench_interp interp_bench.cpp)
target_link_libraries(gmi_bench_interp PRIVATE gmi::options gmi::interp benchmark::benchmark)
