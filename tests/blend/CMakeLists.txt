facecap_test(blend_test
  SOURCES expressions_test.cpp
  DEPENDS facecap::blend
  LABELS quick)
