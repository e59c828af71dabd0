// The wrinkle rule on the head-scan model, whose wrinkles were painted along known polylines at
// known, different positions per target (head_model.h): a blend must put each wrinkle on the
// weight-interpolated polyline (within 1 px, the bound) and leave no seam at the strip's
// edges.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "facecap/blend/model.h"
#include "facecap/blend/texture.h"
#include "facecap/blend/wrinkle.h"
#include "head_model.h"

namespace facecap::blend {
namespace {

const Model& head() {
  static const Model model = test::make_head_model({.texture_size = 1024, .with_visemes = false});
  return model;
}

cv::Mat luminance(const cv::Mat& bgr) {
  cv::Mat f, y;
  bgr.convertTo(f, CV_32F);
  cv::cvtColor(f, y, cv::COLOR_BGR2GRAY);
  return y;
}

float sample(const cv::Mat& img, cv::Point2f p) {
  cv::Mat patch;
  cv::getRectSubPix(img, {1, 1}, p, patch, CV_32F);
  return patch.at<float>(0, 0);
}

struct Case {
  std::vector<std::pair<std::string, float>> weights;
};

const std::vector<Case> kCases = {
    {{{"brow_raise", 0.5f}}},
    {{{"brow_raise", 1.0f}}},
    {{{"brow_raise", 0.6f}, {"eyes_wide", 0.4f}}},
    {{{"cheek_raise", 0.7f}, {"mouth_stretch", 0.3f}, {"upper_lip_raise", 0.5f}}},
    {{{"eyes_close", 0.8f}, {"brow_knit", 0.45f}, {"nose_wrinkle", 0.9f}}},
    {{{"mouth_corner_depress", 0.5f}, {"lower_lip_depress", 0.5f}}},
};

std::vector<float> weights_of(const Model& model, const Case& c) {
  std::vector<float> w(model.targets.size(), 0.0f);
  for (const auto& [name, value] : c.weights) w[static_cast<std::size_t>(model.find(name))] = value;
  return w;
}

// The ground-truth axis of a region under weights: the painted polylines interpolated vertex by
// vertex (they are similar shapes, so this is also the arc-length interpolation). Empty when no
// weighted target wrinkles the region.
Polyline truth_axis(const Model& model, const WrinkleRegion& r, const std::vector<float>& w) {
  Polyline axis = r.neutral;
  bool any = false;
  for (const auto& [name, line] : r.targets) {
    const float weight = w[static_cast<std::size_t>(model.find(name))];
    if (weight == 0) continue;
    any = true;
    for (std::size_t k = 0; k < axis.size(); ++k) axis[k] += weight * (line[k] - r.neutral[k]);
  }
  return any ? axis : Polyline{};
}

// Samples along the middle of an axis with the unit normal there.
std::vector<std::pair<cv::Point2f, cv::Point2f>> stations(const Polyline& axis, int count, float from, float to) {
  const Polyline dense = resample_polyline(axis, 201);
  std::vector<std::pair<cv::Point2f, cv::Point2f>> out;
  for (int k = 0; k < count; ++k) {
    const int j = static_cast<int>(std::lround((from + (to - from) * k / (count - 1)) * 200));
    cv::Point2f t = dense[static_cast<std::size_t>(j + 1)] - dense[static_cast<std::size_t>(j - 1)];
    t *= 1.0f / std::hypot(t.x, t.y);
    out.emplace_back(dense[static_cast<std::size_t>(j)], cv::Point2f(-t.y, t.x));
  }
  return out;
}

TEST(WrinkleRule, EachWrinkleLandsOnTheInterpolatedPolyline) {
  const Model& model = head();
  const cv::Mat yn = luminance(model.neutral.texture);
  TextureBlendOptions o;
  o.method = TextureMethod::wrinkle;
  int checked = 0;
  for (const Case& c : kCases) {
    const std::vector<float> w = weights_of(model, c);
    const cv::Mat y = luminance(blend_texture(model, w, o));
    for (const WrinkleRegion& r : model.wrinkles.regions) {
      const Polyline axis = truth_axis(model, r, w);
      if (axis.empty()) continue;
      double worst = 0, shallowest = -std::numeric_limits<double>::infinity();
      for (const auto& [p, n] : stations(axis, 9, 0.25f, 0.75f)) {
        // The darkest point of (blend - neutral) across the axis, refined by a parabola.
        std::vector<float> profile;
        for (float d = -6; d <= 6.001f; d += 0.25f) profile.push_back(sample(y, p + d * n) - sample(yn, p + d * n));
        const auto it = std::min_element(profile.begin(), profile.end());
        const int i = static_cast<int>(it - profile.begin());
        float offset = -6 + 0.25f * static_cast<float>(i);
        if (i > 0 && i + 1 < static_cast<int>(profile.size())) {
          const float a = profile[static_cast<std::size_t>(i - 1)], b = *it, cc = profile[static_cast<std::size_t>(i + 1)];
          if (a + cc - 2 * b > 0) offset += 0.25f * 0.5f * (a - cc) / (a + cc - 2 * b);
        }
        worst = std::max(worst, static_cast<double>(std::abs(offset)));
        shallowest = std::max(shallowest, static_cast<double>(*it));
        ++checked;
      }
      EXPECT_LE(worst, 1.0) << r.name << " with " << c.weights[0].first;
      // The wrinkle is really there: at least a third of the painted depth darker than the neutral
      // (the smallest total weight in these cases is 0.5).
      EXPECT_LT(shallowest, -test::kWrinkleDepth / 3) << r.name << " with " << c.weights[0].first;
    }
  }
  EXPECT_GE(checked, 9 * 10);
}

// Mean |d luminance / d across| at distance d from the axis (both sides, 25 stations).
double gradient_at(const cv::Mat& y, const Polyline& axis, float d) {
  double sum = 0;
  int n = 0;
  for (const auto& [p, nrm] : stations(axis, 25, 0.2f, 0.8f)) {
    for (float side : {-1.0f, 1.0f}) {
      const cv::Point2f q = p + side * d * nrm;
      sum += std::abs(sample(y, q + 0.5f * nrm) - sample(y, q - 0.5f * nrm));
      ++n;
    }
  }
  return sum / n;
}

struct SeamFigures {
  double edge = 0, skin = 0;
};

SeamFigures seam_figures(double feather) {
  const Model& model = head();
  TextureBlendOptions o;
  o.method = TextureMethod::wrinkle;
  o.feather = feather;
  const float h = static_cast<float>(o.strip_width_px / 2);
  SeamFigures f;
  std::vector<double> profile(static_cast<std::size_t>(2 * (h + 4)) + 1, 0.0);
  for (const Case& c : kCases) {
    const std::vector<float> w = weights_of(model, c);
    const cv::Mat y = luminance(blend_texture(model, w, o));
    for (const WrinkleRegion& r : model.wrinkles.regions) {
      const Polyline axis = truth_axis(model, r, w);
      if (axis.empty()) continue;
      for (float d = 0; d <= h + 4.0f; d += 0.5f) profile[static_cast<std::size_t>(2 * d)] += gradient_at(y, axis, d);
    }
  }
  // The largest mean gradient across the edge (h - 1 to h + 1: where alpha reaches 0) against
  // the largest in the neighbouring skin just outside (h + 1.5 to h + 4, where the blend is the
  // neutral's own skin); inside h - 1 the painted wrinkle's own slopes dominate.
  for (float d = h - 1.0f; d <= h + 1.0f; d += 0.5f) f.edge = std::max(f.edge, profile[static_cast<std::size_t>(2 * d)]);
  for (float d = h + 1.5f; d <= h + 4.0f; d += 0.5f) f.skin = std::max(f.skin, profile[static_cast<std::size_t>(2 * d)]);
  return f;
}

TEST(WrinkleRule, LeavesNoSeamAtTheStripEdges) {
  const SeamFigures soft = seam_figures(TextureBlendOptions{}.feather);
  const SeamFigures hard = seam_figures(0.0);
  std::cout << "seam: feathered edge " << soft.edge << " vs skin " << soft.skin << "; hard edge " << hard.edge << " vs skin "
            << hard.skin << " (sums of mean levels/px over the blends)\n";
  EXPECT_LE(soft.edge, soft.skin);
  // The same measure sees the seam of a strip pasted with hard edges, so it can fail.
  EXPECT_GT(hard.edge, hard.skin);
}

TEST(WrinkleRule, ZeroWeightsGiveTheNeutralExactly) {
  const Model& model = head();
  TextureBlendOptions o;
  o.method = TextureMethod::wrinkle;
  const cv::Mat out = blend_texture(model, std::vector<float>(model.targets.size(), 0.0f), o);
  EXPECT_EQ(cv::norm(out, model.neutral.texture, cv::NORM_INF), 0.0);
}

// Away from every strip the face stays the neutral's.
TEST(WrinkleRule, TheRestOfTheFaceStaysTheNeutrals) {
  const Model& model = head();
  TextureBlendOptions o;
  o.method = TextureMethod::wrinkle;
  std::vector<float> w(model.targets.size(), 1.0f);
  const cv::Mat out = blend_texture(model, w, o);
  cv::Mat near(out.size(), CV_8U, cv::Scalar(0));
  for (const WrinkleRegion& r : model.wrinkles.regions) {
    const Polyline axis = truth_axis(model, r, w);
    std::vector<cv::Point> pts;
    for (const auto& p : axis) pts.emplace_back(cvRound(p.x), cvRound(p.y));
    cv::polylines(near, pts, false, cv::Scalar(255), 2 * static_cast<int>(o.strip_width_px / 2) + 5);
  }
  cv::Mat diff;
  cv::absdiff(out, model.neutral.texture, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  diff.setTo(0, near);
  EXPECT_EQ(cv::countNonZero(diff), 0);
  cv::Mat inside;
  cv::absdiff(out, model.neutral.texture, inside);
  EXPECT_GT(cv::norm(inside, cv::NORM_INF), 50.0);  // and the strips did change
}

}  // namespace
}  // namespace facecap::blend
