gmi_test(NAME gmi_geostat_tests
  SOURCES oracle_test.cpp properties_test.cpp degenerate_test.cpp csv_test.cpp
  DEPS gmi::geostat nlohmann_json::nlohmann_json
  LABELS geostat)
