# lipsync's tests.
facecap_test(lipsync_test
  SOURCES track_and_audio_test.cpp
  DEPENDS facecap::lipsync
  LABELS quick)

# The talking face out (speech_video.h, animated_gltf.h, weights_csv.h) on hand-made weight tracks
# and the ground-truth model (tests/blend's cache); ffprobe and ffmpeg read the video back.
facecap_test(lipsync_out_test
  SOURCES animated_gltf_test.cpp model_weights_test.cpp speech_video_test.cpp weights_csv_test.cpp
  DEPENDS facecap::lipsync facecap_test_support_blend nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF opencv_imgcodecs opencv_imgproc
  LABELS quick)
