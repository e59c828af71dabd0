facecap_test(cli_test
  SOURCES cli_test.cpp
  DEPENDS facecap::core nlohmann_json::nlohmann_json
  LABELS quick)
add_dependencies(cli_test facecap)

facecap_test(demo_test
  SOURCES demo_test.cpp
  DEPENDS facecap::core nlohmann_json::nlohmann_json
  LABELS heavy
  TIMEOUT 1200)
add_dependencies(demo_test facecap)
