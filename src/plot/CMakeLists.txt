# Figures (PNG, SVG); depends on core only. plot.cpp: figures as data, ticks, colours, files;
# render_cairo.cpp: the drawing, the one file that includes Cairo and fontconfig (fontconfig: its
# caches are released at exit, render_cairo.cpp).
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
gmi_module(NAME plot SOURCES plot.cpp render_cairo.cpp
           DEPS gmi::core Eigen3::Eigen PkgConfig::CAIRO PkgConfig::FONTCONFIG)
