gmi_module(NAME interp
  SOURCES manifest.cpp extract.cpp sample_set.cpp pose_kernel.cpp builder.cpp model_io.cpp synthesizer.cpp
  DEPS gmi::align gmi::geostat tomlplusplus::tomlplusplus)
