#include "facecap/sim/raster.h"

#include <opencv2/core/utility.hpp>
#include <vector>

namespace facecap::sim {

namespace {
// Pixel position and 1/z of every vertex on the pinhole; a vertex nearer than near_m is marked
// not in view.
std::vector<blend::render::ScreenVertex> project(const Eigen::Ref<const Eigen::Matrix3Xf>& pts, const Pinhole& ph,
                                                 float near_m) {
  std::vector<blend::render::ScreenVertex> screen(static_cast<std::size_t>(pts.cols()));
  for (Eigen::Index i = 0; i < pts.cols(); ++i) {
    const auto p = pts.col(i);
    blend::render::ScreenVertex& s = screen[static_cast<std::size_t>(i)];
    if (p.z() < near_m) {
      s = {0, 0, -1};
      continue;
    }
    const float iz = 1.0f / p.z();
    s = {static_cast<float>(ph.fx * p.x() * iz + ph.cx), static_cast<float>(ph.fy * p.y() * iz + ph.cy), iz};
  }
  return screen;
}
}  // namespace

Eigen::Matrix3Xf to_frame(const Rigid3d& frame_from_rig, const Eigen::Ref<const Eigen::Matrix3Xf>& pts) {
  const Eigen::Matrix3f r = frame_from_rig.rotation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f t = frame_from_rig.translation.cast<float>();
  Eigen::Matrix3Xf out(3, pts.cols());
  // Column by column: the same float arithmetic for every vertex, whatever the count.
  for (Eigen::Index i = 0; i < pts.cols(); ++i) out.col(i) = r * pts.col(i) + t;
  return out;
}

GBuffer rasterize(const Eigen::Ref<const Eigen::Matrix3Xf>& pts, const Eigen::Ref<const Eigen::Matrix3Xi>& tris,
                  const Pinhole& ph, float near_m) {
  return blend::render::rasterize_gbuffer(project(pts, ph, near_m), tris, ph.width, ph.height);
}

namespace {
template <int N>
cv::Mat interpolate_impl(const GBuffer& g, const Eigen::Ref<const Eigen::Matrix3Xi>& tris,
                         const Eigen::Matrix<float, N, Eigen::Dynamic>& attr) {
  using V = Eigen::Matrix<float, N, 1>;
  cv::Mat out(g.triangle.size(), CV_MAKETYPE(CV_32F, N), cv::Scalar::all(0));
  cv::parallel_for_(cv::Range(0, g.triangle.rows), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      const int* tri = g.triangle.ptr<int>(y);
      const cv::Vec3f* bary = g.bary.ptr<cv::Vec3f>(y);
      float* o = out.ptr<float>(y);
      for (int x = 0; x < g.triangle.cols; ++x) {
        if (tri[x] < 0) continue;
        const auto t = tris.col(tri[x]);
        const V v = blend::render::mix_corners<V>(bary[x], attr.col(t[0]), attr.col(t[1]), attr.col(t[2]));
        for (int k = 0; k < N; ++k) o[x * N + k] = v[k];
      }
    }
  });
  return out;
}
}  // namespace

cv::Mat interpolate(const GBuffer& g, const Eigen::Ref<const Eigen::Matrix3Xi>& t,
                    const Eigen::Matrix3Xf& a) {
  return interpolate_impl<3>(g, t, a);
}
cv::Mat interpolate(const GBuffer& g, const Eigen::Ref<const Eigen::Matrix3Xi>& t,
                    const Eigen::Matrix2Xf& a) {
  return interpolate_impl<2>(g, t, a);
}

}  // namespace facecap::sim
