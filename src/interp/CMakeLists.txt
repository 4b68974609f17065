find_package(Threads REQUIRED)  # reliability_grid runs on the machine's cores
# toml++ (libtomlplusplus-dev ships its headers and a shared library): the Release build compiles
# its implementation into gmi (toml_impl.cpp) and qhull comes from the package's static reentrant
# library, two shared libraries fewer for every gmi process to load at start (docs/architecture.md,
# "Process start"). The sanitizer and fuzz builds link the shared toml++ instead: its code is not
# ours to instrument, and compiling it there would cost 18 s of the sanitizer tree.
add_library(gmi_toml INTERFACE)
if(GMI_SANITIZE OR GMI_FUZZ)
  target_link_libraries(gmi_toml INTERFACE tomlplusplus::tomlplusplus)
  set(gmi_toml_impl "")
else()
  target_include_directories(gmi_toml SYSTEM INTERFACE
                             $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_definitions(gmi_toml INTERFACE TOML_HEADER_ONLY=0)
  set(gmi_toml_impl toml_impl.cpp)
endif()
# gmi::runtime: what a program needs to use a built model, and nothing more: loading it, synthesis
# (pose decoding, foot locking, placement), weights and reliability, aiming with the model's own
# extractor; writing BVH comes with motion. Eigen and the standard library only (with core, math,
# bvh, motion, align and geostat below it): no toml++, qhull, Cairo, cpp-httplib or nlohmann. The
# offline side (gmi::interp below, gen, eval, plot, chain, server, the CLI) depends on it, never
# the reverse; the C ABI (src/capi, libgmi.so) is built on it alone. tests/runtime checks its link
# interface and that each of its public headers compiles on its own (docs/architecture.md).
gmi_module(NAME runtime
  SOURCES mode.cpp extractor_settings.cpp rbf.cpp extract.cpp blend_space.cpp model_io.cpp
          synthesizer.cpp length_bound.cpp reliability_grid.cpp kernel_series.cpp aim.cpp
  DEPS Threads::Threads gmi::align gmi::geostat)
# gmi::interp: the offline side of the interpolator (manifests, samples, the builder, the
# blend-space triangulation with qhull, per-frame variograms) on the runtime.
gmi_module(NAME interp
  SOURCES manifest.cpp manifest_writer.cpp sample_set.cpp pose_kernel.cpp builder.cpp
          delaunay.cpp frame_variogram.cpp ${gmi_toml_impl}
  DEPS gmi::runtime gmi::gltf gmi_toml Qhull::qhullstatic_r)
if(gmi_toml_impl)  # TOML_IMPLEMENTATION must reach that file only: outside the unity batches
  set_source_files_properties(toml_impl.cpp TARGET_DIRECTORY gmi_interp
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
