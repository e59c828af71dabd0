# lipsync's tests.
facecap_test(lipsync_test
  SOURCES track_and_audio_test.cpp
  DEPENDS facecap::lipsync
  LABELS quick)

# The viseme tables, the track readers, coarticulation and expression curves (viseme_map.h,
# track_files.h, coarticulation.h, expression_curve.h); the real alignments of ../shared/data.
facecap_test(lipsync_tracks_test
  SOURCES viseme_map_test.cpp track_files_test.cpp coarticulation_test.cpp expression_curve_test.cpp
  DEPENDS facecap::lipsync
  LABELS quick)

# Lips closing at every P/B/M of the real alignments, measured on the blended mesh of the virtual
# rig's ground-truth model (sim/truth_model.h).
facecap_test(lipsync_lip_closure_test
  SOURCES lip_closure_test.cpp
  DEPENDS facecap::lipsync facecap::blend facecap::sim
  LABELS slow)

# espeak-ng's speech and its phoneme timings; pocketsphinx's alignment, with and without the
# transcript, on espeak-ng's speech and the real clips of ../shared/data.
facecap_test(lipsync_speech_test
  SOURCES speech_synthesis_test.cpp speech_alignment_test.cpp
  DEPENDS facecap::lipsync
  LABELS quick)
facecap_test(lipsync_speech_accuracy_test
  SOURCES speech_alignment_accuracy_test.cpp
  DEPENDS facecap::lipsync nlohmann_json::nlohmann_json
  LABELS slow)
