# Figures (PNG, SVG) through Cairo; depends on core only.
gmi_module(NAME plot SOURCES plot.cpp DEPS gmi::core Eigen3::Eigen PkgConfig::CAIRO)
