# The test decodes the PNGs it renders with Cairo itself.
gmi_test(NAME gmi_plot_tests SOURCES plot_test.cpp DEPS gmi::plot PkgConfig::CAIRO)
