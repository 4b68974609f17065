gmi_module(NAME eval SOURCES foot_sliding.cpp evaluate.cpp demo.cpp DEPS gmi::motion gmi::interp gmi::gen)
