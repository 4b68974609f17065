# Google Benchmark programs, one per module; bench/run.sh runs them (make bench). They are not
# part of the default build (`make demo`, `make test` do not compile them); the target `benches`
# builds them all: `cmake --build build/release --target benches` (make bench does). The
# experiment programs are in experiments/ (experiments/README.md).
# bench/common: helpers shared by the programs (the generated reaching family; the experiments
# use it too). bench/wasm: a node script, no program, timing the page's WebAssembly synthesis
# against the native runtime's (docs/serve.md, "Measured").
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
