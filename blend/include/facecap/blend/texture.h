#pragma once
// Texture blending on the normalised textures (r_n the neutral, r_i base face i, R_i its weight):
//   rgb       r = (sum_i R_i r_i + (1 - R_MAX) r_n) / (sum_i R_i + (1 - R_MAX)), R_MAX the largest weight
//   diff      r = r_n + sum_i R_i (r_i - r_n), saturated to [0, 255]
//   emphasis  a pixel of face i whose luminance differs from the neutral's by more than
//             `emphasis_threshold` is a wrinkle pixel of face i; elsewhere face i counts as the
//             neutral (r_i := r_n), and the rgb rule is applied to the result, so that pixels no
//             face wrinkles stay exactly the neutral's
//   wrinkle   wrinkle templates along the polylines of wrinkles.json (wrinkle.h)
// Luminance is BT.601 (0.299 R + 0.587 G + 0.114 B) rounded to whole levels, as
// cv::cvtColor(COLOR_BGR2GRAY) computes it.
//
// The rules run row by row on all cores (cv::parallel_for_), with OpenCV's universal intrinsics
// over the bytes of a row, and skip targets whose weight is zero: with all weights zero the result
// is the neutral exactly.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

namespace facecap::blend {

struct Model;

enum class TextureMethod { rgb, diff, emphasis, wrinkle };

std::string_view to_string(TextureMethod method) noexcept;
std::optional<TextureMethod> parse_texture_method(std::string_view name);

struct TextureBlendOptions {
  TextureMethod method = TextureMethod::diff;
  double emphasis_threshold = 8.0;  // luminance levels (of 255) that make a wrinkle pixel
  double strip_width_px = 10.0;     // wrinkle: width of a strip across its axis
  double feather = 0.5;             // wrinkle: fraction of the half width over which alpha falls to 0
                                    // (0 pastes with hard edges, kept to show what feathering buys)
  // Empty `error` and true when usable; otherwise what is wrong.
  bool IsValid(std::string* error) const;
};

struct TextureBlendSummary {
  TextureMethod method = TextureMethod::diff;
  int width = 0, height = 0;
  int active_targets = 0;       // targets with a non-zero weight
  int wrinkle_regions = 0;      // wrinkle: regions pasted
  double seconds = 0;
  std::string report() const;   // one line
};

// rgb, diff or emphasis over explicit textures: `faces[i]` has weight `weights[i]`. All textures
// CV_8UC3 of one size (any channel count works for rgb and diff). `out` is (re)allocated as
// needed and must not alias an input. Throws facecap::Error: usage (invalid options, a weight
// outside [0, 1], method wrinkle), inconsistent (sizes or types differ).
void blend_texture_rule(const cv::Mat& neutral, std::span<const cv::Mat> faces, std::span<const float> weights,
                        const TextureBlendOptions& options, cv::Mat* out, TextureBlendSummary* summary = nullptr);

// Any of the four methods on a model's textures; one weight per model target.
cv::Mat blend_texture(const Model& model, std::span<const float> weights, const TextureBlendOptions& options,
                      TextureBlendSummary* summary = nullptr);

// The same into `out`, whose pixels are reused when it already has the texture's size and type:
// a video blends a texture every frame, and allocating (and faulting in) a fresh one each time
// costs a good part of the blend.
void blend_texture(const Model& model, std::span<const float> weights, const TextureBlendOptions& options, cv::Mat* out,
                   TextureBlendSummary* summary = nullptr);

}  // namespace facecap::blend
