# lipsync's tests.
facecap_test(lipsync_test
  SOURCES track_and_audio_test.cpp
  DEPENDS facecap::lipsync
  LABELS quick)
facecap_test(lipsync_speech_test
  SOURCES speech_synthesis_test.cpp speech_alignment_test.cpp
  DEPENDS facecap::lipsync
  LABELS quick)
facecap_test(lipsync_speech_accuracy_test
  SOURCES speech_alignment_accuracy_test.cpp
  DEPENDS facecap::lipsync nlohmann_json::nlohmann_json
  LABELS slow)
