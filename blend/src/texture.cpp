#include "facecap/blend/texture.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "facecap/blend/model.h"
#include "facecap/blend/weights.h"
#include "facecap/blend/wrinkle.h"
#include "facecap/core/error.h"
#include "texture_kernel.h"

namespace facecap::blend {
namespace {

using detail::Term;

void check_textures(const cv::Mat& neutral, std::span<const cv::Mat> faces, std::span<const float> weights) {
  if (neutral.empty() || neutral.depth() != CV_8U) throw Error(ErrorKind::inconsistent, "neutral texture", "must be a non-empty 8-bit image");
  if (faces.size() != weights.size()) {
    throw Error(ErrorKind::usage, "weights", std::to_string(weights.size()) + " weights for " + std::to_string(faces.size()) + " textures");
  }
  check_weights(weights, faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    if (weights[i] == 0.0f) continue;
    if (faces[i].size() != neutral.size() || faces[i].type() != neutral.type()) {
      throw Error(ErrorKind::inconsistent, "texture " + std::to_string(i),
                  "is " + std::to_string(faces[i].cols) + "x" + std::to_string(faces[i].rows) + " of type " + std::to_string(faces[i].type()) +
                      ", the neutral's is " + std::to_string(neutral.cols) + "x" + std::to_string(neutral.rows) + " of type " +
                      std::to_string(neutral.type()));
    }
  }
}

}  // namespace

std::string_view to_string(TextureMethod method) noexcept {
  switch (method) {
    case TextureMethod::rgb: return "rgb";
    case TextureMethod::diff: return "diff";
    case TextureMethod::emphasis: return "emphasis";
    case TextureMethod::wrinkle: return "wrinkle";
  }
  return "diff";
}

std::optional<TextureMethod> parse_texture_method(std::string_view name) {
  for (TextureMethod m : {TextureMethod::rgb, TextureMethod::diff, TextureMethod::emphasis, TextureMethod::wrinkle})
    if (to_string(m) == name) return m;
  return std::nullopt;
}

bool TextureBlendOptions::IsValid(std::string* error) const {
  std::string why;
  if (!(emphasis_threshold >= 0 && emphasis_threshold <= 255)) why = "emphasis_threshold must be in [0, 255] luminance levels";
  else if (!(strip_width_px >= 2 && strip_width_px <= 256)) why = "strip_width_px must be in [2, 256] pixels";
  else if (!(feather >= 0 && feather <= 1)) why = "feather must be in [0, 1]";
  if (error) *error = why;
  return why.empty();
}

std::string TextureBlendSummary::report() const {
  std::ostringstream out;
  out << to_string(method) << " blend of " << width << "x" << height << " with " << active_targets << " non-zero weight(s)";
  if (method == TextureMethod::wrinkle) out << ", " << wrinkle_regions << " wrinkle region(s) pasted";
  out << " in " << seconds * 1e3 << " ms";
  return out.str();
}

void blend_texture_rule(const cv::Mat& neutral, std::span<const cv::Mat> faces, std::span<const float> weights,
                        const TextureBlendOptions& options, cv::Mat* out, TextureBlendSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "texture options", why);
  if (options.method == TextureMethod::wrinkle) throw Error(ErrorKind::usage, "--method", "wrinkle needs a model's wrinkle regions");
  check_textures(neutral, faces, weights);
  const bool emphasis = options.method == TextureMethod::emphasis;
  if (emphasis && neutral.channels() != 3) throw Error(ErrorKind::inconsistent, "neutral texture", "emphasis needs 3-channel textures");

  // The active terms and their coefficients: every rule is r_n's coefficient c0 plus one per face.
  std::vector<int> active;
  float sum = 0, rmax = 0;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    if (weights[i] == 0.0f) continue;
    active.push_back(static_cast<int>(i));
    sum += weights[i];
    rmax = std::max(rmax, weights[i]);
  }
  std::vector<float> coef(active.size());
  float c0 = 1.0f;
  if (options.method == TextureMethod::diff) {
    for (std::size_t k = 0; k < active.size(); ++k) coef[k] = weights[static_cast<std::size_t>(active[k])];
    c0 = 1.0f - sum;
  } else {
    // rgb (and emphasis, which is rgb over substituted faces): a convex combination.
    const float denom = sum + (1.0f - rmax);
    for (std::size_t k = 0; k < active.size(); ++k) coef[k] = weights[static_cast<std::size_t>(active[k])] / denom;
    c0 = (1.0f - rmax) / denom;
  }

  // An output that shares pixels with an input would be overwritten while it is read.
  bool aliased = !out->empty() && out->datastart == neutral.datastart;
  for (const cv::Mat& f : faces) aliased = aliased || (!out->empty() && out->datastart == f.datastart);
  if (aliased) out->release();
  out->create(neutral.size(), neutral.type());
  if (active.empty()) {
    neutral.copyTo(*out);
  } else {
    const int len = neutral.cols * neutral.channels();
    const float threshold = static_cast<float>(options.emphasis_threshold);
    // Stripes of rows: large enough to amortise the per-stripe set-up, small enough to balance.
    const int rows_per_stripe = 16;
    const int stripes = (neutral.rows + rows_per_stripe - 1) / rows_per_stripe;
    const detail::WeightedSumRow weighted_sum_row = detail::weighted_sum_row();
    cv::parallel_for_(cv::Range(0, stripes), [&](const cv::Range& range) {
      std::vector<Term> terms(active.size());
      std::vector<cv::Mat> masks(emphasis ? active.size() : 0);
      cv::Mat gray_n, gray_i, diff, mask1;
      for (int s = range.start; s < range.end; ++s) {
        const int y0 = s * rows_per_stripe, y1 = std::min(neutral.rows, y0 + rows_per_stripe);
        if (emphasis) {
          // Wrinkle pixels of each face over these rows, widened to one mask byte per channel.
          cv::cvtColor(neutral.rowRange(y0, y1), gray_n, cv::COLOR_BGR2GRAY);
          for (std::size_t k = 0; k < active.size(); ++k) {
            cv::cvtColor(faces[static_cast<std::size_t>(active[k])].rowRange(y0, y1), gray_i, cv::COLOR_BGR2GRAY);
            cv::absdiff(gray_i, gray_n, diff);
            cv::compare(diff, threshold, mask1, cv::CMP_GT);
            cv::cvtColor(mask1, masks[k], cv::COLOR_GRAY2BGR);
          }
        }
        for (int y = y0; y < y1; ++y) {
          for (std::size_t k = 0; k < active.size(); ++k) {
            terms[k] = {faces[static_cast<std::size_t>(active[k])].ptr<uchar>(y), coef[k], emphasis ? masks[k].ptr<uchar>(y - y0) : nullptr};
          }
          weighted_sum_row(neutral.ptr<uchar>(y), c0, terms.data(), static_cast<int>(terms.size()), out->ptr<uchar>(y), len);
        }
      }
    });
  }
  if (summary) {
    summary->method = options.method;
    summary->width = neutral.cols;
    summary->height = neutral.rows;
    summary->active_targets = static_cast<int>(active.size());
    summary->wrinkle_regions = 0;
    summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
}

cv::Mat blend_texture(const Model& model, std::span<const float> weights, const TextureBlendOptions& options, TextureBlendSummary* summary) {
  cv::Mat out;
  blend_texture(model, weights, options, &out, summary);
  return out;
}

void blend_texture(const Model& model, std::span<const float> weights, const TextureBlendOptions& options, cv::Mat* out,
                   TextureBlendSummary* summary) {
  check_weights(weights, model.targets.size());
  if (options.method == TextureMethod::wrinkle) {
    blend_wrinkles(model, weights, options, out, summary);
    return;
  }
  std::vector<cv::Mat> faces;
  faces.reserve(model.targets.size());
  for (const Face& f : model.targets) faces.push_back(f.texture);  // headers only, no pixel copy
  blend_texture_rule(model.neutral.texture, faces, weights, options, out, summary);
}

}  // namespace facecap::blend
