cmake_minimum_required(VERSION 3.25)
# make install into PREFIX (cmake --install), then the C example built against the installed tree
# alone, twice: with the C compiler and pkg-config, and as a CMake project with find_package(gmi);
# each run beside the installed gmi (run_example.cmake: the same motion and rho). The cc-built
# example's output stays in WORK/pkgconfig for gmi_runtime_tests (InstalledExample).
# -DBUILD_DIR -DPREFIX -DCC -DFLAGS (compile and link) -DLINK_FLAGS (the sanitizer tree's: their
# C++ runtime) -DSOURCE (examples/) -DMODEL -DWORK -DVERSION -DLIBDIR -DGENERATOR
file(REMOVE_RECURSE ${PREFIX} ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX}
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${out}${err}")
endif()
string(REGEX MATCH "^([0-9]+)\\.([0-9]+)" m "${VERSION}")
set(soname libgmi.so.${CMAKE_MATCH_1}.${CMAKE_MATCH_2})
foreach(f bin/gmi bin/gmi-serve ${LIBDIR}/libgmi.so ${LIBDIR}/${soname}
          ${LIBDIR}/libgmi.so.${VERSION} include/gmi/gmi.h ${LIBDIR}/cmake/gmi/gmiConfig.cmake
          ${LIBDIR}/cmake/gmi/gmiConfigVersion.cmake ${LIBDIR}/cmake/gmi/gmiTargets.cmake
          ${LIBDIR}/pkgconfig/gmi.pc)
  if(NOT EXISTS ${PREFIX}/${f})
    message(FATAL_ERROR "make install did not install ${f} into ${PREFIX}")
  endif()
endforeach()
find_program(READELF readelf REQUIRED)
execute_process(COMMAND ${READELF} -d ${PREFIX}/${LIBDIR}/libgmi.so OUTPUT_VARIABLE dyn)
if(NOT dyn MATCHES "Library soname: \\[${soname}\\]")
  message(FATAL_ERROR "libgmi.so's SONAME is not ${soname}: ${dyn}")
endif()

# 1. cc + pkg-config, nothing from the build tree or the source tree but the example's source.
find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${PREFIX}/${LIBDIR}/pkgconfig)
execute_process(COMMAND ${PKG_CONFIG} --cflags gmi OUTPUT_VARIABLE pc_cflags RESULT_VARIABLE rc
                OUTPUT_STRIP_TRAILING_WHITESPACE)
execute_process(COMMAND ${PKG_CONFIG} --libs gmi OUTPUT_VARIABLE pc_libs RESULT_VARIABLE rc2
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0 OR NOT rc2 EQUAL 0)
  message(FATAL_ERROR "pkg-config gmi failed")
endif()
execute_process(COMMAND ${PKG_CONFIG} --modversion gmi OUTPUT_VARIABLE pc_version
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT pc_version STREQUAL VERSION)
  message(FATAL_ERROR "pkg-config gmi says version ${pc_version}, not ${VERSION}")
endif()
separate_arguments(pc_cflag_args UNIX_COMMAND "${pc_cflags}")
separate_arguments(pc_lib_args UNIX_COMMAND "${pc_libs}")
separate_arguments(flag_args UNIX_COMMAND "${FLAGS}")
separate_arguments(link_args UNIX_COMMAND "${LINK_FLAGS}")
execute_process(COMMAND ${CC} -std=c99 -Wall -Wextra -Wpedantic -Werror ${flag_args}
                        ${pc_cflag_args} -c ${SOURCE}/synth.c -o ${WORK}/synth.o
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "compiling the example against the installed gmi failed: ${err}")
endif()
execute_process(COMMAND ${CC} ${flag_args} ${link_args} ${WORK}/synth.o -o ${WORK}/synth_pc
                        ${pc_lib_args} -Wl,-rpath,${PREFIX}/${LIBDIR}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "linking the example against the installed gmi failed: ${err}")
endif()
# It loads the installed library (not the build tree's).
execute_process(COMMAND ldd ${WORK}/synth_pc OUTPUT_VARIABLE ldd_out)
if(NOT ldd_out MATCHES "${soname} => ${PREFIX}/${LIBDIR}/${soname}")
  message(FATAL_ERROR "the example does not load the installed libgmi: ${ldd_out}")
endif()
set(GMI ${PREFIX}/bin/gmi)
set(EXAMPLE ${WORK}/synth_pc)
set(OUT ${WORK}/pkgconfig)
include(${CMAKE_CURRENT_LIST_DIR}/run_example.cmake)

# 2. CMake: find_package(gmi) in the example's own project.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/cmake-build -G ${GENERATOR}
                        -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_C_COMPILER=${CC}
                        "-DCMAKE_C_FLAGS=${FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${FLAGS} ${LINK_FLAGS}"
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the example with find_package(gmi) failed: ${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/cmake-build
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the example with find_package(gmi) failed: ${out}${err}")
endif()
set(EXAMPLE ${WORK}/cmake-build/gmi_example_synth)
set(OUT ${WORK}/cmake)
include(${CMAKE_CURRENT_LIST_DIR}/run_example.cmake)
