# Real-data regression on the Bandai walks: Release only (label slow; the sanitizer run skips it).
gmi_test(NAME gmi_walk_tests SOURCES walk_test.cpp DEPS gmi::eval LABELS eval slow)
# Ground truth of the demo family against a per-pose synthesis at unseen targets.
gmi_test(NAME gmi_ground_truth_tests SOURCES ground_truth_test.cpp DEPS gmi::interp gmi::gen LABELS eval)
# Pose error, jitter and body joints (eval/motion_metrics.hpp) on a real walk and the generator.
gmi_test(NAME gmi_metrics_tests SOURCES motion_metrics_test.cpp DEPS gmi::eval gmi::gen LABELS eval)
