# gmi::metrics: measures of a motion, alone or against a capture (pose error, jitter, foot
# sliding, displacement error). Motion- and align-level only: eval, chain and the tests use it.
gmi_module(NAME metrics SOURCES foot_sliding.cpp motion_metrics.cpp DEPS gmi::align)
