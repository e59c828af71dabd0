# lipsync's tests.
facecap_test(lipsync_test
  SOURCES track_and_audio_test.cpp
  DEPENDS facecap::lipsync
  LABELS quick)

# The viseme tables, the nearest-viseme fallback and the track readers (viseme_map.h,
# viseme_fallback.h, track_files.h); the real alignments of ../shared/data.
facecap_test(lipsync_tracks_test
  SOURCES viseme_map_test.cpp track_files_test.cpp
  DEPENDS facecap::lipsync
  LABELS quick)
