#include "facecap/blend/render/gbuffer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core/utility.hpp>

namespace facecap::blend::render {
namespace {

// The pixel rows [y_begin, y_end) of the G-buffer: one band of the parallel pass.
struct Band {
  int y_begin, y_end;
};

// Draws triangle `t` (corners a, b, c) into the rows of `band`: edge functions normalised by the
// signed area (so both windings are drawn), 1/z interpolated linearly on screen, and the
// barycentric coordinates divided back by it so that attributes interpolate perspective-correctly.
void draw_triangle(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, int t, const Band& band,
                   GBuffer& g) {
  const float min_y = std::min({a.y, b.y, c.y}), max_y = std::max({a.y, b.y, c.y});
  const int y0 = std::max(band.y_begin, static_cast<int>(std::ceil(min_y)));
  const int y1 = std::min(band.y_end - 1, static_cast<int>(std::floor(max_y)));
  if (y0 > y1) return;
  const float min_x = std::min({a.x, b.x, c.x}), max_x = std::max({a.x, b.x, c.x});
  const int x0 = std::max(0, static_cast<int>(std::ceil(min_x)));
  const int x1 = std::min(g.depth.cols - 1, static_cast<int>(std::floor(max_x)));
  if (x0 > x1) return;
  const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (std::abs(area) < 1e-12f) return;
  const float inv_area = 1.0f / area;
  for (int y = y0; y <= y1; ++y) {
    float* depth = g.depth.ptr<float>(y);
    int* tri = g.triangle.ptr<int>(y);
    cv::Vec3f* bary = g.bary.ptr<cv::Vec3f>(y);
    const float py = static_cast<float>(y);
    for (int x = x0; x <= x1; ++x) {
      const float px = static_cast<float>(x);
      const float l0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) * inv_area;
      const float l1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) * inv_area;
      const float l2 = 1.0f - l0 - l1;
      if (l0 < 0 || l1 < 0 || l2 < 0) continue;
      const float w0 = l0 * a.inv_depth, w1 = l1 * b.inv_depth, w2 = l2 * c.inv_depth;
      const float z = 1.0f / (w0 + w1 + w2);
      if (z >= depth[x]) continue;  // the depth convention of gbuffer.h: smaller z wins, ties keep the first
      depth[x] = z;
      tri[x] = t;
      bary[x] = cv::Vec3f(w0 * z, w1 * z, w2 * z);
    }
  }
}

// For every band, the triangles (in list order) whose rows reach it: a band then visits only its
// own triangles instead of testing every triangle of the mesh, which matters when one thread runs
// all the bands.
std::vector<std::vector<int>> triangles_by_band(const std::vector<ScreenVertex>& screen, const Eigen::Ref<const Eigen::Matrix3Xi>& triangles,
                                                int height, int bands) {
  std::vector<int> band_of_row(static_cast<std::size_t>(height));
  for (int band = 0; band < bands; ++band)
    for (int y = height * band / bands; y < height * (band + 1) / bands; ++y) band_of_row[static_cast<std::size_t>(y)] = band;
  std::vector<std::vector<int>> lists(static_cast<std::size_t>(bands));
  for (int t = 0; t < static_cast<int>(triangles.cols()); ++t) {
    const ScreenVertex& a = screen[static_cast<std::size_t>(triangles(0, t))];
    const ScreenVertex& b = screen[static_cast<std::size_t>(triangles(1, t))];
    const ScreenVertex& c = screen[static_cast<std::size_t>(triangles(2, t))];
    if (a.inv_depth <= 0 || b.inv_depth <= 0 || c.inv_depth <= 0) continue;  // not wholly in view
    // The rows draw_triangle would draw, clamped in float first so that no far-off corner overflows an int.
    const float top = std::max(0.0f, std::ceil(std::min({a.y, b.y, c.y})));
    const float bottom = std::min(static_cast<float>(height - 1), std::floor(std::max({a.y, b.y, c.y})));
    if (!(top <= bottom)) continue;
    const int first = band_of_row[static_cast<std::size_t>(top)], last = band_of_row[static_cast<std::size_t>(bottom)];
    for (int band = first; band <= last; ++band) lists[static_cast<std::size_t>(band)].push_back(t);
  }
  return lists;
}

}  // namespace

GBuffer rasterize_gbuffer(const std::vector<ScreenVertex>& screen, const Eigen::Ref<const Eigen::Matrix3Xi>& triangles,
                          int width, int height) {
  GBuffer g;
  g.depth = cv::Mat(height, width, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  g.triangle = cv::Mat(height, width, CV_32S, cv::Scalar(-1));
  g.bary = cv::Mat(height, width, CV_32FC3, cv::Scalar(0, 0, 0));
  const int bands = std::max(1, std::min(height, 32));
  const std::vector<std::vector<int>> band_triangles = triangles_by_band(screen, triangles, height, bands);
  cv::parallel_for_(cv::Range(0, bands), [&](const cv::Range& range) {
    for (int band = range.start; band < range.end; ++band) {
      const Band rows{height * band / bands, height * (band + 1) / bands};
      for (const int t : band_triangles[static_cast<std::size_t>(band)]) {
        const ScreenVertex& a = screen[static_cast<std::size_t>(triangles(0, t))];
        const ScreenVertex& b = screen[static_cast<std::size_t>(triangles(1, t))];
        const ScreenVertex& c = screen[static_cast<std::size_t>(triangles(2, t))];
        draw_triangle(a, b, c, t, rows, g);
      }
    }
  });
  return g;
}

}  // namespace facecap::blend::render
