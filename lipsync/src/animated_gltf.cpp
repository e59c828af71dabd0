#include "facecap/lipsync/animated_gltf.h"

#include <tiny_gltf.h>

#include "facecap/blend/gltf_document.h"
#include "facecap/blend/model.h"
#include "facecap/core/error.h"
#include "facecap/lipsync/model_weights.h"

namespace facecap::lipsync {

std::string format_animated_glb(const blend::Model& model, const WeightTrack& track) {
  const std::string what = "animation";
  const ModelWeights weights(track, model, what);
  if (model.targets.empty()) throw Error(ErrorKind::inconsistent, what, "the model has no targets whose weights could be animated");
  tinygltf::Model document;
  blend::build_basefaces_gltf(model, &document);

  std::vector<float> times, values;
  for (int f = 0; f < weights.frame_count(); ++f) {
    times.push_back(static_cast<float>(f / weights.fps()));
    values.insert(values.end(), weights.frame(f).begin(), weights.frame(f).end());
  }
  // Animation data is no vertex data: its buffer views have no target.
  const int input = blend::append_float_accessor(&document, times, 1, true, 0);
  const int output = blend::append_float_accessor(&document, values, 1, false, 0);

  tinygltf::Animation animation;
  animation.name = "speech";
  // Every mesh carries the same targets in the same order (docs/formats.md, "basefaces.glb"), so
  // the samplers share their accessors.
  for (std::size_t n = 0; n < document.nodes.size(); ++n) {
    if (document.nodes[n].mesh < 0) continue;
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = output;
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
    channel.target_node = static_cast<int>(n);
    channel.target_path = "weights";
    animation.channels.push_back(channel);
  }
  document.animations.push_back(animation);
  return blend::serialise_glb(document, what);
}

}  // namespace facecap::lipsync
