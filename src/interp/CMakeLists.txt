gmi_module(NAME interp
  SOURCES manifest.cpp extract.cpp sample_set.cpp builder.cpp blend_space.cpp model_io.cpp
          synthesizer.cpp
  DEPS gmi::align gmi::geostat tomlplusplus::tomlplusplus Qhull::qhull_r)
