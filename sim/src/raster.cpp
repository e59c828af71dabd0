#include "facecap/sim/raster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core/utility.hpp>

namespace facecap::sim {

GBuffer rasterize(const std::vector<Eigen::Vector3f>& pts, const std::vector<Eigen::Vector3i>& tris, const Pinhole& ph,
                  float near_m) {
  GBuffer g;
  g.depth = cv::Mat(ph.height, ph.width, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  g.triangle = cv::Mat(ph.height, ph.width, CV_32S, cv::Scalar(-1));
  g.bary = cv::Mat(ph.height, ph.width, CV_32FC3, cv::Scalar(0, 0, 0));
  // Screen positions and 1/z once per vertex.
  std::vector<Eigen::Vector3f> screen(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3f& p = pts[i];
    if (p.z() < near_m) {
      screen[i] = Eigen::Vector3f(0, 0, -1);
      continue;
    }
    const float iz = 1.0f / p.z();
    screen[i] = Eigen::Vector3f(static_cast<float>(ph.fx * p.x() * iz + ph.cx),
                                static_cast<float>(ph.fy * p.y() * iz + ph.cy), iz);
  }
  const int bands = std::max(1, std::min(ph.height, 32));
  cv::parallel_for_(cv::Range(0, bands), [&](const cv::Range& range) {
    for (int band = range.start; band < range.end; ++band) {
      const int y_begin = ph.height * band / bands, y_end = ph.height * (band + 1) / bands;
      for (std::size_t t = 0; t < tris.size(); ++t) {
        const Eigen::Vector3f& a = screen[tris[t][0]];
        const Eigen::Vector3f& b = screen[tris[t][1]];
        const Eigen::Vector3f& c = screen[tris[t][2]];
        if (a.z() <= 0 || b.z() <= 0 || c.z() <= 0) continue;  // crosses the near plane: not in view
        const float min_y = std::min({a.y(), b.y(), c.y()}), max_y = std::max({a.y(), b.y(), c.y()});
        const int y0 = std::max(y_begin, static_cast<int>(std::ceil(min_y)));
        const int y1 = std::min(y_end - 1, static_cast<int>(std::floor(max_y)));
        if (y0 > y1) continue;
        const float min_x = std::min({a.x(), b.x(), c.x()}), max_x = std::max({a.x(), b.x(), c.x()});
        const int x0 = std::max(0, static_cast<int>(std::ceil(min_x)));
        const int x1 = std::min(ph.width - 1, static_cast<int>(std::floor(max_x)));
        if (x0 > x1) continue;
        const float area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
        if (std::abs(area) < 1e-12f) continue;
        const float inv_area = 1.0f / area;
        for (int y = y0; y <= y1; ++y) {
          float* depth = g.depth.ptr<float>(y);
          int* tri = g.triangle.ptr<int>(y);
          cv::Vec3f* bary = g.bary.ptr<cv::Vec3f>(y);
          const float py = static_cast<float>(y);
          for (int x = x0; x <= x1; ++x) {
            const float px = static_cast<float>(x);
            // Edge functions, normalised by the signed area so both windings are drawn.
            const float l0 = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) * inv_area;
            const float l1 = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) * inv_area;
            const float l2 = 1.0f - l0 - l1;
            if (l0 < 0 || l1 < 0 || l2 < 0) continue;
            const float w0 = l0 * a.z(), w1 = l1 * b.z(), w2 = l2 * c.z();
            const float sum = w0 + w1 + w2;
            const float z = 1.0f / sum;
            if (z >= depth[x]) continue;
            depth[x] = z;
            tri[x] = static_cast<int>(t);
            bary[x] = cv::Vec3f(w0 * z, w1 * z, w2 * z);
          }
        }
      }
    }
  });
  return g;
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
        const V v = bary[x][0] * attr[t[0]] + bary[x][1] * attr[t[1]] + bary[x][2] * attr[t[2]];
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
