find_package(Threads REQUIRED)  # reliability_grid runs on the machine's cores
# gmi::runtime: what a program needs to use a built model, and nothing more: loading it, synthesis
# (the synthesis job, pose decoding, foot locking, placement), weights, reliability and the
# expected error, aiming with the model's own extractor, the live steering controller; writing BVH
# comes with motion. Eigen and the standard library only (with core, math, bvh, motion, align and
# geostat below it): no toml++, qhull, Cairo, cpp-httplib or nlohmann. The offline side (interp,
# gen, eval, plot, chain, server, the CLI) depends on it, never the reverse; the C ABI (src/capi,
# libgmi.so) and the page's WebAssembly module (web/wasm) are built on it alone. Its headers are
# include/gmi/runtime; tests/runtime checks its link interface and that each of its public headers
# compiles on its own (docs/architecture.md). Its C++ names are in namespace gmi::interp, which it
# shares with the offline side.
gmi_module(NAME runtime
  SOURCES mode.cpp extractor_settings.cpp rbf.cpp extract.cpp blend_space.cpp model.cpp
          synthesizer.cpp length_bound.cpp reliability_grid.cpp kernel_series.cpp aim.cpp steer.cpp
          expected_error.cpp
  DEPS Threads::Threads gmi::align gmi::geostat)
