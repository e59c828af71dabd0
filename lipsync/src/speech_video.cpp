#include "facecap/lipsync/speech_video.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "facecap/blend/model.h"
#include "facecap/core/error.h"
#include "facecap/lipsync/model_weights.h"
#include "facecap/lipsync/mp4_writer.h"
#include "facecap/lipsync/talking_face.h"

namespace facecap::lipsync {
namespace {

Mp4Settings mp4_settings(const VideoOptions& o) {
  Mp4Settings s;
  s.width = o.width;
  s.height = o.height;
  s.fps = o.fps;
  s.crf = o.crf;
  return s;
}

FaceFrameOptions frame_options(const VideoOptions& o) {
  FaceFrameOptions f;
  f.width = o.width;
  f.height = o.height;
  f.texture = o.texture;
  f.render = o.render;
  return f;
}

double track_length_s(const WeightTrack& track) {
  return track.duration_s > 0 ? track.duration_s : track.frame_count() / track.fps;
}

}  // namespace

bool VideoOptions::IsValid(std::string* error) const {
  std::string why;
  if (mp4_settings(*this).IsValid(&why)) frame_options(*this).IsValid(&why);
  if (error) *error = why;
  return why.empty();
}

std::string VideoSummary::report() const {
  std::ostringstream out;
  out << frames << " frames, " << video_s << " s of video";
  if (audio_s > 0) out << " with " << audio_s << " s of audio";
  out << ", made in " << seconds << " s";
  return out.str();
}

void write_speech_video(const std::filesystem::path& mp4, const blend::Model& model, const WeightTrack& track, const Audio* audio,
                        const VideoOptions& options, VideoSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  const std::string what = mp4.string();
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, what, why);
  const ModelWeights weights(track, model, what);
  const double track_s = track_length_s(track);
  if (audio && std::abs(track_s - audio->duration_s()) > 1.0 / options.fps) {
    throw Error(ErrorKind::inconsistent, what, "the weight track lasts " + std::to_string(track_s) + " s, the audio " +
                                                   std::to_string(audio->duration_s()) + " s: they must agree within a frame");
  }
  const double length_s = audio ? audio->duration_s() : track_s;
  const int frames = std::max(1, static_cast<int>(std::lround(length_s * options.fps)));

  TalkingFaceRenderer renderer(model, frame_options(options));
  Mp4Writer writer(mp4, mp4_settings(options), audio);
  std::vector<float> frame_weights;
  for (int f = 0; f < frames; ++f) {
    weights.at_time(f / options.fps, &frame_weights);
    writer.add_frame(renderer.render(frame_weights));
  }
  writer.finish();
  if (summary) {
    summary->frames = frames;
    summary->video_s = frames / options.fps;
    summary->audio_s = audio ? audio->duration_s() : 0.0;
    summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
}

}  // namespace facecap::lipsync
