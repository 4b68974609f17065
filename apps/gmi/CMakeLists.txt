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
)
target_link_libraries(gmi PRIVATE gmi::options gmi::gmi CLI11::CLI11 nlohmann_json::nlohmann_json)
# gmi serve: the server library, and the page's folder in the build tree (web/CMakeLists.txt).
target_link_libraries(gmi PRIVATE gmi::server)
target_compile_definitions(gmi PRIVATE GMI_WEB_DIR="${PROJECT_BINARY_DIR}/page")
# CLI11 is header-only and instantiating it is most of each command file's compile time (a
# precompiled header does not help: the cost is instantiation, not parsing): compile the command
# files together, a few per translation unit. Names private to a command file live in its own
# named namespace or in an anonymous one with names no other command file uses.
set_target_properties(gmi PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
