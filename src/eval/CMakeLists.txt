gmi_module(NAME eval SOURCES reach_generator.cpp DEPS gmi::motion)
