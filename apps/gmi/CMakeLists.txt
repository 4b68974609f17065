# The gmi executable. One cmd_*.cpp per command family; list new ones here.
add_executable(gmi
  main.cpp
  cmd_bvh.cpp
  cmd_generate.cpp
  cmd_geostat.cpp
  cmd_model.cpp
  cmd_demo.cpp
  cmd_align.cpp
  cmd_chain.cpp
)
target_link_libraries(gmi PRIVATE gmi::options gmi::gmi CLI11::CLI11 nlohmann_json::nlohmann_json)
