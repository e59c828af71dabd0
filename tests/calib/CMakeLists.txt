facecap_test(calib_test
  SOURCES board_file_test.cpp board_geometry_test.cpp
  DEPENDS facecap::calib
  LABELS quick)
