# lipsync's tests.
facecap_test(lipsync_test
  SOURCES track_and_audio_test.cpp
  DEPENDS facecap::lipsync
  LABELS quick)

# The viseme tables and the nearest-viseme fallback (viseme_map.h, viseme_fallback.h).
facecap_test(lipsync_tracks_test
  SOURCES viseme_map_test.cpp
  DEPENDS facecap::lipsync
  LABELS quick)
