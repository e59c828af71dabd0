#pragma once
// The five real speech clips with pocketsphinx's alignments (../shared/data/phoneme/
// pocketsphinx-librivox-align, read in place) and a measure the lip-sync tests share.

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>

#include "facecap/lipsync/viseme_track.h"
#include "test_support.h"

namespace facecap::test {

inline const std::string kAlignmentFolder = "phoneme/pocketsphinx-librivox-align";
inline const std::array<std::string, 5> kAlignmentClips = {"0870", "0880", "0890", "0920", "0930"};

// A clip's file: `extension` ".phone.json" (phones), ".json" (words), ".wav", ".txt".
inline std::filesystem::path alignment_clip(const std::string& id, const std::string& extension) {
  return shared_data() / kAlignmentFolder / ("sense_and_sensibility_01_austen_64kb-" + id + extension);
}

// The frames of `w` whose time f / fps lies in [from_s, to_s].
struct FrameRange {
  int first = 0, last = -1;  // inclusive; empty when last < first
};
inline FrameRange frames_between(const lipsync::WeightTrack& w, double from_s, double to_s) {
  const int first = std::max(0, int(std::ceil(from_s * w.fps - 1e-9)));
  const int last = std::min(w.frame_count() - 1, int(std::floor(to_s * w.fps + 1e-9)));
  return {first, last};
}

// The largest weight of `target` over the frames in [from_s, to_s] (0 when there are none).
inline float peak_weight(const lipsync::WeightTrack& w, const std::string& target, double from_s, double to_s) {
  const auto k = std::size_t(std::find(w.targets.begin(), w.targets.end(), target) - w.targets.begin());
  const FrameRange r = frames_between(w, from_s, to_s);
  float peak = 0;
  for (int f = r.first; f <= r.last && k < w.targets.size(); ++f) peak = std::max(peak, w.frames[std::size_t(f)][k]);
  return peak;
}

}  // namespace facecap::test
