gmi_test(NAME gmi_interp_tests SOURCES manifest_test.cpp interp_test.cpp
  DEPS gmi::interp gmi::eval LABELS interp)
