# The C ABI's example (examples/synth.c). Built two ways: inside gmi's own tree (against the
# build's libgmi.so; the tests run it), and on its own against an installed gmi:
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-example
cmake_minimum_required(VERSION 3.25)
if(NOT PROJECT_NAME STREQUAL "gmi")
  project(gmi_examples LANGUAGES C)
  find_package(gmi 0.1 REQUIRED)
endif()
add_executable(gmi_example_synth synth.c)
set_target_properties(gmi_example_synth PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                   C_EXTENSIONS OFF)
target_compile_options(gmi_example_synth PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(gmi_example_synth PRIVATE gmi::gmi_c)
