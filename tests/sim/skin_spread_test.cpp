// The skin's light spread in the range camera's frames (ProjectedScan): light entering skin comes
// out up to a few millimetres away along the surface, and nowhere else. Small scenes of flat skin
// at 320x256, noise off and 16 bits so that a few hundredths of a grey level show; the spread is
// set to 3 mm (adult skin is ~0.6 mm) so that it spans several pixels at this size and runs on the
// pyramid level the face at 1280x1024 uses.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "facecap/sim/scene.h"

namespace facecap::sim {
namespace {

constexpr double kFocal = 550, kSpreadMm = 3.0;
constexpr int kWidth = 320, kHeight = 256;

CameraModel ideal_camera() {
  return CameraModel(kWidth, kHeight, {kFocal, kFocal, (kWidth - 1) / 2.0, (kHeight - 1) / 2.0, 0, 0, 0, 0, 0});
}

// A grey skin quad with corners a, b (along its first edge), c, d (opposite a, b), facing the camera.
void add_quad(Surface& s, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
              const Eigen::Vector3f& d) {
  blend::Mesh& m = s.mesh;
  const int base = m.vertex_count(), first_triangle = m.triangle_count();
  Eigen::Vector3f n = (b - a).cross(c - a).normalized();
  if (n.z() > 0) n = -n;
  m.positions.conservativeResize(3, base + 4);
  m.positions.rightCols(4) << a, b, c, d;
  m.normals.conservativeResize(3, base + 4);
  m.normals.rightCols(4) = n.replicate(1, 4);
  m.uvs.conservativeResize(2, base + 4);
  m.uvs.rightCols(4).setConstant(0.5f);
  m.triangles.conservativeResize(3, first_triangle + 2);
  m.triangles.col(first_triangle) << base, base + 1, base + 3;
  m.triangles.col(first_triangle + 1) << base, base + 3, base + 2;
}

Surface skin() {
  Surface s;
  s.albedo = cv::Mat(2, 2, CV_32FC3, cv::Scalar::all(0.5));
  s.skin = true;
  return s;
}

struct Scene {
  Surface surface = skin();
  double projector_x = -0.15;  // the projector beside the camera (metres along x), looking the same way
};

// The frames of `patterns` with the skin's spread at `spread_mm` (0: none). No ambient light, so
// that what is not lit by the projector is black.
std::vector<cv::Mat> render(const Scene& scene, double spread_mm, const std::vector<cv::Mat>& patterns) {
  ScanOptions o;
  o.sensor.noise = false;
  o.sensor.bit_depth = 16;
  o.ambient = 0;
  o.projector_gain = 1.0;  // no clipping: the lit near surface stays below full well
  o.subsurface_mm = spread_mm;
  const LensView view = make_lens_view(ideal_camera(), o.optics.supersample);
  const Rigid3d rig_from_projector(Eigen::Quaterniond::Identity(), Eigen::Vector3d(scene.projector_x, 0, 0));
  const ProjectedScan scan(view, Rigid3d(), ideal_camera(), rig_from_projector, scene.surface, o);
  std::vector<cv::Mat> frames;
  for (const cv::Mat& p : patterns) {
    cv::Mat f;
    scan.frame(p, 1).convertTo(f, CV_64F, 1.0 / 65535);
    frames.push_back(f);
  }
  return frames;
}

cv::Mat white() { return cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar(255)); }
cv::Mat left_lit(int columns) {
  cv::Mat p(kHeight, kWidth, CV_8UC1, cv::Scalar(0));
  p.colRange(0, columns).setTo(255);
  return p;
}

// Mean over rows [r0, r1) of each column of `image`.
std::vector<double> column_profile(const cv::Mat& image, int r0, int r1) {
  std::vector<double> out(image.cols, 0.0);
  for (int r = r0; r < r1; ++r)
    for (int c = 0; c < image.cols; ++c) out[c] += image.at<double>(r, c) / (r1 - r0);
  return out;
}

// Sigma (camera pixels) of the rise of a dark-to-lit edge along rows: the second moment of the
// profile's derivative within +-window of its steepest step. `step` is the edge's frame and
// `lit` the all-lit frame: their ratio removes the slow shading of the surface.
double edge_sigma_px(const cv::Mat& step, const cv::Mat& lit, int r0, int r1, int window = 14) {
  cv::Mat ratio;
  cv::divide(step, cv::max(lit, 1e-6), ratio);
  const std::vector<double> p = column_profile(ratio, r0, r1);
  int steepest = 1;
  for (int c = 1; c + 1 < static_cast<int>(p.size()); ++c)
    if (std::abs(p[c + 1] - p[c]) > std::abs(p[steepest + 1] - p[steepest])) steepest = c;
  double s0 = 0, s1 = 0, s2 = 0;
  for (int c = std::max(0, steepest - window); c <= std::min<int>(p.size() - 2, steepest + window); ++c) {
    const double d = std::abs(p[c + 1] - p[c]), x = c + 0.5;
    s0 += d, s1 += d * x, s2 += d * x * x;
  }
  const double mean = s1 / s0;
  return std::sqrt(std::max(0.0, s2 / s0 - mean * mean));
}

// A lit near surface in front of a far one that the near one shadows from the projector (the jaw
// over the neck): right of the near surface's silhouette, the camera sees a strip of the far
// surface that no projector light reaches. Light spread under the near surface's skin must not
// land there: the two are 15 cm apart, and light travels a few millimetres inside skin. Only the
// optics (lens blur 0.35 px, slight defocus, the sub-pixels' area) may carry light a pixel or so
// across the silhouette; from 3 px on, the strip must be as dark as without any spread, to 0.2 %
// of the near surface's level. (An image-space blur of the same width, the simulator's former
// spread, left 10 % there, and took 7 % off the near surface 3 px inside its silhouette.)
TEST(SkinSpread, StaysOnItsSurfaceAcrossAnOcclusion) {
  Scene scene;
  // Near: x in [-0.3, 0] m at 0.6 m, its right edge on the camera's optical axis (column 159.5).
  add_quad(scene.surface, {-0.3f, -0.3f, 0.6f}, {0.f, -0.3f, 0.6f}, {-0.3f, 0.3f, 0.6f}, {0.f, 0.3f, 0.6f});
  // Far: at 0.75 m behind it, shadowed from the projector (at x = -0.15 m) for x < 0.0375 m, that
  // is from the silhouette to column 159.5 + 550 * 0.0375 / 0.75 = 187, where its own lit part
  // begins and rightly spreads back into its shadow (2.2 px sigma at 0.75 m): the strip checked
  // ends 12 px before that.
  add_quad(scene.surface, {-0.5f, -0.4f, 0.75f}, {0.5f, -0.4f, 0.75f}, {-0.5f, 0.4f, 0.75f}, {0.5f, 0.4f, 0.75f});
  const cv::Mat spread = render(scene, kSpreadMm, {white()})[0];
  const cv::Mat none = render(scene, 0, {white()})[0];
  const double near_level = column_profile(none, 100, 156)[140];
  ASSERT_GT(near_level, 0.1);  // the near surface is lit
  double worst = 0;
  for (int r = 100; r < 156; ++r)
    for (int c = 163; c <= 175; ++c) {
      ASSERT_LT(none.at<double>(r, c), 0.01 * near_level) << "the strip is not in the near surface's shadow";
      worst = std::max(worst, std::abs(spread.at<double>(r, c) - none.at<double>(r, c)));
    }
  std::printf("near surface %.4f; spread light in the far strip 3..15 px from the silhouette: at most %.5f\n",
              near_level, worst);
  EXPECT_LT(worst, 0.002 * near_level);
  // The near surface keeps its light up to its silhouette (none of it flowed off to the far one).
  const std::vector<double> a = column_profile(spread, 100, 156), b = column_profile(none, 100, 156);
  EXPECT_NEAR(a[156], b[156], 0.02 * near_level);
}

// On one continuous surface facing the camera, a lit edge (projector columns 0..159) spreads by
// the skin's sigma: 3 mm at 0.6 m is 550 * 3 / 600 = 2.75 camera pixels, added in quadrature to
// the optics' and the projector's own blur (measured without spread). The filter's kernel is not
// exactly Gaussian and the pyramid adds ~0.5 px in quadrature, hence 15 %.
TEST(SkinSpread, SpreadsBySigmaAlongAFacingSurface) {
  Scene scene;
  add_quad(scene.surface, {-0.3f, -0.3f, 0.6f}, {0.3f, -0.3f, 0.6f}, {-0.3f, 0.3f, 0.6f}, {0.3f, 0.3f, 0.6f});
  const std::vector<cv::Mat> patterns = {left_lit(160), white()};
  const std::vector<cv::Mat> on = render(scene, kSpreadMm, patterns), off = render(scene, 0, patterns);
  const double s_on = edge_sigma_px(on[0], on[1], 60, 196), s_off = edge_sigma_px(off[0], off[1], 60, 196);
  const double spread = std::sqrt(s_on * s_on - s_off * s_off);
  std::printf("edge sigma %.2f px with spread, %.2f px without: spread %.2f px (expected 2.75)\n", s_on, s_off, spread);
  EXPECT_NEAR(spread, 2.75, 0.15 * 2.75);
}

// The spread is along the surface, in millimetres: on a surface turned 45 degrees about the
// vertical axis, a millimetre of skin is 0.71 mm across the image, so the edge spreads by
// 0.71 * 2.75 px at that depth (an image-space blur would keep 2.75 px). The filter measures
// distance with a norm that is 6 % long at this slant (scene.cpp), and the pyramid adds ~0.5 px in
// quadrature: 15 %.
TEST(SkinSpread, FollowsTheSurfaceOnASlant) {
  Scene scene;
  // Through (0, 0, 0.6), turned so that its right side is farther: z = 0.6 + x.
  add_quad(scene.surface, {-0.15f, -0.3f, 0.45f}, {0.15f, -0.3f, 0.75f}, {-0.15f, 0.3f, 0.45f},
           {0.15f, 0.3f, 0.75f});
  // The projector column through the plane's point on the optical axis: the projector sits 0.15 m
  // to the left, so that point is at x = +0.15 m in its frame, column 159.5 + 550 * 0.15 / 0.6.
  const int edge = static_cast<int>(std::lround((kWidth - 1) / 2.0 + kFocal * 0.15 / 0.6));
  const std::vector<cv::Mat> patterns = {left_lit(edge), white()};
  const std::vector<cv::Mat> on = render(scene, kSpreadMm, patterns), off = render(scene, 0, patterns);
  const double s_on = edge_sigma_px(on[0], on[1], 60, 196), s_off = edge_sigma_px(off[0], off[1], 60, 196);
  const double spread = std::sqrt(s_on * s_on - s_off * s_off), expected = 2.75 * std::sqrt(0.5);
  std::printf("edge sigma %.2f px with spread, %.2f px without: spread %.2f px (expected %.2f)\n", s_on, s_off, spread,
              expected);
  EXPECT_NEAR(spread, expected, 0.15 * expected);
}

}  // namespace
}  // namespace facecap::sim
