#pragma once
// The virtual cameras' and the projector's shadow map's projection onto an ideal pinhole, over
// the project's one G-buffer pass (blend/render/gbuffer.h). Lens distortion is not applied here;
// lens.h resamples the pinhole image through the lens afterwards, as light through a real lens
// would be.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "facecap/blend/render/gbuffer.h"

namespace facecap::sim {

// An ideal pinhole: x right, y down, z forward, pixel centres at integers (docs/architecture.md, "Conventions").
struct Pinhole {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
};

// What each pixel centre sees; depth is z in the camera frame, +inf where nothing is seen.
using blend::render::GBuffer;

// Rasterises triangles whose vertices are given in the camera frame; a triangle with a corner
// nearer than `near_m` is not drawn. The result does not depend on the number of threads.
GBuffer rasterize(const std::vector<Eigen::Vector3f>& camera_points, const std::vector<Eigen::Vector3i>& triangles,
                  const Pinhole& pinhole, float near_m = 0.05f);

// Interpolates a per-vertex attribute at every seen pixel (zero where nothing is seen).
cv::Mat interpolate(const GBuffer& g, const std::vector<Eigen::Vector3i>& triangles,
                    const std::vector<Eigen::Vector3f>& attribute);  // CV_32FC3
cv::Mat interpolate(const GBuffer& g, const std::vector<Eigen::Vector3i>& triangles,
                    const std::vector<Eigen::Vector2f>& attribute);  // CV_32FC2

// The triangle list as the G-buffer pass takes it (one column per triangle), without a copy.
inline Eigen::Map<const Eigen::Matrix3Xi> triangle_columns(const std::vector<Eigen::Vector3i>& triangles) {
  return {triangles.empty() ? nullptr : triangles.front().data(), 3, static_cast<Eigen::Index>(triangles.size())};
}

}  // namespace facecap::sim
