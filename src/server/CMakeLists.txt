# gmi serve's library: request handlers (service: JSON in, JSON out, testable without a socket)
# and the thin HTTP layer on Debian's cpp-httplib (a compiled library: its pkg-config flags must
# be used, they change the classes' layout).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)
gmi_module(NAME server
  SOURCES service.cpp http.cpp
  DEPS gmi::interp nlohmann_json::nlohmann_json PkgConfig::HTTPLIB Threads::Threads)
