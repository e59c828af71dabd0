// The G-buffer span kernel (gbuffer_kernel.h), written once with OpenCV's universal intrinsics and
// compiled once per instruction-set level by facecap_simd_kernel() (blend/CMakeLists.txt), never on
// its own.
#include "../simd_intrinsics.h"

#include "gbuffer_kernel.h"

namespace facecap::blend::render::detail::FACECAP_SIMD_NAMESPACE {
namespace {

// One row of the box: the rows of the three buffers.
struct Row {
  float* depth;
  int* triangle;
  float* bary;
};

// One pixel centre, the expression every lane of the vector loop repeats.
inline void draw_pixel(const SpanTriangle& t, float py, int x, const Row& row) {
  const SpanCorner &a = t.a, &b = t.b, &c = t.c;
  const float px = static_cast<float>(x);
  const float l0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) * t.inv_area;
  const float l1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) * t.inv_area;
  const float l2 = 1.0f - l0 - l1;
  if (!(l0 >= 0 && l1 >= 0 && l2 >= 0)) return;
  const float w0 = l0 * a.inv_depth, w1 = l1 * b.inv_depth, w2 = l2 * c.inv_depth;
  const float z = 1.0f / (w0 + w1 + w2);
  if (!(z < row.depth[x])) return;
  row.depth[x] = z;
  row.triangle[x] = t.index;
  row.bary[3 * x] = w0 * z;
  row.bary[3 * x + 1] = w1 * z;
  row.bary[3 * x + 2] = w2 * z;
}

#if CV_SIMD
constexpr int kLanes = cv::v_float32::nlanes;

// The triangle's constants, one per lane.
struct Lanes {
  cv::v_float32 lane, zero, one, inv_area, ax, bx, cx, ia, ib, ic;
};

Lanes lanes_of(const SpanTriangle& t) {
  alignas(64) static const float kLane[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
  return {cv::vx_load_aligned(kLane),         cv::vx_setzero_f32(),        cv::vx_setall_f32(1.0f),
          cv::vx_setall_f32(t.inv_area),      cv::vx_setall_f32(t.a.x),    cv::vx_setall_f32(t.b.x),
          cv::vx_setall_f32(t.c.x),           cv::vx_setall_f32(t.a.inv_depth), cv::vx_setall_f32(t.b.inv_depth),
          cv::vx_setall_f32(t.c.inv_depth)};
}

// Pixel centres x..x+kLanes-1 of one row (all inside the row), as draw_pixel draws each, of
// which those up to `last` are drawn: a small triangle's box is rarely a whole number of steps
// wide, and its last pixels drawn one by one would cost more than the rest of it.
inline void draw_lanes(const SpanTriangle& t, const Lanes& v, float py, int x, int last, const Row& row) {
  const cv::v_float32 ay_py = cv::vx_setall_f32(t.a.y - py), by_py = cv::vx_setall_f32(t.b.y - py), cy_py = cv::vx_setall_f32(t.c.y - py);
  const cv::v_float32 px = cv::vx_setall_f32(static_cast<float>(x)) + v.lane;
  const cv::v_float32 l0 = ((v.bx - px) * cy_py - by_py * (v.cx - px)) * v.inv_area;
  const cv::v_float32 l1 = ((v.cx - px) * ay_py - cy_py * (v.ax - px)) * v.inv_area;
  const cv::v_float32 l2 = v.one - l0 - l1;
  const cv::v_float32 wanted = px <= cv::vx_setall_f32(static_cast<float>(last));
  const cv::v_float32 inside = (l0 >= v.zero) & (l1 >= v.zero) & (l2 >= v.zero) & wanted;
  if (cv::v_signmask(inside) == 0) return;
  const cv::v_float32 w0 = l0 * v.ia, w1 = l1 * v.ib, w2 = l2 * v.ic;
  const cv::v_float32 z = v.one / (w0 + w1 + w2);
  const int mask = cv::v_signmask(inside & (z < cv::vx_load(row.depth + x)));
  if (mask == 0) return;
  alignas(64) float z_out[kLanes], w0_out[kLanes], w1_out[kLanes], w2_out[kLanes];
  cv::v_store_aligned(z_out, z);
  cv::v_store_aligned(w0_out, w0 * z);
  cv::v_store_aligned(w1_out, w1 * z);
  cv::v_store_aligned(w2_out, w2 * z);
  for (int k = 0; k < kLanes; ++k) {
    if (!(mask & (1 << k))) continue;
    const int p = x + k;
    row.depth[p] = z_out[k];
    row.triangle[p] = t.index;
    row.bary[3 * p] = w0_out[k];
    row.bary[3 * p + 1] = w1_out[k];
    row.bary[3 * p + 2] = w2_out[k];
  }
}
#endif

}  // namespace

void draw_span(const SpanTriangle& t, const SpanBox& box, const SpanTarget& target) {
#if CV_SIMD
  const Lanes v = lanes_of(t);
#endif
  for (int y = box.y0; y <= box.y1; ++y) {
    const Row row{target.depth + y * target.depth_step, target.triangle + y * target.triangle_step, target.bary + y * target.bary_step};
    const float py = static_cast<float>(y);
    int x = box.x0;
#if CV_SIMD
    for (; x <= box.x1 && x + kLanes <= target.width; x += kLanes) draw_lanes(t, v, py, x, box.x1, row);
#endif
    for (; x <= box.x1; ++x) draw_pixel(t, py, x, row);
  }
}

}  // namespace facecap::blend::render::detail::FACECAP_SIMD_NAMESPACE
