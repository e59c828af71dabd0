facecap_test(capture_session_test
  SOURCES session_test.cpp
  DEPENDS facecap::capture
  LABELS quick)
facecap_test(capture_take_recorder_test
  SOURCES take_recorder_test.cpp
  DEPENDS facecap::capture facecap::sim
  LABELS quick)
facecap_test(capture_calibration_recorder_test
  SOURCES calibration_recorder_test.cpp
  DEPENDS facecap::capture facecap::sim
  LABELS quick)
