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
# qhull for the blend-space triangulation: the package's static reentrant library, except in a
# shared module (the Python extension, python/CMakeLists.txt, sets the target property
# GMI_SHARED_QHULL), which needs position-independent code that Debian's static library is not:
# there the shared libqhull_r.
add_library(gmi_qhull INTERFACE)
target_link_libraries(gmi_qhull INTERFACE
  "$<IF:$<BOOL:$<TARGET_PROPERTY:GMI_SHARED_QHULL>>,Qhull::qhull_r,Qhull::qhullstatic_r>")
# gmi::interp: the offline side of the interpolator (manifests, samples, the builder, the
# blend-space triangulation with qhull, per-frame variograms) on the runtime (src/runtime).
gmi_module(NAME interp
  SOURCES manifest.cpp manifest_writer.cpp sample_set.cpp pose_kernel.cpp builder.cpp character.cpp
          delaunay.cpp frame_variogram.cpp ${gmi_toml_impl}
  DEPS gmi::runtime gmi::metrics gmi::gltf gmi_toml gmi_qhull)
if(gmi_toml_impl)  # TOML_IMPLEMENTATION must reach that file only: outside the unity batches
  set_source_files_properties(toml_impl.cpp TARGET_DIRECTORY gmi_interp
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
