# libgmi.so: the C ABI (include/gmi/gmi.h, docs/c-api.md) over the runtime alone. Only the gmi_*
# functions are exported: the C++ inside (the runtime's static libraries, Eigen's templates) is
# hidden (-fvisibility=hidden for this file, --exclude-libs for the archives, and the version
# script gmi.map for what the standard library's headers mark visible), so a program may
# link libgmi.so beside any other C++ (its own Eigen, even gmi's static libraries) without clashes.
# The SONAME carries MAJOR.MINOR (libgmi.so.0.1): before 1.0 a minor version may change the ABI.
add_library(gmi_c SHARED gmi.cpp)
add_library(gmi::gmi_c ALIAS gmi_c)
target_link_libraries(gmi_c PRIVATE gmi::options gmi::runtime)
target_include_directories(gmi_c PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(gmi_c PRIVATE GMI_VERSION_STRING="${PROJECT_VERSION}")
target_link_options(gmi_c PRIVATE -Wl,--exclude-libs,ALL
                    -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/gmi.map)
set_target_properties(gmi_c PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gmi.map)
if(NOT GMI_SANITIZE AND NOT GMI_FUZZ)  # the sanitizers' runtime comes with the executable
  target_link_options(gmi_c PRIVATE -Wl,--no-undefined)
endif()
set_target_properties(gmi_c PROPERTIES
  OUTPUT_NAME gmi
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  EXPORT_NAME gmi_c
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
