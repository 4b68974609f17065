# The test decodes the PNGs with Cairo itself (gmi::plot only loads it at run time).
gmi_test(NAME gmi_plot_tests SOURCES plot_test.cpp DEPS gmi::plot PkgConfig::CAIRO)
