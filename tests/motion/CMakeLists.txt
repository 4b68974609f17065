gmi_test(NAME gmi_motion_tests SOURCES motion_test.cpp mocap_motion_test.cpp hostile_test.cpp DEPS gmi::motion LABELS motion)
