# Pose error, jitter, body joints, foot sliding and displacement error (gmi::metrics) on a real
# walk, analytic motions and the generator's family (built with interp: the test, not the module,
# uses it).
gmi_test(NAME gmi_metrics_tests SOURCES motion_metrics_test.cpp
         DEPS gmi::metrics gmi::interp gmi::gen LABELS metrics)
