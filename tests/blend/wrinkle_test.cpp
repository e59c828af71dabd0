// The wrinkle rule where the targets' axes disagree, and what its feathering buys. On the virtual
// rig's ground-truth model every wrinkle lies on the same texels in every face (the subject draws it
// at fixed points of the skin; truth_model_test.cpp checks the rule there), and the targets change
// nothing but their wrinkles and eyes near the strips. So two models are derived from it here, each
// giving the rule what the truth model lacks: one whose targets are each moved by their own whole-pixel
// offset (texture and polylines alike, as if each had been fused a few pixels off), so that a region's
// axes differ between targets and the weight-interpolated axis lies between them; and one whose
// targets are flushed all over, a colour change that a strip pasted with hard edges shows.
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <opencv2/imgproc.hpp>

#include "facecap/blend/model.h"
#include "facecap/blend/texture.h"
#include "facecap/blend/wrinkle.h"
#include "blend_checks.h"
#include "test_support.h"
#include "truth_model_cache.h"

namespace facecap::blend {
namespace {

// 512 px, as in truth_model_test.cpp: the subject's lines (1.6 px/mm here) stay a few pixels apart.
constexpr int kTextureSize = 512;

const Model& truth() { return test::cached_truth_model(kTextureSize, /*with_visemes=*/false); }

using Weights = std::vector<std::pair<std::string, float>>;

// Mixtures of base faces that wrinkle the same regions (forehead, crow's feet, nasolabial folds,
// nose bridge and glabella), and one face at full weight.
const std::vector<Weights> kCases = {
    {{"brow_raise", 0.6f}, {"eyes_wide", 0.4f}},
    {{"brow_raise", 1.0f}},
    {{"eyes_close", 0.5f}, {"cheek_raise", 0.5f}},
    {{"cheek_raise", 0.7f}, {"upper_lip_raise", 0.3f}, {"mouth_stretch", 0.5f}},
    {{"nose_wrinkle", 0.8f}, {"brow_knit", 0.6f}},
};

std::vector<float> weights_of(const Model& model, const Weights& c) {
  std::vector<float> w(model.targets.size(), 0.0f);
  for (const auto& [name, value] : c) w[static_cast<std::size_t>(model.find(name))] = value;
  return w;
}

std::vector<std::vector<float>> case_weights() {
  std::vector<std::vector<float>> out;
  for (const Weights& c : kCases) out.push_back(weights_of(truth(), c));
  return out;
}

// Each base face's offset in texture pixels: different directions and sizes (up to 6 px, ~4 mm), so
// that the cases' weights put each interpolated axis between its targets' axes.
const std::map<std::string, cv::Point> kOffsets = {
    {"nose_wrinkle", {3, -2}},        {"brow_knit", {-4, 2}},   {"eyes_wide", {2, 4}},
    {"brow_raise", {0, -6}},          {"mouth_open_wide", {-3, 3}}, {"eyes_close", {5, 1}},
    {"cheek_raise", {-3, -4}},        {"upper_lip_raise", {4, -3}}, {"lower_lip_depress", {0, 3}},
    {"mouth_corner_depress", {-2, -2}}, {"mouth_stretch", {6, 2}},
};

// The truth model with every target's texture and polylines moved by its offset. Whole pixels keep
// each target's strip, resampled along its own axis, exactly the texels it was before the move.
Model with_targets_moved(const Model& truth) {
  Model moved = truth;
  for (Face& face : moved.targets) {
    const cv::Point o = kOffsets.at(face.name);
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, o.x, 0, 1, o.y);
    cv::Mat texture;  // a new buffer: the copy's texture still shares the cached model's pixels
    cv::warpAffine(face.texture, texture, shift, face.texture.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
    face.texture = texture;
    for (WrinkleRegion& region : moved.wrinkles.regions) {
      const auto it = region.targets.find(face.name);
      if (it == region.targets.end()) continue;
      for (cv::Point2f& p : it->second) p += cv::Point2f(o);
    }
  }
  return moved;
}

// The same model with no wrinkles at all: every target's texture the neutral's, moved likewise. Its
// strips carry the skin that the moved model's strips carry (the neutral's under the unmoved axes)
// to the same interpolated axes, so the difference of the two blends is what the targets add there.
Model wrinkle_free_moved(const Model& truth) {
  Model blank = truth;
  for (Face& face : blank.targets) face.texture = truth.neutral.texture;
  return with_targets_moved(blank);
}

// Each wrinkle's dark ridge lies on the weight-interpolated polyline of the moved targets, within
// 1 px (the bound of docs/accuracy.md), and at least half as dark as the diff rule makes it where the truth
// model's targets draw it (the template is resampled twice, bilinearly, which flattens a ~1 px
// groove a little). The ridge is looked for in the blend against the wrinkle-free blend, not
// against the neutral: a moved strip carries skin from a few pixels away, and next to an eye corner
// or the side of the nose that skin alone is a dark edge that is no wrinkle. The stations left out
// are those truth_model_test.cpp leaves out, for its reasons (the lower lids' lines, which the eyes'
// repainting shifts; stations within 4 px of another axis, where two grooves overlap; and stations
// the blend barely darkens), and those where the targets darken the skin beside the line too.
TEST(WrinkleRule, EachWrinkleLandsOnTheInterpolatedPolyline) {
  const Model& model = truth();
  const Model moved = with_targets_moved(model), blank = wrinkle_free_moved(model);
  const cv::Mat yn = test::luminance_image(model.neutral.texture);
  std::vector<cv::Mat> yt;
  for (const Face& f : model.targets) yt.push_back(test::luminance_image(f.texture));
  TextureBlendOptions o;
  o.method = TextureMethod::wrinkle;
  int checked = 0;
  double worst = 0, apart = 0;
  for (const Weights& c : kCases) {
    const std::vector<float> w = weights_of(model, c);
    const cv::Mat y = test::luminance_image(blend_texture(moved, w, o));
    const cv::Mat y_skin = test::luminance_image(blend_texture(blank, w, o));
    std::vector<Polyline> axes, rest_axes;
    for (std::size_t a = 0; a < moved.wrinkles.regions.size(); ++a) {
      axes.push_back(test::weighted_axis(moved, moved.wrinkles.regions[a], w));
      rest_axes.push_back(test::weighted_axis(model, model.wrinkles.regions[a], w));
    }
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const std::string& name = moved.wrinkles.regions[a].name;
      if (axes[a].empty() || name.rfind("lower_lid", 0) == 0) continue;
      const auto stations = test::axis_stations(axes[a], 7, 0.25f, 0.75f);
      const auto rest_stations = test::axis_stations(rest_axes[a], 7, 0.25f, 0.75f);
      for (std::size_t k = 0; k < stations.size(); ++k) {
        const auto& [p, n] = stations[k];
        bool crowded = false;
        for (std::size_t b = 0; b < axes.size(); ++b)
          if (b != a && !axes[b].empty() && test::distance_to_polyline(p, axes[b]) < 4.0) crowded = true;
        if (crowded) continue;
        // The diff rule's darkening where the unmoved targets draw this point of the wrinkle.
        const auto darkening = [&](cv::Point2f at) {
          double sum = 0;
          for (std::size_t i = 0; i < w.size(); ++i)
            if (w[i] > 0) sum += w[i] * (test::sample_at(yt[i], at) - test::sample_at(yn, at));
          return sum;
        };
        const cv::Point2f q = rest_stations[k].first;
        const double expected = darkening(q);
        if (expected > -6.0) continue;
        // A groove alone is less than a third as dark 2 px beside its axis; where the targets darken
        // the skin there by half the axis's darkening or more (the closing or narrowing eye beside the
        // first crow's-foot lines), the darkening has a flat floor and no ridge to locate.
        if (std::min(darkening(q + 2 * n), darkening(q - 2 * n)) < 0.5 * expected) continue;
        float depth = 0;
        const float offset = test::ridge_offset(y, y_skin, p, n, 2.0f, &depth);
        EXPECT_LE(std::abs(offset), 1.0f) << name << " under " << c[0].first << " at (" << p.x << ", " << p.y << ")";
        EXPECT_LT(depth, 0.5 * expected) << name << " under " << c[0].first;
        worst = std::max(worst, static_cast<double>(std::abs(offset)));
        apart += std::abs((p - q).dot(n));
        ++checked;
      }
    }
  }
  std::cout << "wrinkle ridges: " << checked << " stations, worst offset " << worst << " px; the interpolated axes lie "
            << apart / std::max(checked, 1) << " px across from the unmoved ones on average\n";
  EXPECT_GE(checked, 100);
  // The check tells the interpolated axis from the unmoved one: a rule that pasted every wrinkle
  // where the truth model draws it would be off by more than the 1 px allowed.
  EXPECT_GT(apart / std::max(checked, 1), 2.0);
}

// A flush the subject does not draw: every target warmer all over by these levels (BGR), about 5.6
// levels of luminance. Its size balances the two checks below: the measure sees the hard edge's
// step whole and the feathered edge's ramp at about a third of it, both against the skin's own
// gradient (with 9 red levels the hard edge is 1 % above the skin, with 12 the feathered one 2 %
// below it).
const cv::Scalar kFlush(2, 4, 10);

Model with_targets_flushed(const Model& truth) {
  Model flushed = truth;
  for (Face& face : flushed.targets) face.texture = face.texture + kFlush;  // a new, saturated buffer
  return flushed;
}

// The seam measure of blend_checks.h on the flushed targets: a strip keeps the flush inside and the
// neutral's colour outside, so its edge steps. Feathered, the step is spread over the strip's outer
// 2.5 px and the edge shows no more gradient than the skin next to it; pasted with hard edges, the
// same measure sees it. Stations are those of truth_model_test.cpp's seam test (isolated from other
// wrinkles, the skin next to the strip changed by no more than the flush and 2 levels).
TEST(WrinkleRule, LeavesNoSeamAtTheStripEdges) {
  const Model flushed = with_targets_flushed(truth());
  const double isolation = TextureBlendOptions{}.strip_width_px / 2 + 4 + 3;
  const double flush_luminance = 0.114 * kFlush[0] + 0.587 * kFlush[1] + 0.299 * kFlush[2];
  const double skin_change = flush_luminance + 2.0;
  const test::SeamFigures soft = test::seam_figures(flushed, case_weights(), TextureBlendOptions{}.feather, isolation, skin_change);
  const test::SeamFigures hard = test::seam_figures(flushed, case_weights(), 0.0, isolation, skin_change);
  std::cout << "seam: feathered edge " << soft.edge << " vs skin " << soft.skin << "; hard edge " << hard.edge << " vs skin "
            << hard.skin << " (sums of mean levels/px over the blends)\n";
  EXPECT_LE(soft.edge, soft.skin);
  // The same measure sees the seam of a strip pasted with hard edges, so it can fail.
  EXPECT_GT(hard.edge, hard.skin);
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
