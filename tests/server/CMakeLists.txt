# gmi serve: the request handlers without a socket (service_test) and the HTTP layer over a real
# loopback socket (http_test). A small built model (6 and 8 reaching clips) per binary.
gmi_test(NAME gmi_server_tests SOURCES service_test.cpp http_test.cpp
  DEPS gmi::server gmi::gen LABELS server)
