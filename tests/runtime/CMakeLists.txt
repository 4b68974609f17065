# The runtime's floor (gmi::runtime, src/runtime/CMakeLists.txt) and the C ABI on it (libgmi.so).

# The runtime's public headers: every header of the modules below it and its own
# (include/gmi/runtime; docs/architecture.md). Each compiles on its own (one generated translation
# unit per header, included twice; no precompiled header), and includes only headers of this set
# (runtime.header_layering). The C header compiles as C99 and as C++.
set(runtime_headers "")
foreach(module core math bvh motion align geostat runtime)
  file(GLOB hs RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/gmi/${module}/*.hpp)
  list(APPEND runtime_headers ${hs})
endforeach()
set(header_tus "")
foreach(h IN LISTS runtime_headers)
  string(REPLACE "/" "_" stem "${h}")
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/headers/${stem}.cpp)
  file(CONFIGURE OUTPUT ${tu} CONTENT "#include \"${h}\"\n#include \"${h}\"\n")
  list(APPEND header_tus ${tu})
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/headers/gmi_h.c CONTENT "#include \"gmi/gmi.h\"\n#include \"gmi/gmi.h\"\n")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/headers/gmi_h.cpp CONTENT "#include \"gmi/gmi.h\"\n#include \"gmi/gmi.h\"\n")
# Compiled in one tree only (the one with the unit tests: cmake/GmiModule.cmake, GMI_UNIT_TESTS).
if(GMI_UNIT_TESTS)
  add_library(gmi_runtime_headers OBJECT ${header_tus} ${CMAKE_CURRENT_BINARY_DIR}/headers/gmi_h.c
              ${CMAKE_CURRENT_BINARY_DIR}/headers/gmi_h.cpp)
  target_link_libraries(gmi_runtime_headers PRIVATE gmi::runtime)
  set_target_properties(gmi_runtime_headers PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                        C_EXTENSIONS OFF UNITY_BUILD OFF)
  target_compile_options(gmi_runtime_headers PRIVATE $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Werror -pedantic-errors>)
endif()

list(JOIN runtime_headers "^^" runtime_headers_arg)
add_test(NAME runtime.header_layering
         COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include
                 "-DHEADERS=${runtime_headers_arg}" -P ${CMAKE_CURRENT_SOURCE_DIR}/header_layering.cmake)
set_tests_properties(runtime.header_layering PROPERTIES LABELS runtime)

# libgmi.so exports the C ABI's gmi_* functions and nothing else, and holds nothing of the
# offline side's libraries (toml++, qhull, Cairo, cpp-httplib, nlohmann, CLI11).
add_test(NAME runtime.capi_symbols
         COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:gmi_c> -DHEADER=${PROJECT_SOURCE_DIR}/include/gmi/gmi.h
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/capi_symbols.cmake)
set_tests_properties(runtime.capi_symbols PROPERTIES LABELS runtime)

if(TARGET gmi)
  set(_d ${CMAKE_CURRENT_BINARY_DIR}/work)
  gmi_cli_test(NAME cli.runtime.generate ARGS generate reach --samples 8 --seed 2 -q -o ${_d}/fam
               CLEAN ${_d} EXISTS ${_d}/fam/reach.toml
               PROPERTIES FIXTURES_SETUP runtime_family)
  gmi_cli_test(NAME cli.runtime.build ARGS build ${_d}/fam/reach.toml -o ${_d}/m.gmi -q
               EXISTS ${_d}/m.gmi
               PROPERTIES FIXTURES_REQUIRED runtime_family FIXTURES_SETUP runtime_model)
  gmi_cli_test(NAME cli.runtime.synth ARGS synth ${_d}/m.gmi --at 130,70 --start 50,-20 --heading 30
               -o ${_d}/cli/s.bvh EXISTS ${_d}/cli/s.bvh
               PROPERTIES FIXTURES_REQUIRED runtime_model FIXTURES_SETUP runtime_cli_synth)

  # A walk model of 9 Bandai walks (../shared) for the steering controller's C test and gmi
  # steer's CLI tests (tests/steer).
  set(_bandai ${PROJECT_SOURCE_DIR}/../shared/data/mocap/bandai-namco-research-motiondataset)
  set(_walk_clips "")
  foreach(c walk_normal_001 walk_normal_007 walk_normal_022 walk-turn-left_normal_001
            walk-turn-left_normal_006 walk-turn-left_normal_018 walk-turn-right_normal_001
            walk-turn-right_normal_021 walk-turn-right_normal_010)
    string(APPEND _walk_clips "\n[[clip]]\nname = \"${c}\"\nfile = \"${_bandai}/dataset-2_${c}.bvh\"\n")
  endforeach()
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/walk9.toml CONTENT
       "name = \"walk9\"\nmode = \"per-pose\"\n\n[alignment]\ngait = true\n\n[control]\naxes = [\"forward\", \"left\"]\nunits = [\"cm\", \"cm\"]\nextractor = \"root-displacement\"\n${_walk_clips}")
  gmi_cli_test(NAME cli.runtime.build_walk ARGS build ${CMAKE_CURRENT_BINARY_DIR}/walk9.toml -o ${_d}/walk9.gmi -q
               EXISTS ${_d}/walk9.gmi
               PROPERTIES FIXTURES_REQUIRED runtime_family FIXTURES_SETUP runtime_walk_model)
  # The steering controller through the C ABI, from C.
  add_executable(gmi_steer_c_test steer_c_test.c)
  target_link_libraries(gmi_steer_c_test PRIVATE gmi_c m)
  set_target_properties(gmi_steer_c_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
  target_compile_options(gmi_steer_c_test PRIVATE -Wall -Wextra -Wpedantic)
  if(GMI_SANITIZE)  # as the example (CMakeLists.txt): instrumented, linked by the C++ driver
    target_compile_options(gmi_steer_c_test PRIVATE -fsanitize=address,undefined
                           -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(gmi_steer_c_test PRIVATE -fsanitize=address,undefined)
    set_target_properties(gmi_steer_c_test PROPERTIES LINKER_LANGUAGE CXX)
  endif()
  add_test(NAME runtime.steer_c COMMAND gmi_steer_c_test ${_d}/walk9.gmi ${_d}/m.gmi)
  set_tests_properties(runtime.steer_c PROPERTIES LABELS runtime
                       FIXTURES_REQUIRED "runtime_model;runtime_walk_model")

  # The example, built in this tree: its motion is gmi synth's, byte for byte, and so is its rho.
  add_test(NAME runtime.example
           COMMAND ${CMAKE_COMMAND} -DGMI=$<TARGET_FILE:gmi> -DEXAMPLE=$<TARGET_FILE:gmi_example_synth>
                   -DMODEL=${_d}/m.gmi -DOUT=${_d}/example -P ${CMAKE_CURRENT_SOURCE_DIR}/run_example.cmake)
  set_tests_properties(runtime.example PROPERTIES LABELS runtime FIXTURES_REQUIRED runtime_model)

  # make install into a prefix inside this tree, then the example compiled against the installed
  # tree alone (cc + pkg-config, and CMake's find_package), run with the installed gmi beside it.
  # In the sanitizer tree the example is instrumented too; a C program linked by clang gets the
  # sanitizers' C runtime only, and libgmi.so's instrumented C++ needs their C++ part as well.
  set(sanitize_flags "")
  set(sanitize_link "")
  if(GMI_SANITIZE)
    set(sanitize_flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
    if(CMAKE_C_COMPILER_ID STREQUAL "Clang")
      set(sanitize_link
          "-fsanitize-link-c++-runtime -Wl,--push-state,--no-as-needed -lstdc++ -Wl,--pop-state")
    endif()
  endif()
  add_test(NAME runtime.install
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${_d}/prefix
                   -DCC=${CMAKE_C_COMPILER} "-DFLAGS=${sanitize_flags}"
                   "-DLINK_FLAGS=${sanitize_link}"
                   -DSOURCE=${PROJECT_SOURCE_DIR}/examples -DMODEL=${_d}/m.gmi -DWORK=${_d}/installed
                   -DVERSION=${PROJECT_VERSION} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                   -DGENERATOR=${CMAKE_GENERATOR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(runtime.install PROPERTIES LABELS runtime
                       FIXTURES_REQUIRED runtime_model FIXTURES_SETUP runtime_installed)

  # The runtime alone: this binary links gmi::runtime and libgmi.so, not gmi::interp (no
  # builder, no manifest, no toml++ or qhull); it reads the model and motions the steps above wrote.
  gmi_test(NAME gmi_runtime_tests SOURCES runtime_test.cpp capi_test.cpp
           DEPS gmi::runtime gmi_c LABELS runtime)
  if(TARGET gmi_runtime_tests)
    add_dependencies(gmi_runtime_tests gmi_runtime_headers)
    target_compile_definitions(gmi_runtime_tests PRIVATE GMI_RUNTIME_WORK="${_d}"
                               GMI_TEST_VERSION="${PROJECT_VERSION}")
    set_tests_properties(gmi_runtime_tests PROPERTIES
                         FIXTURES_REQUIRED "runtime_model;runtime_cli_synth;runtime_installed")
  endif()
endif()
