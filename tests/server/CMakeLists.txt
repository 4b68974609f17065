# gmi serve: the request handlers without a socket (service_test) and the HTTP layer over a real
# loopback socket (http_test). A small built model (6 and 8 reaching clips) per binary.
gmi_test(NAME gmi_server_tests SOURCES service_test.cpp http_test.cpp
  DEPS gmi::server gmi::gen LABELS server)
# fuzz/feed.hpp: framed_model, to damage one number of a model and keep its checksum valid.
if(TARGET gmi_server_tests)
  target_include_directories(gmi_server_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
endif()

# gmi serve's refusals through the real executable (none of them starts a server).
if(TARGET gmi)
  gmi_cli_test(NAME cli.serve.help LABELS server ARGS serve --help
               STDOUT_RE "Examples:^^--port^^--host^^loopback")
  gmi_cli_test(NAME cli.serve.bad_port LABELS server RC 2 STDERR_ONE_LINE
               ARGS serve ${PROJECT_SOURCE_DIR}/README.md --port 70000 STDERR_RE "--port")
  gmi_cli_test(NAME cli.serve.not_a_model LABELS server RC 1 STDERR_ONE_LINE
               ARGS serve ${PROJECT_SOURCE_DIR}/README.md STDERR_RE "README.md")
endif()
