# Modules in dependency order: core -> math -> bvh -> motion -> align -> metrics (measures of
# motions); geostat (core only); runtime (using a built model) uses align and geostat; interp (the
# offline side: manifests, samples, the builder) uses runtime; gen (procedural example families)
# uses interp; eval uses gen, interp, metrics and chain (the steering evaluation compares gmi
# chain). chain (footstep chains of a gait model) uses interp's runtime and metrics, not eval.
# Each module's own CMakeLists.txt declares its target.
foreach(module core math bvh motion gltf align metrics geostat runtime interp gen eval plot chain)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# libgmi: the one library the CLI, the server, the tests and the benchmarks use.
add_library(gmi_all INTERFACE)
add_library(gmi::gmi ALIAS gmi_all)
foreach(module core math bvh motion gltf align metrics geostat runtime interp gen eval plot chain)
  if(TARGET gmi_${module})
    target_link_libraries(gmi_all INTERFACE gmi::${module})
  endif()
endforeach()

# The runtime's floor (src/runtime/CMakeLists.txt): its link interface, followed to the bottom,
# names only gmi's runtime modules, Eigen and threads. Checked here, at configure time, so that a
# dependency added to the runtime (toml++, qhull, Cairo, cpp-httplib, nlohmann, an offline module)
# stops the build; tests/runtime links a program against gmi::runtime alone.
gmi_link_closure(gmi_runtime runtime_links)
set(runtime_allowed gmi_runtime gmi_options gmi_core gmi_math gmi_bvh gmi_motion gmi_align
                    gmi_geostat Eigen3::Eigen Threads::Threads)
foreach(item IN LISTS runtime_links)
  if(NOT item IN_LIST runtime_allowed)
    message(FATAL_ERROR "gmi::runtime links ${item}: the runtime depends on Eigen and the "
                        "standard library only (src/runtime/CMakeLists.txt); allowed: ${runtime_allowed}")
  endif()
endforeach()
list(JOIN runtime_links ", " runtime_links_text)
message(STATUS "gmi::runtime's link closure: ${runtime_links_text}")

# libgmi.so, the C ABI on the runtime (include/gmi/gmi.h).
add_subdirectory(capi)

# gmi serve's library (request handlers and HTTP layer; uses interp). Not part of gmi::gmi: only
# gmi-serve (the process gmi serve execs, apps/gmi) and its tests link it (gmi::server).
add_subdirectory(server)
