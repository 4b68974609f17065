# gmi_module(NAME <name> SOURCES <files...> DEPS <targets...>)
# Declares the static library gmi_<name> with alias gmi::<name>. Public headers live in
# include/gmi/<name>/; every module shares the include root, so a module that includes a header
# of a module it does not DEPS on compiles but fails to link.
function(gmi_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_library(gmi_${M_NAME} STATIC ${M_SOURCES})
  add_library(gmi::${M_NAME} ALIAS gmi_${M_NAME})
  target_include_directories(gmi_${M_NAME} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(gmi_${M_NAME} PUBLIC gmi::options ${M_DEPS})
  set_target_properties(gmi_${M_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# gmi_test(NAME <name> SOURCES <files...> DEPS <targets...> [LABELS <labels...>])
# One GoogleTest executable; its tests are discovered into CTest. Tests get two paths:
# GMI_SOURCE_DIR (the repo) and GMI_SHARED_DIR (../shared beside the repo: data and oracle).
function(gmi_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE gmi::options gmi_test_common ${T_DEPS} GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()
