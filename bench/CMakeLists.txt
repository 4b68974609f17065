# Google Benchmark programs, one per module; bench/run.sh runs them all (make bench).
# bench/common: helpers shared by the programs (the generated reaching family).
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/common)
foreach(module bvh motion align geostat interp gen eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
