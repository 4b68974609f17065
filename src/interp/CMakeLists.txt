find_package(Threads REQUIRED)  # reliability_grid runs on the machine's cores
gmi_module(NAME interp
  SOURCES mode.cpp extractor_settings.cpp rbf.cpp manifest.cpp manifest_writer.cpp extract.cpp
          sample_set.cpp pose_kernel.cpp builder.cpp blend_space.cpp model_io.cpp synthesizer.cpp
          length_bound.cpp reliability_grid.cpp kernel_series.cpp aim.cpp
          frame_variogram.cpp
  DEPS Threads::Threads gmi::align gmi::geostat tomlplusplus::tomlplusplus Qhull::qhull_r)
