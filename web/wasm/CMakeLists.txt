# The page's runtime in WebAssembly (docs/serve.md, "The runtime in the page"): the top-level
# CMakeLists.txt comes here when configured with emcmake (`make wasm`, build/wasm) and builds only
# gmi::runtime's modules and the binding (binding.cpp, embind) into gmi_runtime.mjs (an ES module)
# and gmi_runtime.wasm. No pthreads: reliability_grid runs its serial path (the hardware
# concurrency is 1 without them, so it starts no thread).
#
# Exceptions are caught (the loader and the synthesizer report errors by throwing gmi::Error):
# -fexceptions, Emscripten's JavaScript-based exception handling; the prebuilt system libraries of
# Debian's emscripten package include its libc++/libc++abi "-except" builds, so no system library is
# compiled on first use (the package's cache is frozen).
#
# Optimization: CMake's Release flags (-O3, compile and link). -O2, -flto, -msimd128 (Eigen 3.4 stays
# scalar) and no exception handling at all were measured no faster (experiments/wasm_speed).
target_compile_options(gmi_options INTERFACE -fexceptions)
target_link_options(gmi_options INTERFACE -fexceptions)

foreach(module core math bvh motion align geostat runtime)
  add_subdirectory(${PROJECT_SOURCE_DIR}/src/${module} ${PROJECT_BINARY_DIR}/src/${module})
endforeach()

add_executable(gmi_runtime_wasm binding.cpp)
target_link_libraries(gmi_runtime_wasm PRIVATE gmi::runtime)
target_link_options(gmi_runtime_wasm PRIVATE
  -lembind
  -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createGmiRuntime
  -sENVIRONMENT=web,worker
  -sALLOW_MEMORY_GROWTH=1
  -sFILESYSTEM=0)
set_target_properties(gmi_runtime_wasm PROPERTIES OUTPUT_NAME gmi_runtime SUFFIX .mjs
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/page)
