# Modules in dependency order: core -> math -> bvh -> motion -> align -> metrics (measures of
# motions); geostat (core only); interp uses align and geostat; gen (procedural example families)
# uses interp; eval uses gen, interp and metrics. chain (footstep chains of a gait model) uses
# interp's runtime and metrics, not eval.
# Each module's own CMakeLists.txt declares its target.
foreach(module core math bvh motion align metrics geostat interp gen eval plot chain)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# libgmi: the one library the CLI, the server, the tests and the benchmarks use.
add_library(gmi_all INTERFACE)
add_library(gmi::gmi ALIAS gmi_all)
foreach(module core math bvh motion align metrics geostat interp gen eval plot chain)
  if(TARGET gmi_${module})
    target_link_libraries(gmi_all INTERFACE gmi::${module})
  endif()
endforeach()

# gmi serve's library (request handlers and HTTP layer; uses interp). Not part of gmi::gmi: only
# gmi-serve (the process gmi serve execs, apps/gmi) and its tests link it (gmi::server).
add_subdirectory(server)
