facecap_test(cli_test
  SOURCES cli_test.cpp
  DEPENDS facecap::core nlohmann_json::nlohmann_json
  LABELS quick)
add_dependencies(cli_test facecap)
