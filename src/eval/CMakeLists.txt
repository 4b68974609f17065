gmi_module(NAME eval SOURCES evaluate.cpp demo.cpp style_demo.cpp figures.cpp reliability_tools.cpp
  compare.cpp steer_eval.cpp calibration.cpp
  DEPS gmi::motion gmi::metrics gmi::interp gmi::gen gmi::plot gmi::chain)
