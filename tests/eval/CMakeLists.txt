gmi_test(NAME gmi_eval_tests SOURCES reach_generator_test.cpp
  DEPS gmi::eval tomlplusplus::tomlplusplus LABELS eval)
