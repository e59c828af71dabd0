#pragma once
// Triangle rasterisation into a pinhole image: the geometric core of the virtual cameras and of
// the projector's shadow map. Lens distortion is not applied here; lens.h resamples the pinhole
// image through the lens afterwards, as light through a real lens would be.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace facecap::sim {

// An ideal pinhole: x right, y down, z forward, pixel centres at integers (docs/architecture.md, "Conventions").
struct Pinhole {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
};

// What each pixel centre sees: the nearest triangle and where on it.
struct GBuffer {
  cv::Mat depth;     // CV_32F, z in the camera frame (metres), +inf where nothing is seen
  cv::Mat triangle;  // CV_32S, triangle index, -1 where nothing is seen
  cv::Mat bary;      // CV_32FC3, perspective-correct barycentric coordinates of the three corners
};

// Rasterises triangles whose vertices are given in the camera frame. Runs on OpenCV's thread
// pool in horizontal bands; the result does not depend on the number of threads.
GBuffer rasterize(const std::vector<Eigen::Vector3f>& camera_points, const std::vector<Eigen::Vector3i>& triangles,
                  const Pinhole& pinhole, float near_m = 0.05f);

// Interpolates a per-vertex attribute at every seen pixel (zero where nothing is seen).
cv::Mat interpolate(const GBuffer& g, const std::vector<Eigen::Vector3i>& triangles,
                    const std::vector<Eigen::Vector3f>& attribute);  // CV_32FC3
cv::Mat interpolate(const GBuffer& g, const std::vector<Eigen::Vector3i>& triangles,
                    const std::vector<Eigen::Vector2f>& attribute);  // CV_32FC2

}  // namespace facecap::sim
