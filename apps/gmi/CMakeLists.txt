# The gmi executable. One cmd_*.cpp per command family; list new ones here.
add_executable(gmi
  main.cpp
  cmd_bvh.cpp
  cmd_generate.cpp
  cmd_geostat.cpp
  cmd_model.cpp
  cmd_demo.cpp
  cmd_align.cpp
  cmd_reliability.cpp
  cmd_serve.cpp
  cmd_chain.cpp
  cmd_steer.cpp
  expected_error_text.cpp
)
target_link_libraries(gmi PRIVATE gmi::options gmi::gmi CLI11::CLI11 nlohmann_json::nlohmann_json)
# gmi serve execs gmi-serve (next to gmi), which alone links the server library and its HTTP
# library: the other commands' process start does not load them (cmd_serve.cpp). The page's folder
# in the build tree (web/CMakeLists.txt).
target_compile_definitions(gmi PRIVATE GMI_WEB_DIR="${PROJECT_BINARY_DIR}/page")
# libstdc++ and libgcc linked into gmi (not loaded as shared libraries): with toml++ and qhull
# also inside (src/interp), a gmi process loads only glibc's libc, libm and libmvec, and its start
# does not pay libstdc++'s symbol lookups (docs/architecture.md, "Process start"). Not in the
# sanitizer build, whose runtime expects the shared C++ library.
if(NOT GMI_SANITIZE AND NOT GMI_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_link_options(gmi PRIVATE -static-libstdc++ -static-libgcc)
endif()
add_executable(gmi-serve serve_main.cpp cmd_serve.cpp)
target_link_libraries(gmi-serve PRIVATE gmi::options gmi::interp gmi::server CLI11::CLI11)
target_compile_definitions(gmi-serve PRIVATE GMI_SERVE_IN_PROCESS
                                             GMI_WEB_DIR="${PROJECT_BINARY_DIR}/page")
add_dependencies(gmi gmi-serve)
# Command files are glue: compiled at -O0 in the sanitizer build (the root CMakeLists.txt says why).
set_target_properties(gmi gmi-serve PROPERTIES GMI_ROLE app)
# CLI11 is header-only and instantiating it is most of each command file's compile time (a
# precompiled header does not help: the cost is instantiation, not parsing): compile the command
# files together, all in one translation unit (CLI11 instantiated once, not once a batch). Names
# private to a command file live in its own named namespace or in an anonymous one with names no
# other command file uses.
set_target_properties(gmi PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
# gmi-serve's two files likewise: CLI11 instantiated once, not twice.
set_target_properties(gmi-serve PROPERTIES UNITY_BUILD ON)
