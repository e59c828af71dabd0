// The wrinkle rule on the head-scan model, whose wrinkles were painted along known polylines at
// known, different positions per target (head_model.h): a blend must put each wrinkle on the
// weight-interpolated polyline (within 1 px, the bound) and leave no seam at the strip's
// edges.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "facecap/blend/model.h"
#include "facecap/blend/texture.h"
#include "facecap/blend/wrinkle.h"
#include "blend_checks.h"
#include "head_model.h"
#include "test_support.h"

namespace facecap::blend {
namespace {

const Model& head() {
  static const Model model = test::make_head_model({.texture_size = 1024, .with_visemes = false});
  return model;
}

using test::luminance_image;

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

// The ground-truth axis under weights: the painted polylines interpolated by arc length.
Polyline truth_axis(const Model& model, const WrinkleRegion& r, const std::vector<float>& w) { return test::weighted_axis(model, r, w); }

std::vector<std::vector<float>> case_weights() {
  std::vector<std::vector<float>> out;
  for (const Case& c : kCases) out.push_back(weights_of(head(), c));
  return out;
}

TEST(WrinkleRule, EachWrinkleLandsOnTheInterpolatedPolyline) {
  const Model& model = head();
  const cv::Mat yn = luminance_image(model.neutral.texture);
  TextureBlendOptions o;
  o.method = TextureMethod::wrinkle;
  int checked = 0;
  for (const Case& c : kCases) {
    const std::vector<float> w = weights_of(model, c);
    const cv::Mat y = luminance_image(blend_texture(model, w, o));
    for (const WrinkleRegion& r : model.wrinkles.regions) {
      const Polyline axis = truth_axis(model, r, w);
      if (axis.empty()) continue;
      double worst = 0, shallowest = -std::numeric_limits<double>::infinity();
      for (const auto& [p, n] : test::axis_stations(axis, 9, 0.25f, 0.75f)) {
        // The darkest point of (blend - neutral) across the axis, refined by a parabola.
        float depth = 0;
        const float offset = test::ridge_offset(y, yn, p, n, 6.0f, &depth);
        worst = std::max(worst, static_cast<double>(std::abs(offset)));
        shallowest = std::max(shallowest, static_cast<double>(depth));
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

TEST(WrinkleRule, LeavesNoSeamAtTheStripEdges) {
  const test::SeamFigures soft = test::seam_figures(head(), case_weights(), TextureBlendOptions{}.feather);
  const test::SeamFigures hard = test::seam_figures(head(), case_weights(), 0.0);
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

// What a caller can get wrong is refused by kind (exit 3), not by an OpenCV assertion (exit 70).
TEST(WrinkleRule, RefusesTexturesAndAxesThatDoNotFit) {
  const cv::Mat neutral(64, 64, CV_8UC3, cv::Scalar(100, 100, 100));
  const cv::Mat face(64, 64, CV_8UC3, cv::Scalar(50, 50, 50));
  const Polyline axis = {{10, 32}, {54, 32}};
  const TextureBlendOptions o;
  const auto paste = [&](const cv::Mat& n, const cv::Mat& f, const Polyline& a, cv::Mat out) {
    const WrinkleStrip strip{&f, &a, 0.5f};
    return test::thrown_kind([&] { paste_wrinkle_region(n, axis, std::span(&strip, 1), o, &out); });
  };
  EXPECT_EQ(paste(neutral, face, axis, neutral.clone()), std::nullopt);
  EXPECT_EQ(paste(neutral, cv::Mat(32, 64, CV_8UC3), axis, neutral.clone()), ErrorKind::inconsistent);
  EXPECT_EQ(paste(neutral, cv::Mat(64, 64, CV_8UC1), axis, neutral.clone()), ErrorKind::inconsistent);
  EXPECT_EQ(paste(neutral, face, axis, cv::Mat(64, 32, CV_8UC3)), ErrorKind::inconsistent);
  EXPECT_EQ(paste(cv::Mat(64, 64, CV_32FC3), face, axis, neutral.clone()), ErrorKind::inconsistent);
  EXPECT_EQ(paste(neutral, face, Polyline{{10, 32}}, neutral.clone()), ErrorKind::malformed);
}

}  // namespace
}  // namespace facecap::blend
