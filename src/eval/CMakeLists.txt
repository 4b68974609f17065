gmi_module(NAME eval SOURCES reach_generator.cpp foot_sliding.cpp evaluate.cpp demo.cpp DEPS gmi::motion gmi::interp)
