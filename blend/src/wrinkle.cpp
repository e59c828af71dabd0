#include "facecap/blend/wrinkle.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "facecap/blend/model.h"
#include "facecap/blend/weights.h"
#include "facecap/core/error.h"

namespace facecap::blend {
namespace {

// Unit normals of a densely resampled polyline (central differences; one-sided at the ends).
std::vector<cv::Point2f> normals_of(const Polyline& line) {
  std::vector<cv::Point2f> out(line.size());
  for (std::size_t j = 0; j < line.size(); ++j) {
    const cv::Point2f a = line[j == 0 ? 0 : j - 1];
    const cv::Point2f b = line[j + 1 == line.size() ? j : j + 1];
    cv::Point2f t = b - a;
    const float len = std::hypot(t.x, t.y);
    t = len > 0 ? t * (1.0f / len) : cv::Point2f(1, 0);
    out[j] = cv::Point2f(-t.y, t.x);
  }
  return out;
}

// The strip around `axis` (already resampled: one point per template column) as a float template
// of (2 * half + 1) rows across by axis.size() columns along; row `half` lies on the axis.
cv::Mat sample_template(const cv::Mat& texture, const Polyline& axis, int half) {
  const std::vector<cv::Point2f> normals = normals_of(axis);
  cv::Mat map(2 * half + 1, static_cast<int>(axis.size()), CV_32FC2);
  for (int m = 0; m < map.rows; ++m) {
    const float d = static_cast<float>(m - half);
    auto* row = map.ptr<cv::Point2f>(m);
    for (int j = 0; j < map.cols; ++j) row[j] = axis[static_cast<std::size_t>(j)] + d * normals[static_cast<std::size_t>(j)];
  }
  cv::Mat sampled, out;
  cv::remap(texture, sampled, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  sampled.convertTo(out, CV_32F);
  return out;
}

// Raised-cosine fall from 1 (at `inner` and below) to 0 (at `outer` and beyond).
float falloff(float r, float inner, float outer) {
  if (r <= inner) return 1.0f;
  if (r >= outer) return 0.0f;
  return 0.5f * (1.0f + std::cos(static_cast<float>(CV_PI) * (r - inner) / (outer - inner)));
}

}  // namespace

Polyline interpolate_axis(const Polyline& neutral_axis, std::span<const WrinkleStrip> strips, int count) {
  Polyline axis = resample_polyline(neutral_axis, count);
  const Polyline base = axis;
  for (const WrinkleStrip& s : strips) {
    if (s.weight == 0.0f) continue;
    const Polyline p = resample_polyline(*s.axis, count);
    for (int j = 0; j < count; ++j) axis[static_cast<std::size_t>(j)] += s.weight * (p[static_cast<std::size_t>(j)] - base[static_cast<std::size_t>(j)]);
  }
  return axis;
}

namespace {

std::string size_text(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

// The strips with a non-zero weight, each checked against the neutral: the same size, 8-bit
// colour, and an axis with a direction. Throws facecap::Error (inconsistent, malformed).
std::vector<WrinkleStrip> active_strips(const cv::Mat& neutral, std::span<const WrinkleStrip> strips) {
  std::vector<WrinkleStrip> active;
  for (const WrinkleStrip& s : strips) {
    if (s.weight == 0.0f) continue;
    if (s.texture->size() != neutral.size() || s.texture->type() != CV_8UC3)
      throw Error(ErrorKind::inconsistent, "wrinkle strip texture",
                  "must be 8-bit colour of the neutral's size " + size_text(neutral) + ", not type " +
                      std::to_string(s.texture->type()) + " of " + size_text(*s.texture));
    if (s.axis->size() < 2)
      throw Error(ErrorKind::malformed, "wrinkle strip axis",
                  "needs at least 2 points, not " + std::to_string(s.axis->size()));
    active.push_back(s);
  }
  return active;
}

// Templates blended by the diff rule, T = T_n + sum_i R_i (T_i - T_n), in float so that only the
// final paste rounds.
cv::Mat blend_templates(const cv::Mat& neutral, const Polyline& neutral_axis, std::span<const WrinkleStrip> active,
                        int count, int half) {
  const Polyline axis_n = resample_polyline(neutral_axis, count);
  const cv::Mat t_n = sample_template(neutral, axis_n, half);
  cv::Mat blended = t_n.clone();
  for (const WrinkleStrip& s : active) {
    const cv::Mat t_i = sample_template(*s.texture, resample_polyline(*s.axis, count), half);
    cv::scaleAdd(t_i - t_n, s.weight, blended, blended);
  }
  return blended;
}

// For every pixel of `box` near `axis`: its nearest point on the axis as (s, d), s the fractional
// template column and d the signed distance across, and the squared distance (infinite where no
// segment comes within `reach`).
struct AxisField {
  cv::Mat dist2, s, d;  // CV_32F, box-sized
};

AxisField nearest_axis_points(const Polyline& axis, const cv::Rect& box, float reach) {
  AxisField f;
  f.dist2 = cv::Mat(box.size(), CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  f.s.create(box.size(), CV_32F);
  f.d.create(box.size(), CV_32F);
  for (std::size_t j = 0; j + 1 < axis.size(); ++j) {
    const cv::Point2f a = axis[j], b = axis[j + 1];
    const cv::Point2f ab = b - a;
    const float len2 = ab.dot(ab);
    const int x0 = std::max(box.x, static_cast<int>(std::floor(std::min(a.x, b.x) - reach)));
    const int x1 = std::min(box.x + box.width - 1, static_cast<int>(std::ceil(std::max(a.x, b.x) + reach)));
    const int y0 = std::max(box.y, static_cast<int>(std::floor(std::min(a.y, b.y) - reach)));
    const int y1 = std::min(box.y + box.height - 1, static_cast<int>(std::ceil(std::max(a.y, b.y) + reach)));
    for (int y = y0; y <= y1; ++y) {
      float* dist = f.dist2.ptr<float>(y - box.y);
      float* ss = f.s.ptr<float>(y - box.y);
      float* dd = f.d.ptr<float>(y - box.y);
      for (int x = x0; x <= x1; ++x) {
        const cv::Point2f ap(static_cast<float>(x) - a.x, static_cast<float>(y) - a.y);
        const float u = len2 > 0 ? std::clamp(ap.dot(ab) / len2, 0.0f, 1.0f) : 0.0f;
        const cv::Point2f r = ap - u * ab;
        const float dist2 = r.dot(r);
        const int bx = x - box.x;
        if (dist2 < dist[bx]) {
          dist[bx] = dist2;
          ss[bx] = static_cast<float>(j) + u;
          const float cross = ab.x * ap.y - ab.y * ap.x;  // > 0: on the side the normal points to
          dd[bx] = std::copysign(std::sqrt(dist2), cross);
        }
      }
    }
  }
  return f;
}

// Pastes the blended template onto `out` along the axis the field measures: alpha 1 near the
// axis falling to 0 at the strip's edge and ends (wrinkle.h), bilinear in the template.
void paste_template(const cv::Mat& blended, const AxisField& field, const cv::Rect& box, float h, int half,
                    float spacing, const TextureBlendOptions& options, cv::Mat* out) {
  const float inner = h * static_cast<float>(1.0 - options.feather);
  const int cols = blended.cols;
  const float arc = spacing * static_cast<float>(cols - 1);
  cv::parallel_for_(cv::Range(0, box.height), [&](const cv::Range& rows) {
    for (int by = rows.start; by < rows.end; ++by) {
      const float* dist = field.dist2.ptr<float>(by);
      const float* ss = field.s.ptr<float>(by);
      const float* dd = field.d.ptr<float>(by);
      auto* dst = out->ptr<cv::Vec3b>(box.y + by) + box.x;
      for (int bx = 0; bx < box.width; ++bx) {
        if (!(dist[bx] < h * h)) continue;
        const float along = ss[bx] * spacing;  // pixels of arc from the start
        const float alpha = falloff(std::abs(dd[bx]), inner, h) *
                            (options.feather > 0 ? falloff(h - std::min(along, arc - along), 0.0f, h) : (along > 0 && along < arc ? 1.0f : 0.0f));
        if (alpha <= 0) continue;
        // Bilinear look-up in the blended template at (column s, row d + half).
        const float fx = std::clamp(ss[bx], 0.0f, static_cast<float>(cols - 1));
        const float fy = std::clamp(dd[bx] + static_cast<float>(half), 0.0f, static_cast<float>(2 * half));
        const int ix = std::min(static_cast<int>(fx), cols - 2), iy = std::min(static_cast<int>(fy), 2 * half - 1);
        const float wx = fx - static_cast<float>(ix), wy = fy - static_cast<float>(iy);
        const auto* r0 = blended.ptr<cv::Vec3f>(iy) + ix;
        const auto* r1 = blended.ptr<cv::Vec3f>(iy + 1) + ix;
        const cv::Vec3f t = (1 - wy) * ((1 - wx) * r0[0] + wx * r0[1]) + wy * ((1 - wx) * r1[0] + wx * r1[1]);
        for (int c = 0; c < 3; ++c) {
          dst[bx][c] = cv::saturate_cast<uchar>(alpha * t[c] + (1 - alpha) * static_cast<float>(dst[bx][c]));
        }
      }
    }
  });
}

}  // namespace

bool paste_wrinkle_region(const cv::Mat& neutral, const Polyline& neutral_axis, std::span<const WrinkleStrip> strips,
                          const TextureBlendOptions& options, cv::Mat* out) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "texture options", why);
  if (neutral.type() != CV_8UC3)
    throw Error(ErrorKind::inconsistent, "neutral texture", "must be 8-bit colour, not type " + std::to_string(neutral.type()));
  if (out->size() != neutral.size() || out->type() != CV_8UC3)
    throw Error(ErrorKind::inconsistent, "wrinkle output",
                "must be 8-bit colour of the neutral's size " + size_text(neutral) + ", not type " +
                    std::to_string(out->type()) + " of " + size_text(*out));
  const std::vector<WrinkleStrip> active = active_strips(neutral, strips);
  if (active.empty()) return false;
  double longest = polyline_length(neutral_axis);
  for (const WrinkleStrip& s : active) longest = std::max(longest, polyline_length(*s.axis));

  const float h = static_cast<float>(options.strip_width_px / 2);
  const int half = static_cast<int>(std::ceil(h));
  // One template column per pixel of the longest strip's arc, so no strip is undersampled.
  const int count = std::max(2, static_cast<int>(std::ceil(longest)) + 1);
  const cv::Mat blended = blend_templates(neutral, neutral_axis, active, count, half);
  const Polyline axis = interpolate_axis(neutral_axis, active, count);
  const float spacing = static_cast<float>(polyline_length(axis) / (count - 1));

  cv::Rect box = cv::boundingRect(axis);
  box.x -= half + 2;
  box.y -= half + 2;
  box.width += 2 * half + 4;
  box.height += 2 * half + 4;
  box &= cv::Rect(0, 0, neutral.cols, neutral.rows);
  if (box.empty()) return false;
  const AxisField field = nearest_axis_points(axis, box, h + 1.0f);
  paste_template(blended, field, box, h, half, spacing, options, out);
  return true;
}

void blend_wrinkles(const Model& model, std::span<const float> weights, const TextureBlendOptions& options, cv::Mat* out,
                    TextureBlendSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "texture options", why);
  check_weights(weights, model.targets.size());
  model.neutral.texture.copyTo(*out);
  int pasted = 0, active = 0;
  for (float w : weights) active += w != 0.0f;
  for (const WrinkleRegion& region : model.wrinkles.regions) {
    std::vector<WrinkleStrip> strips;
    for (const auto& [name, line] : region.targets) {
      const int i = model.find(name);
      if (i < 0 || weights[static_cast<std::size_t>(i)] == 0.0f) continue;
      strips.push_back({&model.targets[static_cast<std::size_t>(i)].texture, &line, weights[static_cast<std::size_t>(i)]});
    }
    pasted += paste_wrinkle_region(model.neutral.texture, region.neutral, strips, options, out);
  }
  if (summary) {
    summary->method = TextureMethod::wrinkle;
    summary->width = out->cols;
    summary->height = out->rows;
    summary->active_targets = active;
    summary->wrinkle_regions = pasted;
    summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
}

}  // namespace facecap::blend
