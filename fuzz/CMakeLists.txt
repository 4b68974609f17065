# libFuzzer harnesses, one per reader of untrusted bytes (configured only with -DGMI_FUZZ=ON and
# clang; 'make fuzz' builds them in build/fuzz and runs each). The libraries are instrumented with
# -fsanitize=fuzzer-no-link plus ASan/UBSan by the GMI_FUZZ block of the top CMakeLists.txt.
function(gmi_fuzzer reader)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE gmi::options ${ARGN})
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
endfunction()
gmi_fuzzer(bvh gmi::motion)
gmi_fuzzer(csv gmi::geostat)
gmi_fuzzer(manifest gmi::interp)
gmi_fuzzer(model gmi::interp)
gmi_fuzzer(gltf gmi::interp gmi::gltf)
