#pragma once
// The visemes a track speaks, and their weights over time for one model.
//
//   PhoneTrack --to_visemes--> VisemeTrack --viseme_weights--> WeightTrack (+ expression curves)
//
// Viseme names are the model's target names (blend/expressions.h): the fifteen OVR/OpenXR visemes
// (viseme_sil, viseme_PP, ...) and the Japanese six (viseme_a ... viseme_N).

#include <map>
#include <string>
#include <vector>

#include "facecap/lipsync/phone_track.h"

namespace facecap::lipsync {

enum class VisemeSet { ovr15, japanese6 };

struct VisemeKey {
  double start_s = 0, end_s = 0;
  std::string viseme;  // a canonical viseme name
  std::string unit;    // the phone or shape it came from
  int position = 0;    // the unit's position in its source
};

struct VisemeTrack {
  VisemeSet set = VisemeSet::ovr15;
  std::vector<VisemeKey> keys;
  double duration_s = 0;
};

// Per-frame weights of a model's targets: frames[f][k] is the weight of targets[k] at f / fps.
struct WeightTrack {
  double fps = 30;
  std::vector<std::string> targets;        // the model's target names, in the model's order
  std::vector<std::vector<float>> frames;  // each targets.size() long, weights in [0, 1]
  double duration_s = 0;
  int frame_count() const { return static_cast<int>(frames.size()); }
};

}  // namespace facecap::lipsync
