#include "facecap/sim/raster.h"

#include <opencv2/core/utility.hpp>

namespace facecap::sim {

namespace {
// Pixel position and 1/z of every vertex on the pinhole; a vertex nearer than near_m is marked
// not in view.
std::vector<blend::render::ScreenVertex> project(const std::vector<Eigen::Vector3f>& pts, const Pinhole& ph,
                                                 float near_m) {
  std::vector<blend::render::ScreenVertex> screen(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3f& p = pts[i];
    if (p.z() < near_m) {
      screen[i] = {0, 0, -1};
      continue;
    }
    const float iz = 1.0f / p.z();
    screen[i] = {static_cast<float>(ph.fx * p.x() * iz + ph.cx), static_cast<float>(ph.fy * p.y() * iz + ph.cy), iz};
  }
  return screen;
}
}  // namespace

GBuffer rasterize(const std::vector<Eigen::Vector3f>& pts, const std::vector<Eigen::Vector3i>& tris, const Pinhole& ph,
                  float near_m) {
  return blend::render::rasterize_gbuffer(project(pts, ph, near_m), triangle_columns(tris), ph.width, ph.height);
}

namespace {
template <typename V, int N>
cv::Mat interpolate_impl(const GBuffer& g, const std::vector<Eigen::Vector3i>& tris, const std::vector<V>& attr) {
  cv::Mat out(g.triangle.size(), CV_MAKETYPE(CV_32F, N), cv::Scalar::all(0));
  cv::parallel_for_(cv::Range(0, g.triangle.rows), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      const int* tri = g.triangle.ptr<int>(y);
      const cv::Vec3f* bary = g.bary.ptr<cv::Vec3f>(y);
      float* o = out.ptr<float>(y);
      for (int x = 0; x < g.triangle.cols; ++x) {
        if (tri[x] < 0) continue;
        const auto& t = tris[tri[x]];
        const V v = blend::render::mix_corners(bary[x], attr[t[0]], attr[t[1]], attr[t[2]]);
        for (int k = 0; k < N; ++k) o[x * N + k] = v[k];
      }
    }
  });
  return out;
}
}  // namespace

cv::Mat interpolate(const GBuffer& g, const std::vector<Eigen::Vector3i>& t, const std::vector<Eigen::Vector3f>& a) {
  return interpolate_impl<Eigen::Vector3f, 3>(g, t, a);
}
cv::Mat interpolate(const GBuffer& g, const std::vector<Eigen::Vector3i>& t, const std::vector<Eigen::Vector2f>& a) {
  return interpolate_impl<Eigen::Vector2f, 2>(g, t, a);
}

}  // namespace facecap::sim
