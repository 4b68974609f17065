# Figures (PNG, SVG) through Cairo; depends on core only. fontconfig: its caches are released at
# exit (plot.cpp).
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
gmi_module(NAME plot SOURCES plot.cpp DEPS gmi::core Eigen3::Eigen PkgConfig::CAIRO PkgConfig::FONTCONFIG)
