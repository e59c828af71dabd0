#pragma once
// The virtual cameras' and the projector's shadow map's projection onto an ideal pinhole, over
// the project's one G-buffer pass (blend/render/gbuffer.h). Lens distortion is not applied here;
// lens.h resamples the pinhole image through the lens afterwards, as light through a real lens
// would be.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "facecap/blend/render/gbuffer.h"
#include "facecap/core/rigid3.h"

namespace facecap::sim {

// An ideal pinhole: x right, y down, z forward, pixel centres at integers (docs/architecture.md, "Conventions").
struct Pinhole {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
};

// What each pixel centre sees; depth is z in the camera frame, +inf where nothing is seen.
using blend::render::GBuffer;

// Rig-frame points (one column each) in the frame `frame_from_rig` maps into: a camera's, for
// rasterize().
Eigen::Matrix3Xf to_frame(const Rigid3d& frame_from_rig, const Eigen::Ref<const Eigen::Matrix3Xf>& rig_points);

// Rasterises triangles (one column each, as blend::Mesh holds them) whose vertices are given in
// the camera frame, one column each; a triangle with a corner nearer than `near_m` is not drawn.
// The result does not depend on the number of threads.
GBuffer rasterize(const Eigen::Ref<const Eigen::Matrix3Xf>& camera_points, const Eigen::Ref<const Eigen::Matrix3Xi>& triangles,
                  const Pinhole& pinhole, float near_m = 0.05f);

// Interpolates a per-vertex attribute (one column per vertex) at every seen pixel (zero where
// nothing is seen).
cv::Mat interpolate(const GBuffer& g, const Eigen::Ref<const Eigen::Matrix3Xi>& triangles,
                    const Eigen::Matrix3Xf& attribute);  // CV_32FC3
cv::Mat interpolate(const GBuffer& g, const Eigen::Ref<const Eigen::Matrix3Xi>& triangles,
                    const Eigen::Matrix2Xf& attribute);  // CV_32FC2

}  // namespace facecap::sim
