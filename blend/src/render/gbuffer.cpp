#include "facecap/blend/render/gbuffer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core/utility.hpp>

#include "gbuffer_kernel.h"

namespace facecap::blend::render {
namespace {

// The pixel rows [y_begin, y_end) of the G-buffer: one band of the parallel pass.
struct Band {
  int y_begin, y_end;
};

// Draws triangle `t` (corners a, b, c) into the rows of `band` with the span kernel
// (gbuffer_kernel.h): edge functions normalised by the signed area (so both windings are drawn),
// 1/z interpolated linearly on screen, and the barycentric coordinates divided back by it so that
// attributes interpolate perspective-correctly.
void draw_triangle(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, int t, const Band& band,
                   detail::DrawSpan draw_span, GBuffer& g) {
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
  const detail::SpanTriangle triangle{{a.x, a.y, a.inv_depth}, {b.x, b.y, b.inv_depth}, {c.x, c.y, c.inv_depth}, 1.0f / area, t};
  const detail::SpanTarget target{g.depth.ptr<float>(),
                                  g.triangle.ptr<int>(),
                                  g.bary.ptr<float>(),
                                  static_cast<long>(g.depth.step1()),
                                  static_cast<long>(g.triangle.step1()),
                                  static_cast<long>(g.bary.step1()),
                                  g.depth.cols};
  draw_span(triangle, {x0, x1, y0, y1}, target);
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
  g.bary = cv::Mat(height, width, CV_32FC3, cv::Scalar(0, 0, 0));
  rasterize_gbuffer_into(screen, triangles, width, height, g);
  return g;
}

void rasterize_gbuffer_into(const std::vector<ScreenVertex>& screen, const Eigen::Ref<const Eigen::Matrix3Xi>& triangles,
                            int width, int height, GBuffer& g) {
  g.depth.create(height, width, CV_32F);
  g.depth.setTo(std::numeric_limits<float>::infinity());
  g.triangle.create(height, width, CV_32S);
  g.triangle.setTo(-1);
  g.bary.create(height, width, CV_32FC3);
  const int bands = std::max(1, std::min(height, 32));
  const std::vector<std::vector<int>> band_triangles = triangles_by_band(screen, triangles, height, bands);
  const detail::DrawSpan draw_span = detail::draw_span();
  cv::parallel_for_(cv::Range(0, bands), [&](const cv::Range& range) {
    for (int band = range.start; band < range.end; ++band) {
      const Band rows{height * band / bands, height * (band + 1) / bands};
      for (const int t : band_triangles[static_cast<std::size_t>(band)]) {
        const ScreenVertex& a = screen[static_cast<std::size_t>(triangles(0, t))];
        const ScreenVertex& b = screen[static_cast<std::size_t>(triangles(1, t))];
        const ScreenVertex& c = screen[static_cast<std::size_t>(triangles(2, t))];
        draw_triangle(a, b, c, t, rows, draw_span, g);
      }
    }
  });
}

}  // namespace facecap::blend::render
