#pragma once
// Rendered views of a blended face: one view, or a turntable of several side by side, from the
// photo camera when there is one (so that a view compares with the photos), else from a camera
// framing the neutral from the front.

#include <optional>
#include <opencv2/core.hpp>

#include "facecap/blend/mesh.h"
#include "facecap/blend/render/rasterizer.h"
#include "facecap/core/camera_model.h"
#include "facecap/core/rigid3.h"

namespace facecap::blend {

struct Viewpoint {
  CameraModel camera;
  Rigid3d camera_from_model;
};

// The photo camera (`photo`, poses in the model's frame) scaled so its longer side is `size`
// pixels, or without one a `size` x `size` camera framing `neutral`.
Viewpoint view_from(const std::optional<Viewpoint>& photo, const Mesh& neutral, int size);

struct TurntableOptions {
  int views = 1;              // 1: a single view; more: a sweep, side by side from left to right
  double yaw_deg = 0;         // the head turned by this much about its vertical axis (all views)
  double sweep_deg = 120;     // a sweep runs from yaw - sweep/2 to yaw + sweep/2
  render::RenderOptions render;
};

// The views of `mesh` with `texture` from `viewpoint`, turned about the head's vertical axis
// (render::turntable_pose), side by side: a CV_8UC3 image views x camera width wide. `parts`
// (the model's eyeballs and mouth interior, blended alike) are drawn with the face, depth-tested.
// Throws facecap::Error: usage (fewer than 1 view, a yaw or sweep that is not finite), and what
// render::render_meshes throws.
cv::Mat render_turntable(const Mesh& mesh, const cv::Mat& texture, const Viewpoint& viewpoint,
                         const TurntableOptions& options = {}, std::span<const render::TexturedMesh> parts = {});

}  // namespace facecap::blend
