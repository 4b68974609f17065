gmi_module(NAME interp
  SOURCES manifest.cpp manifest_writer.cpp extract.cpp sample_set.cpp builder.cpp model_io.cpp synthesizer.cpp
  DEPS gmi::align gmi::geostat tomlplusplus::tomlplusplus)
