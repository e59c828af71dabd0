#pragma once
// The one triangle rasteriser of the project: a G-buffer pass that records, for every pixel
// centre, the nearest triangle, where on it (perspective-correct barycentric coordinates) and its
// depth. It knows no lens and no light: the caller projects its vertices first (a pinhole in the
// virtual rig, the full camera model in the preview) and shades the G-buffer afterwards (the
// rig's photo and scan shading, the preview's texture and headlight), so every image the project
// draws is drawn by the same edge loop with the same depth convention.
//
// Depth convention: `depth` holds z in the camera frame (metres, along the optical axis), +inf
// where nothing is seen; a nearer surface has a smaller z, and of two surfaces at exactly the same
// z the triangle that comes first in the list wins.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace facecap::blend::render {

// A vertex on the image plane: its pixel position (the centre of the top-left pixel is (0, 0),
// docs/architecture.md) and 1/z. A vertex that is not in view (behind the near plane, or outside
// where the lens model is valid) has inv_depth <= 0, and no triangle that uses it is drawn.
struct ScreenVertex {
  float x = 0, y = 0;
  float inv_depth = 0;
};

// What each pixel centre sees: the nearest triangle and where on it.
struct GBuffer {
  cv::Mat depth;     // CV_32F, z in the camera frame (metres), +inf where nothing is seen
  cv::Mat triangle;  // CV_32S, triangle index, -1 where nothing is seen
  cv::Mat bary;      // CV_32FC3, perspective-correct barycentric coordinates of the three corners
};

// Rasterises `triangles` (vertex indices into `screen`, one column each; either winding) into a
// width x height G-buffer. Runs on OpenCV's thread pool in horizontal bands; every band draws the
// triangles in list order, so the result does not depend on the number of threads.
GBuffer rasterize_gbuffer(const std::vector<ScreenVertex>& screen, const Eigen::Ref<const Eigen::Matrix3Xi>& triangles,
                          int width, int height);

// The same pass into `g`, reusing its buffers where they already have the size: a renderer that
// draws frame after frame (a video) saves their allocation, which at a supersampled frame's size
// costs as much as the drawing. Unlike rasterize_gbuffer, `bary` keeps whatever it held where
// nothing is seen (triangle -1).
void rasterize_gbuffer_into(const std::vector<ScreenVertex>& screen, const Eigen::Ref<const Eigen::Matrix3Xi>& triangles,
                            int width, int height, GBuffer& g);

// The barycentric mix of a triangle's three corner values at one pixel.
template <typename V>
V mix_corners(const cv::Vec3f& bary, const V& a, const V& b, const V& c) {
  return bary[0] * a + bary[1] * b + bary[2] * c;
}

}  // namespace facecap::blend::render
