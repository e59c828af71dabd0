#pragma once
// Weight tracks made by hand for the tests of the talking face's writers (speech_video.h,
// animated_gltf.h, weights_csv.h), so that they test the writers alone, whatever makes tracks.

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "facecap/lipsync/viseme_track.h"

namespace facecap::test {

inline constexpr double kSpeechPeakOpen_s = 0.3;    // viseme_aa at its peak: the jaw open
inline constexpr double kSpeechPeakClosed_s = 0.7;  // viseme_PP at its peak: the lips pressed

// `seconds` of speech-like weights at `fps`, frames at t = 0, 1/fps, ... seconds: viseme_aa and
// viseme_PP each a raised cosine 0.3 s wide peaking at 1 at the times above. The targets are
// listed in an order unlike the model's, which the writers must map by name.
inline lipsync::WeightTrack speech_like_track(double fps = 30, double seconds = 1.0) {
  lipsync::WeightTrack t;
  t.fps = fps;
  t.duration_s = seconds;
  t.targets = {"viseme_PP", "viseme_aa"};
  const auto bump = [](double t_s, double peak_s) {
    const double x = (t_s - peak_s) / 0.15;
    return std::abs(x) >= 1 ? 0.0f : static_cast<float>(0.5 * (1 + std::cos(std::numbers::pi * x)));
  };
  const int frames = static_cast<int>(std::lround(seconds * fps)) + 1;
  for (int f = 0; f < frames; ++f) {
    const double time = f / fps;
    t.frames.push_back({bump(time, kSpeechPeakClosed_s), bump(time, kSpeechPeakOpen_s)});
  }
  return t;
}

}  // namespace facecap::test
