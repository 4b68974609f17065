gmi_test(NAME gmi_math_tests SOURCES rotation_test.cpp DEPS gmi::math LABELS math)
# slerp_batch again on the baseline instruction set: GMI_NO_AVX2 keeps the scalar arcs
# (src/math/rotation.cpp).
if(TARGET gmi_math_tests)
  add_test(NAME gmi_math_tests_no_avx2 COMMAND gmi_math_tests --gtest_color=no --gtest_filter=Slerp*)
  set_tests_properties(gmi_math_tests_no_avx2 PROPERTIES LABELS math ENVIRONMENT GMI_NO_AVX2=1)
endif()
