#pragma once
// The G-buffer pass's inner loop (gbuffer.h): one triangle over a box of pixel centres, its edge
// functions, perspective-correct barycentric coordinates and depth test at every one.
// Written once with OpenCV's universal intrinsics (gbuffer_kernel.simd.cpp) and built for the
// baseline (SSE2, 4 pixels a step) and avx2 (8 pixels a step). Every lane computes what the
// scalar expression computes, operation for operation, and the kernel is compiled without
// contracting a multiply and an add into one (-ffp-contract=off): both versions draw the same bits,
// on any processor, so the virtual rig's images do not depend on the machine.

namespace facecap::blend::render::detail {

struct SpanCorner {
  float x, y, inv_depth;
};

// A triangle ready to draw: its corners and 1 / its signed area (twice it, in pixels).
struct SpanTriangle {
  SpanCorner a, b, c;
  float inv_area;
  int index;
};

// The G-buffer the kernel writes into: depth, triangle and 3 barycentric floats per pixel, `width`
// pixels a row, each buffer's rows `*_step` elements apart.
struct SpanTarget {
  float* depth;
  int* triangle;
  float* bary;
  long depth_step, triangle_step, bary_step;
  int width;
};

// The pixel centres x0..x1 of rows y0..y1 (inside the buffer).
struct SpanBox {
  int x0, x1, y0, y1;
};

// Draws the triangle over the box: where all three edge functions are >= 0 and the depth is
// smaller than the buffer holds, writes depth, triangle index and barycentric coordinates (ties
// keep what is there, gbuffer.h's depth convention).
using DrawSpanFunction = void(const SpanTriangle& t, const SpanBox& box, const SpanTarget& target);
using DrawSpan = DrawSpanFunction*;

namespace simd_baseline {
DrawSpanFunction draw_span;
}
namespace simd_avx2 {
DrawSpanFunction draw_span;
}
inline constexpr DrawSpan draw_span_baseline = &simd_baseline::draw_span;
inline constexpr DrawSpan draw_span_avx2 = &simd_avx2::draw_span;

// The version for the level kernels run at (widest_supported(), core/cpu_features.h).
DrawSpan draw_span();

}  // namespace facecap::blend::render::detail
