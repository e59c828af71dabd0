#pragma once
// One frame of the talking face: a model's geometry and texture blended with one frame's weights
// (blend's GeometryBlender and blend_texture), its parts (eyeballs, mouth interior) blended alike,
// and all of it rendered together, depth-tested, by blend's preview renderer from the front, framing
// the face the targets move (brows to chin, not the scalp and shoulders of a scan). The frames of
// speech_video.h and the benchmark's are these.

#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "facecap/blend/geometry.h"
#include "facecap/blend/mesh.h"
#include "facecap/blend/render/rasterizer.h"
#include "facecap/blend/texture.h"
#include "facecap/blend/turntable.h"

namespace facecap::blend {
struct Model;
}

namespace facecap::lipsync {

struct FaceFrameOptions {
  int width = 512, height = 512;                         // pixels, 16..4096
  blend::TextureMethod texture = blend::TextureMethod::rgb;  // any of blend's four rules
  blend::render::RenderOptions render;
  bool IsValid(std::string* error) const;
};

// Renders frames of one model. Keeps a reference to `model` (its textures and parts), which must
// outlive it. Not for several threads at once: it reuses its meshes and texture between frames.
class TalkingFaceRenderer {
 public:
  // Throws facecap::Error (usage) for invalid options.
  TalkingFaceRenderer(const blend::Model& model, const FaceFrameOptions& options);

  const blend::Viewpoint& viewpoint() const { return viewpoint_; }

  // The face with `weights` (one per model target, in the model's order, each in [0, 1]) as a
  // CV_8UC3 BGR image of the options' size. Throws what blend's blending and rendering throw
  // (usage for a weight outside [0, 1]).
  cv::Mat render(std::span<const float> weights);

 private:
  const blend::Model& model_;
  FaceFrameOptions options_;
  blend::GeometryBlender geometry_;
  blend::Viewpoint viewpoint_;
  blend::Mesh face_;
  std::vector<blend::Mesh> parts_;
  cv::Mat texture_;
  std::vector<float> texture_weights_;  // the weights texture_ was blended with: silence repeats a frame
  blend::render::RenderBuffers buffers_;  // one frame's G-buffer and shaded image, reused by the next
};

}  // namespace facecap::lipsync
