// The wrinkle finder graded by the virtual subject's true wrinkle lines. The ground-truth model's
// textures are its normalised textures as a perfect fusion would make them, and its wrinkles.json
// holds every line the subject draws (docs/formats.md, "The virtual rig's ground-truth model"):
// the finder sees only the textures; the lines only grade what it found.
#include <gtest/gtest.h>

#include <iostream>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"
#include "facecap/fusion/wrinkle_regions.h"
#include "truth_model_cache.h"

namespace facecap::fusion {
namespace {

// 512 px as in the blend wrinkle tests: the subject's lines (about 1.6 px/mm here) stay apart.
constexpr int kTextureSize = 1024;

const blend::Model& truth() { return test::cached_truth_model(kTextureSize, /*with_visemes=*/false); }

double distance_to_segment(cv::Point2f p, cv::Point2f a, cv::Point2f b) {
  const cv::Point2f ab = b - a;
  const float t = std::clamp((p - a).dot(ab) / std::max(ab.dot(ab), 1e-9f), 0.0f, 1.0f);
  return cv::norm(p - (a + t * ab));
}

double distance_to_line(cv::Point2f p, const blend::Polyline& line) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < line.size(); ++i) best = std::min(best, distance_to_segment(p, line[i], line[i + 1]));
  return best;
}

// Mean distance of a found polyline's points (densely resampled) to a true line.
double mean_distance(const blend::Polyline& found, const blend::Polyline& truth_line) {
  const blend::Polyline dense = blend::resample_polyline(found, 11);
  double sum = 0;
  for (const cv::Point2f& p : dense) sum += distance_to_line(p, truth_line);
  return sum / double(dense.size());
}

// The true region a found polyline lies on, or nullptr when it lies on none within `tolerance`.
const blend::WrinkleRegion* true_region_of(const blend::Polyline& found, double tolerance, double* distance) {
  const blend::WrinkleRegion* best = nullptr;
  double best_distance = tolerance;
  for (const blend::WrinkleRegion& r : truth().wrinkles.regions) {
    const double d = mean_distance(found, r.neutral);
    if (d <= best_distance) best_distance = d, best = &r;
  }
  if (distance) *distance = best_distance;
  return best;
}

const WrinkleFinding& finding() {
  static const WrinkleFinding f = find_wrinkle_regions(truth());
  return f;
}

// 2 px (about 0.6 mm of skin): a found polyline has three points, so on a curved line (a
// nasolabial fold, a crow's foot) its chords leave the true curve by up to about a pixel and a
// half, and the traced furrow's centre lies within half a pixel of the drawn one.
constexpr double kOnLinePx = 2.0;

TEST(WrinkleFinder, ChoosesTenToTwentyRegionsOnTheSubjectsOwnLines) {
  const WrinkleFinding& f = finding();
  std::cout << f.traces << " traces, " << f.wrinkles.regions.size() << " regions\n";
  ASSERT_GE(f.wrinkles.regions.size(), 10u);
  ASSERT_LE(f.wrinkles.regions.size(), 20u);
  int on_line = 0;
  for (const blend::WrinkleRegion& r : f.wrinkles.regions) {
    double d = 0;
    const blend::WrinkleRegion* t = true_region_of(r.neutral, kOnLinePx, &d);
    std::cout << "  " << r.name << " -> " << (t ? t->name : std::string("(none)")) << " at " << d << " px, targets";
    for (const auto& [name, line] : r.targets) std::cout << ' ' << name;
    std::cout << '\n';
    on_line += t != nullptr;
  }
  // Most regions are the subject's lines. Not all: this test gives the finder no mask, and the lids'
  // margins that eyes_wide and cheek_raise move read as dark lines beside the eyes (fusion masks
  // the eyes out, from the wireframe's regions), and where a crow's foot fans out two lines can
  // merge into one trace between them.
  EXPECT_GE(on_line, int(0.75 * double(f.wrinkles.regions.size())));
}

int recovered_lines(const WrinkleFinding& f) {
  int recovered = 0;
  for (const blend::WrinkleRegion& t : truth().wrinkles.regions) {
    bool found = false;
    for (const blend::WrinkleRegion& r : f.wrinkles.regions) found |= true_region_of(r.neutral, kOnLinePx, nullptr) == &t;
    recovered += found;
  }
  return recovered;
}

cv::Mat with_noise(const cv::Mat& texture, double rms, std::uint64_t seed) {
  cv::Mat noise(texture.size(), CV_16SC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, rms);
  cv::Mat noisy;
  cv::add(texture, noise, noisy, cv::noArray(), CV_8UC3);
  return noisy;
}

TEST(WrinkleFinder, RecoversMostOfTheSubjectsLines) {
  const int recovered = recovered_lines(finding());
  std::cout << recovered << " of " << truth().wrinkles.regions.size() << " true lines recovered\n";
  // With at most 20 regions for the subject's 21 lines, at least two thirds found: the weakest
  // lines (the lower lids', drawn by one target only, next to the lid margins) and the tips of a
  // crow's foot fan may be lost.
  EXPECT_GE(recovered, 14);
}

TEST(WrinkleFinder, StillFindsTheLinesInNoisyTextures) {
  // 2 levels RMS per channel in every texture, the neutral's too (a photo's noise at the virtual
  // rig's default exposure): the lines are 10 to 40 levels deep, so nearly all of them survive.
  std::vector<std::pair<std::string, cv::Mat>> targets;
  std::uint64_t seed = 11;
  for (const blend::Face& face : truth().targets) targets.emplace_back(face.name, with_noise(face.texture, 2.0, ++seed));
  const WrinkleFinding f = find_wrinkle_regions(with_noise(truth().neutral.texture, 2.0, 1), targets);
  const int recovered = recovered_lines(f);
  std::cout << recovered << " of " << truth().wrinkles.regions.size() << " true lines recovered with noise\n";
  EXPECT_GE(recovered, 12);
}

TEST(WrinkleFinder, GivesEachRegionOnlyTheTargetsThatDrawIt) {
  for (const blend::WrinkleRegion& r : finding().wrinkles.regions) {
    const blend::WrinkleRegion* t = true_region_of(r.neutral, kOnLinePx, nullptr);
    if (!t) continue;  // graded by the first test
    for (const auto& [name, line] : r.targets) {
      EXPECT_TRUE(t->targets.count(name)) << r.name << " on " << t->name << " lists " << name << ", which does not draw it";
      EXPECT_EQ(line.size(), 3u);
      EXPECT_LE(mean_distance(line, t->neutral), kOnLinePx) << r.name << " in " << name;
    }
  }
}

TEST(WrinkleFinder, TheRegionsMakeAValidModelForTheWrinkleRule) {
  blend::Model model = truth();
  model.wrinkles = finding().wrinkles;
  EXPECT_EQ(model.validate(), "");
}

TEST(WrinkleFinder, FindsNothingWhereNothingChanged) {
  const cv::Mat neutral = truth().neutral.texture;
  EXPECT_TRUE(find_wrinkle_regions(neutral, {{"brow_raise", neutral.clone()}}).wrinkles.regions.empty());
}

TEST(WrinkleFinder, SensorNoiseAloneMakesNoRegions) {
  // A photo's noise: 2 levels RMS per channel (the virtual rig's photo at its default exposure),
  // in a target that is otherwise the neutral.
  const cv::Mat neutral = truth().neutral.texture;
  const WrinkleFinding f = find_wrinkle_regions(neutral, {{"brow_raise", with_noise(neutral, 2.0, 7)}});
  EXPECT_TRUE(f.wrinkles.regions.empty()) << f.wrinkles.regions.size() << " regions from noise";
}

TEST(WrinkleFinder, LooksOnlyInsideTheMaskAndNamesRegionsByArea) {
  const blend::Model& model = truth();
  WrinkleFinderOptions options;
  const int width = model.neutral.texture.cols;
  options.mask = cv::Mat::zeros(model.neutral.texture.size(), CV_8UC1);
  options.mask.colRange(width / 2, width).setTo(255);  // the subject's left half of the image
  options.area_name = [&](const cv::Point2f& p) { return p.y < 0.3f * float(width) ? "upper" : "lower"; };
  const WrinkleFinding f = find_wrinkle_regions(model, options);
  ASSERT_FALSE(f.wrinkles.regions.empty());
  for (const blend::WrinkleRegion& r : f.wrinkles.regions) {
    for (const cv::Point2f& p : r.neutral) EXPECT_GE(p.x, float(width / 2) - 1) << r.name;
    EXPECT_TRUE(r.name.rfind("upper_", 0) == 0 || r.name.rfind("lower_", 0) == 0) << r.name;
  }
}

TEST(WrinkleFinder, RefusesTexturesOfAnotherSizeAndBadOptions) {
  const cv::Mat neutral = truth().neutral.texture;
  cv::Mat small;
  cv::resize(neutral, small, {256, 256});
  EXPECT_THROW(find_wrinkle_regions(neutral, {{"brow_raise", small}}), Error);
  WrinkleFinderOptions bad;
  bad.max_regions = 0;
  try {
    find_wrinkle_regions(neutral, {}, bad);
    FAIL() << "accepted max_regions 0";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage);
    EXPECT_NE(std::string(e.what()).find("max_regions"), std::string::npos);
  }
}

}  // namespace
}  // namespace facecap::fusion
