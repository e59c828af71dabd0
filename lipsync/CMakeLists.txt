# lipsync: viseme tracks from text, audio and lip-sync tools, their weights over time, and the
# talking face out as video, glTF animation and CSV. Above blend, whose models it animates.
facecap_layer(lipsync
  SOURCES
    src/audio.cpp
    src/coarticulation.cpp
    src/expression_curve.cpp
    src/phone_track.cpp
    src/track_files.cpp
    src/viseme_fallback.cpp
    src/viseme_map.cpp
  DEPENDS
    facecap::core
    facecap::blend
  PRIVATE_DEPENDS
    nlohmann_json::nlohmann_json
)
