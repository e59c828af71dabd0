#pragma once
// A WeightTrack (viseme_track.h) read in a model's terms: its targets matched to the model's by
// name, each frame as one weight per model target in the model's order (what blend's
// GeometryBlender, blend_texture and a glb's morph targets take). Every writer of the talking face
// (speech_video.h, animated_gltf.h, weights_csv.h) checks its track here first.

#include <string>
#include <vector>

#include "facecap/lipsync/viseme_track.h"

namespace facecap::blend {
struct Model;
}

namespace facecap::lipsync {

// Throws facecap::Error naming `what` (the file being written): malformed when fps is not a
// positive number, there is no frame, a frame's length differs from targets.size(), a target name
// is empty or repeated, or a weight is not in [0, 1].
void validate_weight_track(const WeightTrack& track, const std::string& what);

class ModelWeights {
 public:
  // Validates `track` (validate_weight_track) and matches its targets to `model`'s. Throws
  // facecap::Error (inconsistent, naming `what` and the target) for a track target the model lacks.
  // Model targets the track does not name get weight 0. Keeps no reference to either argument.
  ModelWeights(const WeightTrack& track, const blend::Model& model, const std::string& what);

  int frame_count() const { return static_cast<int>(frames_.size()); }
  double fps() const { return fps_; }
  // Frame f's weights in the model's target order (0 <= f < frame_count()).
  const std::vector<float>& frame(int f) const { return frames_[static_cast<std::size_t>(f)]; }
  // The weights at time t (seconds), linear between frames and held beyond the first and last
  // frame: what a player interpolating the glb's LINEAR animation shows at t.
  void at_time(double t, std::vector<float>* out) const;

 private:
  double fps_ = 0;
  std::vector<std::vector<float>> frames_;
};

}  // namespace facecap::lipsync
