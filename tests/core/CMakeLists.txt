gmi_test(NAME gmi_core_tests SOURCES io_test.cpp hostile_io_test.cpp charconv_test.cpp DEPS gmi::core)
