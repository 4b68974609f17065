# gmi_module(NAME <name> SOURCES <files...> DEPS <targets...>)
# Declares the static library gmi_<name> with alias gmi::<name>. Public headers live in
# include/gmi/<name>/; every module shares the include root, so a module that includes a header
# of a module it does not DEPS on compiles but fails to link.
function(gmi_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_library(gmi_${M_NAME} STATIC ${M_SOURCES})
  # Unity batches of 6 sources: each batch parses the headers (Eigen above all) and instantiates
  # the shared templates once, which a fresh build (make test, CI) pays for twice, Release and
  # sanitizer. A module's files therefore keep their file-local names distinct. When batches of 6
  # would leave one file alone in the last batch (7 sources, 13, ...), batches of 7 take it in
  # instead of a batch paying the headers again for one file.
  list(LENGTH M_SOURCES n_sources)
  math(EXPR lone "${n_sources} % 6")
  set(batch 6)
  if(n_sources GREATER 6 AND lone EQUAL 1)
    set(batch 7)
  endif()
  set_target_properties(gmi_${M_NAME} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
  add_library(gmi::${M_NAME} ALIAS gmi_${M_NAME})
  target_include_directories(gmi_${M_NAME} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(gmi_${M_NAME} PUBLIC gmi::options ${M_DEPS})
  set_target_properties(gmi_${M_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# gmi_test(NAME <name> SOURCES <files...> DEPS <targets...> [LABELS <labels...>] [ALLOC_COUNTER]
#          [CLIENT])
# One GoogleTest executable, registered as ONE CTest test that runs the whole binary in one
# process: suite-level fixtures (a generated family, a built model) are built once per binary, not
# once per test. `ctest --output-on-failure` prints the binary's output, whose end lists every
# failed test; run one test with `<binary> --gtest_filter=Suite.Name`. Tests get three paths:
# GMI_SOURCE_DIR (the repo), GMI_SHARED_DIR (../shared beside the repo: data and oracle) and
# GMI_TEST_DATA (tests/data).
# Every test binary reuses one precompiled header of GoogleTest, GoogleMock and Eigen (parsing them
# was most of a test file's compile time), and compiles as one unity source (every file of the
# binary in one translation unit: a test file's fixed cost, the precompiled header and GoogleTest's
# code, is paid once per binary, about a third of the compile time of separate files). Test files
# therefore keep their file-local helpers in distinctly named anonymous-namespace functions (or
# a file-specific namespace). Failures still report each test file's own name and line.
# ALLOC_COUNTER: the binary counts heap allocations (tests/common/alloc_counter.hpp): the counter's
# malloc replacement is compiled in (outside the unity source), and the binary is left out of a
# sanitizer build, whose runtime replaces malloc itself.
#
# GMI_UNIT_TESTS OFF (the Makefile's Release tree): the unit-test binaries are left out, except
# the ALLOC_COUNTER ones (which a sanitizer build cannot run) and the CLIENT ones (real clients,
# node's three.js and Khronos' validator, on the files gmi writes, which the sanitizer tree does
# not install); `make test` runs every other unit test in the ASan+UBSan tree, and the Release
# tree runs the CLI, page, Python and client tests on the Release build.
function(gmi_test)
  cmake_parse_arguments(T "ALLOC_COUNTER;CLIENT" "NAME" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT GMI_UNIT_TESTS AND NOT T_ALLOC_COUNTER AND NOT T_CLIENT)
    return()
  endif()
  if(T_ALLOC_COUNTER)
    if(GMI_SANITIZE)
      return()
    endif()
    set(counter ${PROJECT_SOURCE_DIR}/tests/common/alloc_counter.cpp)
    list(APPEND T_SOURCES ${counter})
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  set_target_properties(${T_NAME} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  if(T_ALLOC_COUNTER)
    set_source_files_properties(${counter} TARGET_DIRECTORY ${T_NAME}
                                PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  endif()
  target_link_libraries(${T_NAME} PRIVATE gmi::options gmi_test_common ${T_DEPS} GTest::gtest_main GTest::gmock)
  if(GMI_PCH)
    if(NOT TARGET gmi_test_pch)
      add_library(gmi_test_pch OBJECT ${PROJECT_SOURCE_DIR}/cmake/pch.cpp)
      target_link_libraries(gmi_test_pch PRIVATE gmi::options GTest::gtest GTest::gmock Eigen3::Eigen)
      target_precompile_headers(gmi_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h> <Eigen/Dense>
                                <string> <vector> <filesystem>)
    endif()
    target_precompile_headers(${T_NAME} REUSE_FROM gmi_test_pch)
  endif()
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} --gtest_color=no)
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}")
endfunction()

# gmi_cli_test(NAME <name> ARGS <arg...> [RC <code>] [STDOUT_RE <re^^re...>] [STDERR_RE <...>]
#              [OUTPUT_RE <...>] [STDERR_ONE_LINE] [STDOUT_EMPTY] [CLEAN <dir>]
#              [EXISTS <path...>] [ABSENT <path...>] [LABELS <label...>] [PROPERTIES <...>])
# The one way a test runs the gmi executable: once, through tests/cli/run_cli.cmake, checking
# its exit code (RC, default 0) and output. ARGS is a list; an element may itself hold several
# arguments separated by "^^". Each *_RE is one or more CMake regexes separated by "^^", each of
# which must match stdout, stderr, or both concatenated (OUTPUT_RE). STDERR_ONE_LINE: stderr is
# exactly one line; STDOUT_EMPTY: nothing on stdout. CLEAN: a folder removed before the run.
# EXISTS: paths that must exist after the run; ABSENT: paths removed before the run that must not
# exist after it (nothing half-written on failure). Labels: "cli" plus LABELS. PROPERTIES go to
# set_tests_properties (e.g. FIXTURES_SETUP / FIXTURES_REQUIRED to chain commands).
function(gmi_cli_test)
  cmake_parse_arguments(C "STDERR_ONE_LINE;STDOUT_EMPTY"
                        "NAME;RC;STDOUT_RE;STDERR_RE;OUTPUT_RE;CLEAN"
                        "ARGS;EXISTS;ABSENT;LABELS;PROPERTIES" ${ARGN})
  if(NOT DEFINED C_RC)
    set(C_RC 0)
  endif()
  list(JOIN C_ARGS "^^" args)
  list(JOIN C_EXISTS "^^" exists)
  list(JOIN C_ABSENT "^^" absent)
  add_test(NAME ${C_NAME}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gmi> "-DARGS=${args}" -DRC=${C_RC}
                   "-DSTDOUT_RE=${C_STDOUT_RE}" "-DSTDERR_RE=${C_STDERR_RE}"
                   "-DOUTPUT_RE=${C_OUTPUT_RE}" -DSTDERR_ONE_LINE=${C_STDERR_ONE_LINE}
                   -DSTDOUT_EMPTY=${C_STDOUT_EMPTY} "-DCLEAN=${C_CLEAN}" "-DEXISTS=${exists}"
                   "-DABSENT=${absent}" -P ${PROJECT_SOURCE_DIR}/tests/cli/run_cli.cmake)
  set_tests_properties(${C_NAME} PROPERTIES LABELS "cli;${C_LABELS}" ${C_PROPERTIES})
endfunction()

# gmi_link_closure(<target> <out-var>): every target and library that linking <target> brings in,
# following INTERFACE_LINK_LIBRARIES down ($<LINK_ONLY:...> unwrapped, aliases resolved), <target>
# itself first. Items that are not targets (e.g. -pthread, dl) are listed as they are.
function(gmi_link_closure target out)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue item)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
    if(item STREQUAL "")
      continue()
    endif()
    if(TARGET ${item})
      get_target_property(aliased ${item} ALIASED_TARGET)
      if(aliased)
        set(item ${aliased})
      endif()
    endif()
    if(item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${item})
    if(TARGET ${item})
      get_target_property(deps ${item} INTERFACE_LINK_LIBRARIES)
      if(deps)
        list(APPEND queue ${deps})
      endif()
    endif()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()
