# Google Benchmark programs, one per module, and the experiment programs (gmi_experiment_*);
# bench/run.sh runs the benchmarks (make bench). They are not part of the default build (`make
# demo`, `make test` do not compile them: about an eighth of the Release tree's compile time); the target
# `benches` builds them all: `cmake --build build/release --target benches` (make bench does).
# bench/common: helpers shared by the programs (the generated reaching family).
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/common)
add_custom_target(benches)
foreach(module bvh motion align geostat interp gen eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module} EXCLUDE_FROM_ALL)
    get_property(programs DIRECTORY ${module} PROPERTY BUILDSYSTEM_TARGETS)
    if(programs)
      add_dependencies(benches ${programs})
    endif()
  endif()
endforeach()
