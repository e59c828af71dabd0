#include "facecap/lipsync/model_weights.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "facecap/blend/model.h"
#include "facecap/core/error.h"

namespace facecap::lipsync {

void validate_weight_track(const WeightTrack& track, const std::string& what) {
  if (!std::isfinite(track.fps) || track.fps <= 0) throw Error(ErrorKind::malformed, what, "the weight track's fps must be a positive number");
  if (track.frames.empty()) throw Error(ErrorKind::malformed, what, "the weight track has no frame");
  std::set<std::string> seen;
  for (const std::string& name : track.targets) {
    if (name.empty()) throw Error(ErrorKind::malformed, what, "the weight track has a target without a name");
    if (!seen.insert(name).second) throw Error(ErrorKind::malformed, what, "the weight track names target '" + name + "' twice");
  }
  for (std::size_t f = 0; f < track.frames.size(); ++f) {
    const std::vector<float>& frame = track.frames[f];
    if (frame.size() != track.targets.size())
      throw Error(ErrorKind::malformed, what, "frame " + std::to_string(f) + " has " + std::to_string(frame.size()) + " weights for " +
                                                  std::to_string(track.targets.size()) + " targets");
    for (std::size_t k = 0; k < frame.size(); ++k) {
      if (!(frame[k] >= 0.0f && frame[k] <= 1.0f))  // also refuses NaN
        throw Error(ErrorKind::malformed, what, "frame " + std::to_string(f) + ": the weight of '" + track.targets[k] + "' is " +
                                                    std::to_string(frame[k]) + ", not in [0, 1]");
    }
  }
}

ModelWeights::ModelWeights(const WeightTrack& track, const blend::Model& model, const std::string& what) : fps_(track.fps) {
  validate_weight_track(track, what);
  std::vector<int> model_index;
  for (const std::string& name : track.targets) {
    const int index = model.find(name);
    if (index < 0) throw Error(ErrorKind::inconsistent, what, "the weight track's target '" + name + "' is not a target of the model");
    model_index.push_back(index);
  }
  frames_.assign(track.frames.size(), std::vector<float>(model.targets.size(), 0.0f));
  for (std::size_t f = 0; f < track.frames.size(); ++f)
    for (std::size_t k = 0; k < model_index.size(); ++k) frames_[f][static_cast<std::size_t>(model_index[k])] = track.frames[f][k];
}

void ModelWeights::at_time(double t, std::vector<float>* out) const {
  const double position = std::clamp(t * fps_, 0.0, static_cast<double>(frames_.size() - 1));
  const std::size_t before = static_cast<std::size_t>(std::floor(position));
  const std::size_t after = std::min(before + 1, frames_.size() - 1);
  const float share = static_cast<float>(position - static_cast<double>(before));
  const std::vector<float>& a = frames_[before];
  const std::vector<float>& b = frames_[after];
  out->resize(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) (*out)[k] = std::clamp(a[k] + share * (b[k] - a[k]), 0.0f, 1.0f);
}

}  // namespace facecap::lipsync
