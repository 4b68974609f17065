# The test decodes the PNGs it renders with Cairo itself (the library loads its renderer module).
gmi_test(NAME gmi_plot_tests SOURCES plot_test.cpp DEPS gmi::plot PkgConfig::CAIRO)
