#pragma once
// The talking face as a video: every frame of a WeightTrack blended and rendered
// (talking_face.h) and encoded as H.264 in an MP4, with the speech's audio muxed in as AAC when
// there is audio (mp4_writer.h). docs/formats.md, "Speech video".

#include <filesystem>
#include <string>

#include "facecap/blend/render/rasterizer.h"
#include "facecap/blend/texture.h"
#include "facecap/lipsync/audio.h"
#include "facecap/lipsync/viseme_track.h"

namespace facecap::blend {
struct Model;
}

namespace facecap::lipsync {

struct VideoOptions {
  int width = 512, height = 512;                             // even, 16..4096
  double fps = 30;                                           // the video's rate; the track is sampled at it
  int crf = 18;                                              // x264's quality (mp4_writer.h)
  blend::TextureMethod texture = blend::TextureMethod::rgb;  // the texture rule of every frame
  blend::render::RenderOptions render;
  bool IsValid(std::string* error) const;
};

struct VideoSummary {
  int frames = 0;
  double video_s = 0;  // frames / fps
  double audio_s = 0;  // 0 without audio
  double seconds = 0;  // wall time of blending, rendering and encoding
  std::string report() const;  // one line
};

// Writes `mp4`: round(L * fps) frames (at least one), L the audio's length when there is audio,
// else the track's (duration_s, or frame_count / fps when that is 0), so that the video and the
// audio end within half a frame of each other. Frame f shows the track's weights at f / fps,
// linear between the track's frames (model_weights.h). Throws facecap::Error naming `mp4`: usage
// (invalid options), malformed / inconsistent (model_weights.h; a track that is not as long as
// the audio, within one video frame), io (FFmpeg, or the file cannot be written).
void write_speech_video(const std::filesystem::path& mp4, const blend::Model& model, const WeightTrack& track, const Audio* audio,
                        const VideoOptions& options, VideoSummary* summary = nullptr);

}  // namespace facecap::lipsync
