# Figures (PNG, SVG); depends on core only. The drawing (render_cairo.cpp) is a module of its own,
# libgmi_plot_cairo.so, the one part of gmi linked with Cairo and fontconfig: the library loads it
# with dlopen on the first render (at the path below, else next to the executable), so that a
# command that draws nothing does not load Cairo's libraries. fontconfig: its caches are released
# at exit (render_cairo.cpp).
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
# gmi_plot_lib: figures as data, ticks, colours, files, the loader.
gmi_module(NAME plot_lib SOURCES plot.cpp DEPS gmi::core Eigen3::Eigen ${CMAKE_DL_LIBS})
add_library(gmi_plot_cairo MODULE render_cairo.cpp)
target_link_libraries(gmi_plot_cairo PRIVATE gmi::options gmi_plot_lib PkgConfig::CAIRO
                      PkgConfig::FONTCONFIG)
# Only the entry point is exported.
set_target_properties(gmi_plot_cairo PROPERTIES CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(gmi_plot_lib PRIVATE GMI_PLOT_RENDERER="$<TARGET_FILE:gmi_plot_cairo>")
# gmi::plot: the library and, as a build dependency of whatever links it, the module
# (add_dependencies on an interface library is followed transitively by its consumers).
add_library(gmi_plot INTERFACE)
target_link_libraries(gmi_plot INTERFACE gmi_plot_lib)
add_dependencies(gmi_plot gmi_plot_cairo)
add_library(gmi::plot ALIAS gmi_plot)
