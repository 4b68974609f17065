cmake_minimum_required(VERSION 3.25)
# C: the C ABI's example and its header checks (examples/, tests/capi). A tree configured with
# clang++ and no C compiler (as the Makefile's sanitizer tree was) gets clang, so that the C
# example and libgmi.so share one sanitizer runtime.
if(NOT CMAKE_C_COMPILER AND NOT DEFINED ENV{CC} AND CMAKE_CXX_COMPILER MATCHES "clang\\+\\+")
  string(REGEX REPLACE "clang\\+\\+" "clang" CMAKE_C_COMPILER "${CMAKE_CXX_COMPILER}")
endif()
project(gmi VERSION 0.1.0 DESCRIPTION "Geostatistical motion interpolation" LANGUAGES C CXX)
include(GNUInstallDirs)

option(GMI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GMI_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GMI_UNIT_TESTS "Build the unit-test binaries (off: only the CLI, page, Python, client and allocation tests; cmake/GmiModule.cmake)" ON)
option(GMI_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GMI_BUILD_EXPERIMENTS "Configure the experiment programs (target experiments; experiments/README.md)" ON)
option(GMI_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only; see 'make fuzz')" OFF)
option(GMI_PCH "A precompiled header (GoogleTest, Eigen) for the test binaries (faster builds)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The WebAssembly build (emcmake; `make wasm`, web/wasm/CMakeLists.txt): the runtime and the
# page's binding only, with Eigen's headers from the host (header-only, no compiled code).
if(EMSCRIPTEN)
  find_path(GMI_EIGEN_INCLUDE Eigen/Core PATHS /usr/include/eigen3 NO_CMAKE_FIND_ROOT_PATH REQUIRED)
  add_library(Eigen3::Eigen INTERFACE IMPORTED)
  target_include_directories(Eigen3::Eigen SYSTEM INTERFACE ${GMI_EIGEN_INCLUDE})
else()
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3.10 REQUIRED)
  find_package(tomlplusplus REQUIRED)
  find_package(Qhull CONFIG REQUIRED)  # libqhull-dev: reentrant libqhull_r (blend-space Delaunay)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
endif()

# Compile options every gmi target shares (a target, not global flags).
add_library(gmi_options INTERFACE)
add_library(gmi::options ALIAS gmi_options)
target_compile_features(gmi_options INTERFACE cxx_std_20)
target_compile_options(gmi_options INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 reports a false -Wrestrict inside libstdc++ for `"literal" + std::string&&` at -O2
# (GCC bug 105329, fixed in GCC 13); it is not in gmi's code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(gmi_options INTERFACE -Wno-restrict)
endif()
# The sanitizer build (make asan) is a Debug build (assertions on) optimized at -O1: an
# unoptimized Eigen runs the tests about 10 times slower, and -O1 keeps ASan's reports exact. Debug
# information at -g1 (functions, files and lines: all a sanitizer's stack trace shows) compiles
# about a quarter faster than full -g (builder.cpp: 26.5 s against 36.6 s, GCC). `make test` builds
# this tree with clang (the Makefile says why); the figures below were measured with GCC.
#
# The executables' command files (target property GMI_ROLE app) are compiled at -O0 in the
# sanitizer build, still instrumented: they parse options, call the library and print, so their
# optimisation is most of their compile time (apps/gmi: 36 s against 55 s a batch) and none of the
# tests' run time. Test code stays at -O1: a template instantiated both in a test and in a library
# (Eigen's above all) is linked once, from the test's object when it comes first, so unoptimised
# test code slows the library's own calls (gmi_interp_tests 71 s instead of 12).
set(gmi_app_code "$<STREQUAL:$<TARGET_PROPERTY:GMI_ROLE>,app>")
if(GMI_SANITIZE)
  target_compile_options(gmi_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                               -fno-sanitize-recover=undefined
                                               $<$<AND:$<CONFIG:Debug>,$<NOT:${gmi_app_code}>>:-O1>
                                               $<$<CONFIG:Debug>:-g1>)
  target_link_options(gmi_options INTERFACE -fsanitize=address,undefined)
endif()

if(GMI_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GMI_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  target_compile_options(gmi_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                               -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(gmi_options INTERFACE -fsanitize=address,undefined)
endif()

include(cmake/GmiModule.cmake)

if(EMSCRIPTEN)
  add_subdirectory(web/wasm)
  return()
endif()

add_subdirectory(src)
add_subdirectory(apps/gmi)
if(GMI_FUZZ)
  add_subdirectory(fuzz)
endif()

# The Python package gmi (python/, docs/python.md): on by default when pybind11 and the Python
# headers are found; off by default in the sanitizer and fuzz trees (an instrumented extension
# needs the sanitizer runtime preloaded into the interpreter). Debian's interpreter
# (/usr/bin/python3, which has Debian's numpy, pytest and dask) is preferred over another python3
# first on PATH; -DPython3_EXECUTABLE=... chooses another.
if(GMI_SANITIZE OR GMI_FUZZ)
  set(gmi_python_default OFF)
else()
  set(gmi_python_default ON)
endif()
option(GMI_PYTHON "Build the Python package gmi (pybind11) when pybind11 is found" ${gmi_python_default})
if(GMI_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of gmi's package")
  endif()
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    message(STATUS "gmi's Python package: Python ${Python3_VERSION} (${Python3_EXECUTABLE}), "
                   "pybind11 ${pybind11_VERSION}")
    add_subdirectory(python)
  else()
    message(STATUS "gmi's Python package is not built: needs Python's headers and pybind11 "
                   "(Debian: python3-dev python3-pybind11)")
  endif()
endif()

# The C ABI's example, against this tree's libgmi.so (tests/runtime runs it; it also builds on its
# own against an installed gmi).
add_subdirectory(examples)
if(GMI_SANITIZE)
  target_compile_options(gmi_example_synth PRIVATE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(gmi_example_synth PRIVATE -fsanitize=address,undefined)
  # Linked by the C++ driver: the sanitizers' C++ runtime, which libgmi.so's instrumented C++ needs.
  set_target_properties(gmi_example_synth PROPERTIES LINKER_LANGUAGE CXX)
endif()

if(GMI_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(GMI_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# make install (cmake --install): the CLI, libgmi.so, gmi.h, the CMake package and pkg-config file.
include(cmake/GmiInstall.cmake)

# The experiment programs: outside every default target (experiments/CMakeLists.txt).
if(GMI_BUILD_EXPERIMENTS)
  add_subdirectory(experiments)
endif()

# The page of gmi serve and its browser tests (web/CMakeLists.txt; needs node and npm).
add_subdirectory(web)
