#pragma once
// The talking face as a glTF animation: the model's basefaces.glb (blend/gltf.h) plus one
// animation whose channels drive the morph-target weights of every mesh (the face and each of its
// parts) over the WeightTrack's frames, so that Blender imports it as a shape-key action and
// three.js plays it with an AnimationMixer. docs/formats.md, "Speech animation (.glb)".

#include <string>

#include "facecap/lipsync/viseme_track.h"

namespace facecap::blend {
struct Model;
}

namespace facecap::lipsync {

// The glb's bytes: one animation named "speech", one sampler per mesh (input: the frames' times
// f / fps, output: each frame's weights of every model target in the model's order, LINEAR) and
// one channel per mesh node with path "weights". Throws facecap::Error: what ModelWeights throws
// (naming "animation"), inconsistent for a model without targets to animate.
std::string format_animated_glb(const blend::Model& model, const WeightTrack& track);

}  // namespace facecap::lipsync
