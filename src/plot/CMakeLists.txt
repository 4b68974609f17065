# Figures (PNG, SVG) through Cairo; depends on core only. Cairo and fontconfig are loaded on the
# first render (dlopen, plot.cpp), not linked: only their headers are used here. fontconfig: its
# caches are released at exit (plot.cpp).
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
gmi_module(NAME plot SOURCES plot.cpp DEPS gmi::core Eigen3::Eigen)
target_include_directories(gmi_plot PRIVATE ${CAIRO_INCLUDE_DIRS} ${FONTCONFIG_INCLUDE_DIRS})
target_compile_options(gmi_plot PRIVATE ${CAIRO_CFLAGS_OTHER})
target_link_libraries(gmi_plot PRIVATE ${CMAKE_DL_LIBS})
