#pragma once
// The model the blend tests and benchmarks blend: the virtual rig's ground-truth model
// (sim/truth_model.h), built by sim::make_truth_model once per process for each texture size and
// kept. Building it loads and prepares the subject and draws every face, which costs seconds at
// 1024 px, and a test binary asks for the same model in many tests; so each test asks for the
// smallest size its assertions allow and gets the copy built first.

#include "facecap/blend/model.h"

namespace facecap::test {

// The texture size of the tests that do not look at texture detail (geometry, model files, the
// blend command): one size, so that a binary running them all builds one model. 128, not the
// smallest size the model builds (64), because a model-file test shrinks a texture to 64x64 to
// make two sizes disagree.
inline constexpr int kSmallTextureSize = 128;

// The truth model at `texture_size` (square textures), the subject at its default distance (0.7 m),
// with the fifteen visemes after the eleven base faces unless `with_visemes` is false. Throws what
// sim::make_truth_model throws. The reference stays valid until the process ends.
const blend::Model& cached_truth_model(int texture_size, bool with_visemes = true);

}  // namespace facecap::test
