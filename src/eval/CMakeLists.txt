gmi_module(NAME eval SOURCES foot_sliding.cpp motion_metrics.cpp evaluate.cpp demo.cpp figures.cpp
  reliability_tools.cpp compare.cpp
  DEPS gmi::motion gmi::interp gmi::gen gmi::plot)
