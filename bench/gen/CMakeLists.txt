# gmi_bench_gen: the procedural reaching generator: one noisy clip, and the demo's 16-clip family in
# memory (what `gmi generate reach` computes before writing files).
add_executable(gmi_bench_gen gen_bench.cpp)
target_link_libraries(gmi_bench_gen PRIVATE gmi::options gmi::gen benchmark::benchmark)
