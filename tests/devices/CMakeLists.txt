facecap_test(devices_test
  SOURCES uri_registry_test.cpp
  DEPENDS facecap::devices
  LABELS quick)
