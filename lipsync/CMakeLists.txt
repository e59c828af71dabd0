# lipsync: viseme tracks from text, audio and lip-sync tools, their weights over time, and the
# talking face out as video, glTF animation and CSV. Above blend, whose models it animates.
facecap_layer(lipsync
  SOURCES
    src/animated_gltf.cpp
    src/audio.cpp
    src/model_weights.cpp
    src/mp4_writer.cpp
    src/phone_track.cpp
    src/speech_video.cpp
    src/talking_face.cpp
    src/weights_csv.cpp
  DEPENDS
    facecap::core
    facecap::blend
  PRIVATE_DEPENDS
    nlohmann_json::nlohmann_json
    TinyGLTF::TinyGLTF
    PkgConfig::FFMPEG
)
