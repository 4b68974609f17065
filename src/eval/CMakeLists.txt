gmi_module(NAME eval SOURCES evaluate.cpp demo.cpp style_demo.cpp figures.cpp reliability_tools.cpp compare.cpp
  DEPS gmi::motion gmi::metrics gmi::interp gmi::gen gmi::plot)
