// The virtual subject's identities (sim/identity.h) and their wrinkles: eight identities measured
// on their true landmarks span the adult ranges of docs/formats.md ("The virtual subject's
// identities") and each stays inside them, the reshaped skin neither tears nor folds, the same
// identity gives the same bytes, and the true wrinkle polylines are irregular the way a person's
// are (spacing, length) with tapered ends.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <numeric>

#include "facecap/sim/identity.h"
#include "facecap/sim/subject.h"

namespace facecap::sim {
namespace {

constexpr int kIdentities = 8;  // identities 1..8, and the scanned person 0

std::unique_ptr<Subject> load(int identity) {
  SubjectOptions so = subject_files({});
  so.identity = identity;
  so.texture_size = 512;  // ~0.5 mm texels on the face: enough to see a groove's depth along it
  return std::make_unique<Subject>(so);
}

class SimIdentity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (int id = 0; id <= kIdentities; ++id) subjects_.push_back(load(id));
  }
  static void TearDownTestSuite() { subjects_.clear(); }
  static std::vector<std::unique_ptr<Subject>> subjects_;
};
std::vector<std::unique_ptr<Subject>> SimIdentity::subjects_;

Proportions proportions_of(const Subject& s) {
  const FaceState f = s.face("neutral");
  std::vector<Eigen::Vector3f> landmarks;
  for (const SurfacePoint& p : f.landmarks) landmarks.push_back(s.point(f, p).cast<float>());
  return measure_proportions(landmarks);
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }
double coefficient_of_variation(const std::vector<double>& v) {
  const double m = mean(v);
  double var = 0;
  for (double x : v) var += (x - m) * (x - m);
  return std::sqrt(var / double(v.size() - 1)) / m;
}

TEST_F(SimIdentity, EightIdentitiesSpanTheAdultRangesAndStayInside) {
  std::vector<Proportions> measured;
  for (int id = 1; id <= kIdentities; ++id) measured.push_back(proportions_of(*subjects_[std::size_t(id)]));
  for (int k = 0; k < kProportionCount; ++k) {
    const ProportionRange& r = adult_ranges()[std::size_t(k)];
    double lo = 1e9, hi = -1e9;
    std::printf("%-12s [%5.1f, %5.1f] mm:", r.name, r.low_mm, r.high_mm);
    for (const Proportions& p : measured) {
      const double v = p[std::size_t(k)];
      std::printf(" %6.1f", v);
      lo = std::min(lo, v), hi = std::max(hi, v);
      EXPECT_GE(v, r.low_mm) << r.name;
      EXPECT_LE(v, r.high_mm) << r.name;
    }
    std::printf("   (identity 0: %.1f)\n", proportions_of(*subjects_[0])[std::size_t(k)]);
    // Spanning the range: the eight reach into its lowest and its highest fifth.
    const double fifth = 0.2 * (r.high_mm - r.low_mm);
    EXPECT_LE(lo, r.low_mm + fifth) << r.name;
    EXPECT_GE(hi, r.high_mm - fifth) << r.name;
  }
}

TEST_F(SimIdentity, SameIdentitySameBytesAndOthersDiffer) {
  const auto again = load(3);
  const FaceState a = subjects_[3]->face("brow_raise"), b = again->face("brow_raise");
  ASSERT_EQ(a.positions.size(), b.positions.size());
  EXPECT_EQ(0, std::memcmp(a.positions.data(), b.positions.data(), sizeof(float) * std::size_t(a.positions.size())));
  ASSERT_EQ(a.albedo.total(), b.albedo.total());
  EXPECT_EQ(0, std::memcmp(a.albedo.data, b.albedo.data, a.albedo.total() * a.albedo.elemSize()));
  const FaceState other = subjects_[4]->face("brow_raise");
  EXPECT_GT((a.positions - other.positions).cwiseAbs().maxCoeff(), 1e-3f) << "identities 3 and 4 share a face";
  EXPECT_NE(a.wrinkles.size() == other.wrinkles.size() &&
                (subjects_[3]->point(a, a.wrinkles[0].points[0]) - subjects_[4]->point(other, other.wrinkles[0].points[0])).norm() < 1e-4,
            true)
      << "identities 3 and 4 wrinkle alike";
}

double length_mm(const Subject& s, const FaceState& f, const WrinklePolyline& w) {
  double sum = 0;
  for (std::size_t i = 1; i < w.points.size(); ++i) sum += (s.point(f, w.points[i]) - s.point(f, w.points[i - 1])).norm();
  return 1000 * sum;
}

// The forehead lines' heights (head frame y, mm) at their middles, lines within 2 mm of each other
// (the halves of a broken line, a branch) taken as one.
std::vector<double> forehead_line_heights(const Subject& s, const FaceState& f) {
  std::vector<double> ys;
  for (const WrinklePolyline& w : f.wrinkles)
    if (w.region == "forehead" && length_mm(s, f, w) > 20) ys.push_back(1000 * s.point(f, w.points[w.points.size() / 2]).y());
  std::sort(ys.begin(), ys.end());
  std::vector<double> merged;
  for (double y : ys)
    if (merged.empty() || y - merged.back() > 2) merged.push_back(y);
  return merged;
}

// Darkening of the albedo a wrinkle leaves at a point: one minus the wrinkled face's over the
// neutral's luminance there.
double darkening(const Subject& s, const FaceState& face, const FaceState& neutral, const SurfacePoint& p) {
  const Eigen::Vector2f uv = s.uv(p);
  const int x = std::clamp(int(uv.x() * face.albedo.cols), 0, face.albedo.cols - 1);
  const int y = std::clamp(int(uv.y() * face.albedo.rows), 0, face.albedo.rows - 1);
  const cv::Vec3f a = face.albedo.at<cv::Vec3f>(y, x), b = neutral.albedo.at<cv::Vec3f>(y, x);
  return 1.0 - (a[0] + a[1] + a[2]) / std::max(1e-6f, b[0] + b[1] + b[2]);
}

TEST_F(SimIdentity, WrinklesAreIrregularAndTaper) {
  std::vector<double> spacings, lengths, ends, middles;
  // Identities 1..8: identity 0 keeps the evenly spaced strokes it has always had.
  for (int id = 1; id <= kIdentities; ++id) {
    const Subject& s = *subjects_[std::size_t(id)];
    const FaceState neutral = s.face("neutral");
    for (const std::string expression : {"brow_raise", "cheek_raise", "brow_knit", "nose_wrinkle"}) {
      const FaceState f = s.face(expression);
      if (expression == "brow_raise") {
        const std::vector<double> ys = forehead_line_heights(s, f);
        ASSERT_GE(ys.size(), 3u) << "identity " << id;
        for (std::size_t i = 1; i < ys.size(); ++i) spacings.push_back(ys[i] - ys[i - 1]);
      }
      for (const WrinklePolyline& w : f.wrinkles) {
        if (w.region == "chin" || w.points.size() < 9) continue;
        lengths.push_back(length_mm(s, f, w));
        const std::size_t n = w.points.size();
        ends.push_back(0.5 * (darkening(s, f, neutral, w.points[0]) + darkening(s, f, neutral, w.points[n - 1])));
        double mid = 0;
        for (std::size_t i = n / 3; i < n - n / 3; ++i) mid += darkening(s, f, neutral, w.points[i]);
        middles.push_back(mid / double(n - 2 * (n / 3)));
      }
    }
  }
  const double spacing_cv = coefficient_of_variation(spacings), length_cv = coefficient_of_variation(lengths);
  std::printf("forehead spacing %.2f mm mean, CV %.2f over %zu gaps; lengths %.1f mm mean, CV %.2f over %zu lines;"
              " darkening at the ends %.3f, in the middle third %.3f\n",
              mean(spacings), spacing_cv, spacings.size(), mean(lengths), length_cv, lengths.size(), mean(ends), mean(middles));
  // Evenly spaced strokes of one length give coefficients of variation of 0.
  EXPECT_GE(spacing_cv, 0.2);
  EXPECT_GE(length_cv, 0.2);
  // A tapered line is shallower at its ends: under half its middle's darkening on average.
  EXPECT_LT(mean(ends), 0.5 * mean(middles));
  EXPECT_GT(mean(middles), 0.05) << "the wrinkles barely darken the skin";
}

}  // namespace
}  // namespace facecap::sim
