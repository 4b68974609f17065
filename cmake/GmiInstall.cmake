# make install PREFIX=... (cmake --install <tree> --prefix <dir>): the CLI (gmi and gmi-serve, which
# gmi serve execs from beside it), libgmi.so (the C ABI), include/gmi/gmi.h, a CMake
# package (find_package(gmi) -> gmi::gmi_c) and a pkg-config file (gmi.pc). The static C++
# libraries are not installed: the C ABI is the installed interface (docs/c-api.md).
include(CMakePackageConfigHelpers)

install(TARGETS gmi gmi-serve RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS gmi_c EXPORT gmiTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/include/gmi/gmi.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gmi)

set(gmi_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/gmi)
install(EXPORT gmiTargets NAMESPACE gmi:: DESTINATION ${gmi_cmake_dir})
file(WRITE ${PROJECT_BINARY_DIR}/gmiConfig.cmake.in [=[
@PACKAGE_INIT@
# gmi's C ABI: target gmi::gmi_c (libgmi.so and include/gmi/gmi.h).
include("${CMAKE_CURRENT_LIST_DIR}/gmiTargets.cmake")
check_required_components(gmi)
]=])
configure_package_config_file(${PROJECT_BINARY_DIR}/gmiConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/gmiConfig.cmake
                              INSTALL_DESTINATION ${gmi_cmake_dir})
# Before 1.0 a minor version may change the ABI (the SONAME carries MAJOR.MINOR).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gmiConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gmiConfig.cmake ${PROJECT_BINARY_DIR}/gmiConfigVersion.cmake
        DESTINATION ${gmi_cmake_dir})

# pkg-config: prefix relative to the .pc file, so the installed tree may be moved.
set(gmi_pc_dir ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
file(RELATIVE_PATH gmi_pc_up /${gmi_pc_dir} /)
string(REGEX REPLACE "/$" "" gmi_pc_up "${gmi_pc_up}")
file(WRITE ${PROJECT_BINARY_DIR}/gmi.pc
"prefix=\${pcfiledir}/${gmi_pc_up}
libdir=\${prefix}/${CMAKE_INSTALL_LIBDIR}
includedir=\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}

Name: gmi
Description: ${PROJECT_DESCRIPTION}: the C ABI (gmi/gmi.h)
Version: ${PROJECT_VERSION}
Libs: -L\${libdir} -lgmi
Cflags: -I\${includedir}
")
install(FILES ${PROJECT_BINARY_DIR}/gmi.pc DESTINATION ${gmi_pc_dir})
