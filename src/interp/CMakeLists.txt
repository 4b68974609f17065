gmi_module(NAME interp
  SOURCES manifest.cpp extract.cpp sample_set.cpp builder.cpp model_io.cpp synthesizer.cpp
          length_bound.cpp
  DEPS gmi::align gmi::geostat tomlplusplus::tomlplusplus)
