gmi_module(NAME eval SOURCES foot_sliding.cpp motion_metrics.cpp evaluate.cpp demo.cpp figures.cpp
  DEPS gmi::motion gmi::interp gmi::gen gmi::plot)
