facecap_test(capture_session_test
  SOURCES session_test.cpp
  DEPENDS facecap::capture
  LABELS quick)
