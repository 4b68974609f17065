gmi_test(NAME gmi_bvh_tests SOURCES parse_test.cpp write_test.cpp mocap_test.cpp hostile_test.cpp DEPS gmi::bvh LABELS bvh)
