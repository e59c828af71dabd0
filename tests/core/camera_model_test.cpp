#include "facecap/core/camera_model.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "facecap/core/rigid3.h"

namespace facecap {
namespace {

// A strongly distorted wide lens: about 20 % barrel at the image corners, still invertible there.
CameraModel strong_lens() {
  return CameraModel(1280, 1024, {1000.0, 1004.0, 641.3, 509.2, -0.30, 0.10, 0.0010, -0.0015, -0.01});
}

TEST(CameraModel, ProjectsPrincipalPointOnAxis) {
  const CameraModel cam = strong_lens();
  const auto pixel = cam.project(Eigen::Vector3d(0, 0, 2.0));
  ASSERT_TRUE(pixel);
  EXPECT_DOUBLE_EQ(pixel->x(), cam.cx());
  EXPECT_DOUBLE_EQ(pixel->y(), cam.cy());
}

TEST(CameraModel, PointsBehindTheLensHaveNoPixel) {
  const CameraModel cam = strong_lens();
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0.1, 0.1, -1.0)));
  EXPECT_FALSE(cam.project(Eigen::Vector3d(0.1, 0.1, 0.0)));
}

TEST(CameraModel, DistortionMatchesOpenCvFormula) {
  // x' = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2), likewise y'.
  const CameraModel cam = strong_lens();
  const auto& p = cam.params();
  const double x = 0.31, y = -0.22, r2 = x * x + y * y;
  const double radial = 1 + p[4] * r2 + p[5] * r2 * r2 + p[8] * r2 * r2 * r2;
  const double u = p[0] * (x * radial + 2 * p[6] * x * y + p[7] * (r2 + 2 * x * x)) + p[2];
  const double v = p[1] * (y * radial + p[6] * (r2 + 2 * y * y) + 2 * p[7] * x * y) + p[3];
  const auto pixel = cam.project(Eigen::Vector3d(x * 3, y * 3, 3));
  ASSERT_TRUE(pixel);
  EXPECT_NEAR(pixel->x(), u, 1e-9);
  EXPECT_NEAR(pixel->y(), v, 1e-9);
}

// project(unproject(p)) == p to 1e-6 px for every pixel of the image (every 2nd row and column,
// plus the outermost edges), under strong distortion.
TEST(CameraModel, UnprojectThenProjectIsIdentityOverTheWholeImage) {
  const CameraModel cam = strong_lens();
  double worst = 0;
  int count = 0;
  auto check = [&](double u, double v) {
    const auto ray = cam.unproject({u, v});
    ASSERT_TRUE(ray) << "no ray at " << u << "," << v;
    const auto back = cam.project(*ray);
    ASSERT_TRUE(back);
    worst = std::max(worst, (*back - Eigen::Vector2d(u, v)).norm());
    ++count;
  };
  for (int v = 0; v < cam.height(); v += 2)
    for (int u = 0; u < cam.width(); u += 2) check(u, v);
  for (double u : {-0.5, cam.width() - 0.5})
    for (double v : {-0.5, cam.height() - 0.5}) check(u, v);
  EXPECT_LT(worst, 1e-6) << "over " << count << " pixels";
}

TEST(CameraModel, ProjectThenUnprojectRecoversTheRayDirection) {
  const CameraModel cam = strong_lens();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-0.45, 0.45), z(0.3, 3.0);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d point(xy(rng), xy(rng), 1.0);
    const Eigen::Vector3d scaled = point * z(rng);
    const auto pixel = cam.project(scaled);
    ASSERT_TRUE(pixel);
    const auto ray = cam.unproject(*pixel);
    ASSERT_TRUE(ray);
    EXPECT_NEAR((*ray - point).norm(), 0.0, 1e-9);
  }
}

TEST(CameraModel, UndistortFailsCleanlyOutsideTheInvertibleRegion) {
  // k1 so negative that the radial map folds back inside the image: far pixels have no ray.
  const CameraModel folded(640, 480, {200, 200, 320, 240, -0.9, 0, 0, 0, 0});
  EXPECT_FALSE(folded.unproject({639, 479}));
  EXPECT_TRUE(folded.unproject({330, 250}));
}

TEST(CameraModel, DifferentiatesWithCeresJets) {
  using Jet = ceres::Jet<double, 12>;
  const CameraModel cam = strong_lens();
  const Eigen::Vector3d point(0.12, -0.08, 0.7);
  Jet params[9], p[3], pixel[2];
  for (int i = 0; i < 9; ++i) params[i] = Jet(cam.params()[i], i);
  for (int i = 0; i < 3; ++i) p[i] = Jet(point[i], 9 + i);
  ASSERT_TRUE(CameraModel::project(params, p, pixel));
  // Compare every partial derivative with central differences.
  const double h = 1e-6;
  for (int k = 0; k < 12; ++k) {
    CameraModel::Params plus = cam.params(), minus = cam.params();
    Eigen::Vector3d point_plus = point, point_minus = point;
    if (k < 9) {
      plus[k] += h;
      minus[k] -= h;
    } else {
      point_plus[k - 9] += h;
      point_minus[k - 9] -= h;
    }
    const auto a = *CameraModel(1280, 1024, plus).project(point_plus);
    const auto b = *CameraModel(1280, 1024, minus).project(point_minus);
    const Eigen::Vector2d numeric = (a - b) / (2 * h);
    EXPECT_NEAR(pixel[0].v[k], numeric.x(), 1e-4 * (1 + std::abs(numeric.x()))) << "d u / d param " << k;
    EXPECT_NEAR(pixel[1].v[k], numeric.y(), 1e-4 * (1 + std::abs(numeric.y()))) << "d v / d param " << k;
  }
}

// The projector is an inverse camera: the projector pixel that lights a point, its ray, and the
// camera's view of the same point agree, which is what triangulation relies on.
TEST(CameraModel, ProjectorAsInverseCameraTriangulates) {
  const CameraModel camera = strong_lens();
  const CameraModel projector(1024, 768, {1900, 1900, 511.5, 700.0, 0.02, -0.01, 0, 0, 0});
  const Rigid3d camera_from_projector(
      Eigen::Quaterniond(Eigen::AngleAxisd(-0.35, Eigen::Vector3d::UnitY())), Eigen::Vector3d(0.25, 0.01, 0.02));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1023), v(0, 767), depth(0.5, 0.9);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d projector_pixel(u(rng), v(rng));
    const auto ray = projector.unproject(projector_pixel);
    ASSERT_TRUE(ray);
    const Eigen::Vector3d in_projector = *ray * depth(rng);
    const Eigen::Vector3d in_camera = camera_from_projector * in_projector;
    const auto camera_pixel = camera.project(in_camera);
    ASSERT_TRUE(camera_pixel);
    // Midpoint triangulation of the two rays recovers the point.
    const Eigen::Vector3d d1 = camera.unproject(*camera_pixel)->normalized();
    const Eigen::Vector3d o2 = camera_from_projector.translation;
    const Eigen::Vector3d d2 = (camera_from_projector.rotation * *ray).normalized();
    const double b = d1.dot(d2), d = d1.dot(-o2), e = d2.dot(-o2);
    const double s = (b * e - d) / (1 - b * b), t = (e - b * d) / (1 - b * b);
    const Eigen::Vector3d mid = 0.5 * (d1 * s + (o2 + d2 * t));
    EXPECT_NEAR((mid - in_camera).norm(), 0.0, 1e-8);
    EXPECT_NEAR((*projector.project(camera_from_projector.inverse() * mid) - projector_pixel).norm(), 0.0, 1e-6);
  }
}

TEST(CameraModel, ValidateNamesWhatIsWrong) {
  EXPECT_EQ(strong_lens().validate(), "");
  EXPECT_NE(CameraModel(0, 10, {1, 1, 0, 0, 0, 0, 0, 0, 0}).validate().find("size"), std::string::npos);
  EXPECT_NE(CameraModel(10, 10, {-1, 1, 0, 0, 0, 0, 0, 0, 0}).validate().find("focal"), std::string::npos);
  EXPECT_NE(CameraModel(10, 10, {1, 1, NAN, 0, 0, 0, 0, 0, 0}).validate().find("finite"), std::string::npos);
}

}  // namespace
}  // namespace facecap
