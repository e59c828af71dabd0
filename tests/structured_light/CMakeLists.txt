facecap_test(structured_light_sequence_test
  SOURCES sequence_test.cpp
  DEPENDS facecap::structured_light opencv_structured_light opencv_imgcodecs
  LABELS quick)
facecap_test(structured_light_decode_test
  SOURCES decode_test.cpp
  DEPENDS facecap::structured_light opencv_structured_light opencv_imgproc
  LABELS quick)
