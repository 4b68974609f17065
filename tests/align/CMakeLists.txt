gmi_test(NAME gmi_align_tests
  SOURCES root_test.cpp pose_distance_test.cpp dtw_test.cpp contacts_test.cpp align_test.cpp
  DEPS gmi::align)
