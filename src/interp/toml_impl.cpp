// toml++'s implementation, compiled into gmi (its package, libtomlplusplus-dev, ships the headers
// and a shared library; gmi uses the headers only): every gmi process would otherwise load
// libtomlplusplus.so, and with it the shared libstdc++, at start (docs/architecture.md, "Process
// start").
// The sanitizer and fuzz builds do not compile this file (src/interp/CMakeLists.txt).
// Outside the module's unity batches: TOML_IMPLEMENTATION must reach this file only.
#define TOML_IMPLEMENTATION 1
#include <toml++/toml.h>
