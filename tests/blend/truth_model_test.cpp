// The blending core on the virtual rig's ground-truth model (sim/truth_model.h): the model a perfect
// fusion of a session of the virtual subject would build, with the subject's true wrinkle polylines.
// Textures at 512 px keep the test fast; the subject draws its grooves ~1 mm wide at any size.
#include <gtest/gtest.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <opencv2/imgproc.hpp>

#include "blend_checks.h"
#include "facecap/blend/model.h"
#include "facecap/blend/texture.h"
#include "facecap/blend/wrinkle.h"
#include "test_support.h"
#include "truth_model_cache.h"

namespace facecap::blend {
namespace {

constexpr int kTextureSize = 512;

const Model& truth() { return test::cached_truth_model(kTextureSize, /*with_visemes=*/false); }

using Weights = std::vector<std::pair<std::string, float>>;

// Mixtures of base faces that wrinkle the same regions (subject.cpp's expression table): forehead
// (brow_raise, eyes_wide), crow's feet and lower lids (eyes_close, cheek_raise), nasolabial folds
// (cheek_raise, upper_lip_raise, mouth_stretch, nose_wrinkle, mouth_open_wide), nose bridge and
// glabella, and one face at full weight.
const std::vector<Weights> kCases = {
    {{"brow_raise", 0.6f}, {"eyes_wide", 0.4f}},
    {{"eyes_close", 0.5f}, {"cheek_raise", 0.5f}},
    {{"cheek_raise", 0.7f}, {"upper_lip_raise", 0.3f}, {"mouth_stretch", 0.5f}},
    {{"nose_wrinkle", 0.8f}, {"brow_knit", 0.6f}, {"mouth_open_wide", 0.5f}},
    {{"brow_raise", 1.0f}},
};

std::vector<float> weights_of(const Model& model, const Weights& c) {
  std::vector<float> w(model.targets.size(), 0.0f);
  for (const auto& [name, value] : c) w[static_cast<std::size_t>(model.find(name))] = value;
  return w;
}

std::string label(const Weights& c) {
  std::string s;
  for (const auto& [name, value] : c) s += (s.empty() ? "" : " + ") + name + " " + std::to_string(value).substr(0, 4);
  return s;
}

// The true axis of a region under weights: the subject's polylines interpolated by the weights at
// equal fractions of arc length.
Polyline truth_axis(const Model& model, const WrinkleRegion& r, const std::vector<float>& w) { return test::weighted_axis(model, r, w); }

std::vector<std::vector<float>> case_weights() {
  std::vector<std::vector<float>> out;
  for (const Weights& c : kCases) out.push_back(weights_of(truth(), c));
  return out;
}

TEST(TruthModel, IsAConsistentModelDirectory) {
  const Model& model = truth();
  ASSERT_EQ(model.targets.size(), 11u);
  EXPECT_EQ(model.validate(), "");
  // Rig frame at the default head pose: the nose tip is the point nearest the camera, 0.7 m away
  // along its axis. 5 mm: the head frame's origin is the scan's nose tip before the subject's
  // identity morph, which moves it by a few millimetres.
  const Eigen::Index nearest = [&] {
    Eigen::Index i = 0;
    model.neutral.positions.row(2).minCoeff(&i);
    return i;
  }();
  EXPECT_NEAR(model.neutral.positions(2, nearest), 0.7, 5e-3);
  EXPECT_NEAR(model.neutral.positions(0, nearest), 0.0, 5e-3);
  // Every line wrinkle of the subject is a region, each inside the texture, and every base face
  // the subject wrinkles has its polylines (chin pits are rings, not lines, and stay out).
  EXPECT_GE(model.wrinkles.regions.size(), 20u);
  std::set<std::string> wrinkling;
  for (const WrinkleRegion& r : model.wrinkles.regions) {
    for (const auto& [name, line] : r.targets) {
      wrinkling.insert(name);
      for (const auto& p : line) {
        EXPECT_TRUE(p.x >= 0 && p.y >= 0 && p.x <= kTextureSize - 1 && p.y <= kTextureSize - 1) << r.name << " of " << name;
      }
    }
  }
  for (const char* name : {"nose_wrinkle", "brow_knit", "eyes_wide", "brow_raise", "eyes_close", "cheek_raise", "upper_lip_raise",
                           "mouth_stretch", "mouth_open_wide"})
    EXPECT_TRUE(wrinkling.count(name)) << name;

  // Written and read back unchanged (PNG is lossless; OBJ keeps the positions to 1 µm).
  test::ScratchDir dir("truth_model");
  write_model_dir(model, dir.path() / "model");
  const Model back = read_model_dir(dir.path() / "model");
  ASSERT_EQ(back.targets.size(), model.targets.size());
  EXPECT_EQ(back.topology.vertex_count(), model.topology.vertex_count());
  EXPECT_EQ(test::max_level_difference(back.neutral.texture, model.neutral.texture), 0.0);
  for (std::size_t i = 0; i < model.targets.size(); ++i) {
    EXPECT_EQ(test::max_level_difference(back.targets[i].texture, model.targets[i].texture), 0.0) << model.targets[i].name;
    EXPECT_LT((back.targets[i].positions - model.targets[i].positions).cwiseAbs().maxCoeff(), 1e-6f) << model.targets[i].name;
  }
  EXPECT_EQ(back.wrinkles.regions.size(), model.wrinkles.regions.size());
}

// rgb, diff and emphasis against their formulas (blend/texture.h) on this model, within 1 level per channel
// (the rounding of the 8-bit result plus float accumulation).
TEST(TruthModel, TextureRulesMatchTheirFormulas) {
  const Model& model = truth();
  std::vector<cv::Mat> faces;
  for (const Face& f : model.targets) faces.push_back(f.texture);
  std::vector<std::vector<float>> weight_sets = case_weights();
  std::vector<float> all(model.targets.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = 0.05f + 0.09f * static_cast<float>(i);
  weight_sets.push_back(all);
  for (const auto& w : weight_sets) {
    for (TextureMethod m : {TextureMethod::rgb, TextureMethod::diff, TextureMethod::emphasis}) {
      TextureBlendOptions o;
      o.method = m;
      const cv::Mat got = blend_texture(model, w, o);
      EXPECT_LE(test::max_level_difference(got, test::reference_texture_rule(m, model.neutral.texture, faces, w, o.emphasis_threshold)), 1.0)
          << to_string(m) << " weights[0..2] " << w[0] << " " << w[1] << " " << w[2];
    }
  }
}

// Each wrinkle's dark ridge lies on the weight-interpolated true polyline. The subject draws a
// wrinkle at fixed points of the skin, so in the shared layout its axis is the same in every face
// and the interpolated axis is that polyline: the check is that the rule pastes the blended
// template back onto it (not displaced by the resampling along and across the axis) and at the
// depth the diff rule gives. wrinkle_test.cpp covers axes that move between targets.
TEST(TruthModel, WrinkleRuleKeepsEachWrinkleOnTheTruePolyline) {
  const Model& model = truth();
  const cv::Mat yn = test::luminance_image(model.neutral.texture);
  std::vector<cv::Mat> yt;
  for (const Face& f : model.targets) yt.push_back(test::luminance_image(f.texture));
  TextureBlendOptions o;
  o.method = TextureMethod::wrinkle;
  int checked = 0;
  double worst_overall = 0;
  for (const Weights& c : kCases) {
    const std::vector<float> w = weights_of(model, c);
    const cv::Mat y = test::luminance_image(blend_texture(model, w, o));
    std::vector<Polyline> axes;
    for (const WrinkleRegion& r : model.wrinkles.regions) axes.push_back(truth_axis(model, r, w));
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const WrinkleRegion& r = model.wrinkles.regions[a];
      const Polyline& axis = axes[a];
      // The lower lids' lines run a pixel or two below the eye, which the expressions that draw them
      // (eyes_close, cheek_raise) also repaint (narrower or closed eyes): the textures themselves, by
      // the diff rule alone, put the darkest point up to 2 px off these polylines, so the ground truth
      // does not say where their ridge alone lies.
      if (axis.empty() || r.name.rfind("lower_lid", 0) == 0) continue;
      for (const auto& [p, n] : test::axis_stations(axis, 7, 0.25f, 0.75f)) {
        // Where another wrinkle runs within 4 px (nose-bridge lines, crow's feet near the eye
        // corner), the two grooves overlap and the darkest point is neither's axis.
        bool crowded = false;
        for (std::size_t b = 0; b < axes.size(); ++b)
          if (b != a && !axes[b].empty() && test::distance_to_polyline(p, axes[b]) < 4.0) crowded = true;
        if (crowded) continue;
        // What the diff rule gives on the axis: sum_i R_i (Y_i - Y_n). Stations where the blend
        // barely darkens (a faint wrinkle at a small weight) have no ridge to locate.
        double expected = 0;
        for (std::size_t i = 0; i < w.size(); ++i)
          if (w[i] > 0) expected += w[i] * (test::sample_at(yt[i], p) - test::sample_at(yn, p));
        if (expected > -6.0) continue;
        // Searched within 2 px, half the distance to the nearest other wrinkle.
        float depth = 0;
        const float offset = test::ridge_offset(y, yn, p, n, 2.0f, &depth);
        EXPECT_LE(std::abs(offset), 1.0f) << r.name << " under " << label(c) << " at (" << p.x << ", " << p.y << ")";
        // The wrinkle is really there: at least half the diff rule's darkening (the template is
        // resampled twice, bilinearly, which flattens a ~1 px groove a little).
        EXPECT_LT(depth, 0.5 * expected) << r.name << " under " << label(c);
        worst_overall = std::max(worst_overall, static_cast<double>(std::abs(offset)));
        ++checked;
      }
    }
  }
  std::cout << "wrinkle ridges: " << checked << " stations, worst offset " << worst_overall << " px\n";
  EXPECT_GE(checked, 100);
}

TEST(TruthModel, WrinkleRuleLeavesNoSeam) {
  // The gradient across the strip's edge against the gradient in the skin just outside it
  // (blend_checks.h), at stations farther than the measured span (h + 4 px) plus a groove's width
  // from any other wrinkle: the subject's lines run a few pixels apart in places (nose bridge,
  // crow's feet), and their own slopes are no seam.
  const double isolation = TextureBlendOptions{}.strip_width_px / 2 + 4 + 3;
  // Left out too: stations where a weighted face changes the skin next to the strip by more than 2
  // levels (eyes opened or closed, the mouth's interior): the rule keeps the neutral there by design.
  const test::SeamFigures soft = test::seam_figures(truth(), case_weights(), TextureBlendOptions{}.feather, isolation, 2.0);
  const test::SeamFigures hard = test::seam_figures(truth(), case_weights(), 0.0, isolation, 2.0);
  const test::SeamFigures plain = test::seam_figures(truth(), case_weights(), 0.0, isolation, 2.0, TextureMethod::diff);
  std::cout << "seam: feathered edge " << soft.edge << " vs skin " << soft.skin << "; hard edge " << hard.edge << " vs skin " << hard.skin
            << "; the diff rule's skin at the same places: edge " << plain.edge << " vs skin " << plain.skin
            << " (sums of mean levels/px over the blends)\n";
  // The subject's skin itself is a little rougher 4-6 px from these lines than 6.5-9 px away: the
  // diff rule, which pastes nothing, measures the same 5 % there. So the check is that the strips'
  // edges add nothing to the skin's own gradient at the same places (1 %: a one-level step along
  // a tenth of the edges would add several). Here a hard-edged strip shows no seam either, since
  // the subject changes only its wrinkles inside the strips; wrinkle_test.cpp shows that this
  // measure sees a hard edge where a target's colour changes.
  EXPECT_LE(soft.edge, 1.01 * plain.edge);
  EXPECT_LE(soft.skin, 1.01 * plain.skin);
}

TEST(TruthModel, WrinkleRuleChangesOnlyTheStrips) {
  const Model& model = truth();
  TextureBlendOptions o;
  o.method = TextureMethod::wrinkle;
  EXPECT_EQ(cv::norm(blend_texture(model, std::vector<float>(model.targets.size(), 0.0f), o), model.neutral.texture, cv::NORM_INF), 0.0);
  const std::vector<float> w(model.targets.size(), 1.0f);
  const cv::Mat out = blend_texture(model, w, o);
  cv::Mat near(out.size(), CV_8U, cv::Scalar(0));
  for (const WrinkleRegion& r : model.wrinkles.regions) {
    std::vector<cv::Point> pts;
    for (const auto& p : truth_axis(model, r, w)) pts.emplace_back(cvRound(p.x), cvRound(p.y));
    if (!pts.empty()) cv::polylines(near, pts, false, cv::Scalar(255), 2 * static_cast<int>(o.strip_width_px / 2) + 5);
  }
  cv::Mat diff;
  cv::absdiff(out, model.neutral.texture, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  cv::Mat outside = diff.clone();
  outside.setTo(0, near);
  EXPECT_EQ(cv::countNonZero(outside), 0);
  EXPECT_GT(cv::norm(diff, cv::NORM_INF), 30.0);  // and the strips did change
}

}  // namespace
}  // namespace facecap::blend

namespace facecap::blend {
namespace {

// The command writes a model directory that read_model_dir accepts, with the true rig beside it,
// and refuses bad flags with exit 2 and one line.
TEST(SimModelCommand, WritesAModelDirectoryAndRefusesBadFlags) {
  test::ScratchDir dir("sim_model");
  const auto out = dir.path() / "model";
  const auto r = test::run_facecap({"sim", "model", "--out", out.string(), "--texture-size", "128", "--no-visemes", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["targets"].get<int>(), 11);
  EXPECT_EQ(j["texture_size"].get<int>(), 128);
  const Model model = read_model_dir(out);
  EXPECT_EQ(model.targets.size(), 11u);
  EXPECT_EQ(model.neutral.texture.cols, 128);
  EXPECT_EQ(static_cast<int>(model.wrinkles.regions.size()), j["wrinkle_regions"].get<int>());
  EXPECT_TRUE(std::filesystem::exists(out / "rig.yaml"));

  for (const std::vector<std::string>& bad : {std::vector<std::string>{"sim", "model", "--out", out.string(), "--texture-size", "8"},
                                              std::vector<std::string>{"sim", "model", "--out", out.string(), "--texture-size", "big"},
                                              std::vector<std::string>{"sim", "model"}}) {
    const auto b = test::run_facecap(bad);
    EXPECT_EQ(b.exit_code, 2) << bad.back();
    EXPECT_EQ(b.err_lines().size(), 1u) << b.err;
  }
  const auto missing = test::run_facecap({"sim", "model", "--out", out.string(), "--data", (dir.path() / "nowhere").string()});
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_EQ(missing.err_lines().size(), 1u) << missing.err;
}

}  // namespace
}  // namespace facecap::blend
