gmi_module(NAME eval SOURCES reach_generator.cpp foot_sliding.cpp motion_metrics.cpp evaluate.cpp demo.cpp DEPS gmi::motion gmi::interp)
