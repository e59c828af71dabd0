// The G-buffer's span kernel (blend/src/render/gbuffer_kernel.h): both of its builds (SSE2 and
// AVX2) draw exactly what the rasteriser's per-pixel expression draws, bit for bit, on triangles of
// every size, partly off the buffer's right edge and over each other, so that the virtual rig's
// images and the preview do not depend on the processor.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <opencv2/core.hpp>

#include "../../blend/src/render/gbuffer_kernel.h"

namespace facecap::blend::render {
namespace {

using detail::SpanBox;
using detail::SpanTarget;
using detail::SpanTriangle;

struct Buffers {
  cv::Mat depth, triangle, bary;
  explicit Buffers(cv::Size size)
      : depth(size, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity())),
        triangle(size, CV_32S, cv::Scalar(-1)),
        bary(size, CV_32FC3, cv::Scalar(0, 0, 0)) {}
  SpanTarget target() {
    return {depth.ptr<float>(), triangle.ptr<int>(), bary.ptr<float>(), static_cast<long>(depth.step1()),
            static_cast<long>(triangle.step1()), static_cast<long>(bary.step1()), depth.cols};
  }
};

// The rasteriser's expression, pixel by pixel, written out here independently of the kernel.
void draw_reference(const SpanTriangle& t, const SpanBox& box, Buffers& out) {
  const auto &a = t.a, &b = t.b, &c = t.c;
  for (int y = box.y0; y <= box.y1; ++y) {
    const float py = static_cast<float>(y);
    for (int x = box.x0; x <= box.x1; ++x) {
      const float px = static_cast<float>(x);
      const float l0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) * t.inv_area;
      const float l1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) * t.inv_area;
      const float l2 = 1.0f - l0 - l1;
      if (l0 < 0 || l1 < 0 || l2 < 0) continue;
      const float w0 = l0 * a.inv_depth, w1 = l1 * b.inv_depth, w2 = l2 * c.inv_depth;
      const float z = 1.0f / (w0 + w1 + w2);
      if (z >= out.depth.at<float>(y, x)) continue;
      out.depth.at<float>(y, x) = z;
      out.triangle.at<int>(y, x) = t.index;
      out.bary.at<cv::Vec3f>(y, x) = cv::Vec3f(w0 * z, w1 * z, w2 * z);
    }
  }
}

// Seeded triangles from a pixel across to most of the buffer, at depths 0.3 to 2 m.
std::vector<SpanTriangle> random_triangles(cv::Size size, int count) {
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<SpanTriangle> out;
  while (static_cast<int>(out.size()) < count) {
    const float scale = std::pow(2.0f, 8.0f * unit(rng)) * 0.5f;  // 0.5 to 128 px across
    const float cx = size.width * (1.2f * unit(rng) - 0.1f), cy = size.height * (1.2f * unit(rng) - 0.1f);
    auto corner = [&] {
      return detail::SpanCorner{cx + scale * (2 * unit(rng) - 1), cy + scale * (2 * unit(rng) - 1), 1.0f / (0.3f + 1.7f * unit(rng))};
    };
    const SpanTriangle t{corner(), corner(), corner(), 0, static_cast<int>(out.size())};
    const float area = (t.b.x - t.a.x) * (t.c.y - t.a.y) - (t.b.y - t.a.y) * (t.c.x - t.a.x);
    if (std::abs(area) < 1e-3f) continue;
    out.push_back(t);
    out.back().inv_area = 1.0f / area;
  }
  return out;
}

SpanBox box_of(const SpanTriangle& t, cv::Size size) {
  const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({t.a.x, t.b.x, t.c.x}))));
  const int x1 = std::min(size.width - 1, static_cast<int>(std::floor(std::max({t.a.x, t.b.x, t.c.x}))));
  const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({t.a.y, t.b.y, t.c.y}))));
  const int y1 = std::min(size.height - 1, static_cast<int>(std::floor(std::max({t.a.y, t.b.y, t.c.y}))));
  return {x0, x1, y0, y1};
}

bool same_bits(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

void expect_kernel_draws_reference(detail::DrawSpan kernel) {
  const cv::Size size(203, 97);  // rows that are no whole number of 8-pixel steps
  Buffers reference(size), drawn(size);
  int covered = 0;
  for (const SpanTriangle& t : random_triangles(size, 3000)) {
    const SpanBox box = box_of(t, size);
    if (box.x0 > box.x1 || box.y0 > box.y1) continue;
    draw_reference(t, box, reference);
    kernel(t, box, drawn.target());
  }
  covered = cv::countNonZero(reference.triangle >= 0);
  ASSERT_GT(covered, size.area() / 2) << "the triangles should cover most of the buffer";
  EXPECT_TRUE(same_bits(reference.depth, drawn.depth));
  EXPECT_TRUE(same_bits(reference.triangle, drawn.triangle));
  EXPECT_TRUE(same_bits(reference.bary, drawn.bary));
}

TEST(GBufferKernel, BaselineDrawsTheReferenceBitForBit) { expect_kernel_draws_reference(detail::draw_span_baseline); }

TEST(GBufferKernel, Avx2DrawsTheReferenceBitForBit) {
#if !defined(FACECAP_HAVE_AVX2_KERNEL)
  GTEST_SKIP() << "this build has no AVX2 kernel";
#else
  if (!cv::checkHardwareSupport(CV_CPU_AVX2) || !cv::checkHardwareSupport(CV_CPU_FMA3)) GTEST_SKIP() << "no AVX2 on this CPU";
  expect_kernel_draws_reference(detail::draw_span_avx2);
#endif
}

}  // namespace
}  // namespace facecap::blend::render
