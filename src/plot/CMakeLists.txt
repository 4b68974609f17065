# Figures (PNG, SVG); depends on core only. The drawing (render_cairo.cpp) is a module of its own,
# libgmi_plot_cairo.so, the one part of gmi linked with Cairo and fontconfig: gmi_plot loads it with
# dlopen on the first render (at the path below, else next to the executable), so that a command
# that draws nothing does not load Cairo's libraries. fontconfig: its caches are released at exit
# (render_cairo.cpp).
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
add_library(gmi_plot_cairo MODULE render_cairo.cpp plot.cpp)
target_link_libraries(gmi_plot_cairo PRIVATE gmi::options gmi::core Eigen3::Eigen PkgConfig::CAIRO
                      PkgConfig::FONTCONFIG ${CMAKE_DL_LIBS})
target_include_directories(gmi_plot_cairo PRIVATE ${PROJECT_SOURCE_DIR}/include)
# Only the entry point is exported.
set_target_properties(gmi_plot_cairo PROPERTIES CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON)

gmi_module(NAME plot SOURCES plot.cpp DEPS gmi::core Eigen3::Eigen ${CMAKE_DL_LIBS})
target_compile_definitions(gmi_plot PRIVATE GMI_PLOT_RENDERER="$<TARGET_FILE:gmi_plot_cairo>")
add_dependencies(gmi_plot gmi_plot_cairo)
