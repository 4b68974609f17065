gmi_test(NAME gmi_math_tests SOURCES rotation_test.cpp DEPS gmi::math LABELS math)
