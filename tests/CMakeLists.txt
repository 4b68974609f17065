# Shared test helpers: paths to the repo's fixtures and to ../shared (data, oracle).
add_library(gmi_test_common INTERFACE)
target_include_directories(gmi_test_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_compile_definitions(gmi_test_common INTERFACE
  GMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GMI_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  GMI_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

foreach(module core math bvh motion gltf align metrics geostat interp gen eval plot chain steer cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The runtime's floor and the C ABI (libgmi.so, the example, the installed tree).
add_subdirectory(runtime)

# The Python package (python/; pytest), when it is built.
if(TARGET gmi_python)
  add_subdirectory(python)
endif()

# gmi serve (its module is outside gmi::gmi; src/CMakeLists.txt).
add_subdirectory(server)
