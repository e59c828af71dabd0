#pragma once
// The wrinkle rule. For each region of wrinkles.json, each target's polyline is the axis of a
// strip `strip_width_px` wide; the strip is resampled along and across its axis into a template
// (one sample per pixel of arc length along, one per pixel across, bilinear, cv::remap); the
// templates are blended by the diff rule, T = T_n + sum_i R_i (T_i - T_n); the axis is
// interpolated by the same weights, A = A_n + sum_i R_i (A_i - A_n), point by point at equal
// fractions of arc length; and the blended template is pasted onto the neutral texture along A
// with alpha 1 near the axis falling to 0 at the strip's edge (raised cosine over the outer
// `feather` fraction of the half width, and likewise over the last half width at each end), so the
// strip's edges do not show. The rest of the face stays the neutral's.

#include <span>

#include <opencv2/core.hpp>

#include "facecap/blend/texture.h"
#include "facecap/blend/wrinkles.h"

namespace facecap::blend {

struct Model;

// One target's contribution to a region.
struct WrinkleStrip {
  const cv::Mat* texture;  // CV_8UC3, the neutral's size (not owned)
  const Polyline* axis;    // the target's polyline for the region (not owned)
  float weight;            // R_i in (0, 1]
};

// Pastes one region's blended strip onto `out` (CV_8UC3, the neutral's size, already holding the
// neutral or earlier regions). Strips with weight 0 are skipped. Returns false when nothing was
// pasted (no strip with a non-zero weight, or the strip lies outside the texture). Throws
// facecap::Error: usage (invalid options), inconsistent (a neutral, output or weighted strip texture
// that is not 8-bit colour of the neutral's size), malformed (a weighted strip's axis of fewer than
// 2 points).
bool paste_wrinkle_region(const cv::Mat& neutral, const Polyline& neutral_axis, std::span<const WrinkleStrip> strips,
                          const TextureBlendOptions& options, cv::Mat* out);

// The wrinkle rule over a whole model: `out` starts as the neutral texture and every region with
// a weighted target is pasted in wrinkles.json's order. Throws facecap::Error: usage (invalid
// options or weights), and what paste_wrinkle_region throws for the model's textures and polylines.
void blend_wrinkles(const Model& model, std::span<const float> weights, const TextureBlendOptions& options, cv::Mat* out,
                    TextureBlendSummary* summary = nullptr);

// The axis the wrinkle rule pastes along for a region: `count` points at equal fractions of arc
// length, A = A_n + sum_i R_i (A_i - A_n). Exposed so that tests and previews can draw it.
Polyline interpolate_axis(const Polyline& neutral_axis, std::span<const WrinkleStrip> strips, int count);

}  // namespace facecap::blend
