// The fitting's inputs (fusion/range_surface.h, fusion/fitting.h) on synthetic data: a tilted plane
// seen through a distorting lens, and the errors bad inputs raise.

#include <gtest/gtest.h>

#include <cmath>

#include "facecap/core/error.h"
#include "facecap/fusion/fitting.h"

namespace facecap::fusion {
namespace {

CameraModel lens() { return CameraModel(320, 256, {600, 600, 159.5, 127.5, -0.12, 0.05, 0.0005, -0.0003, 0}); }

// The plane n.x = d, with n tilted 20 degrees about y, 0.7 m in front of the camera.
const Eigen::Vector3d kNormal = Eigen::Vector3d(std::sin(0.35), 0, -std::cos(0.35));
constexpr double kOffset = -0.7 * 0.9393727128473789;  // n.(0, 0, 0.7)

Eigen::Vector3d on_plane(const Eigen::Vector3d& ray) { return ray * (kOffset / kNormal.dot(ray)); }

cv::Mat plane_depth(const CameraModel& camera) {
  cv::Mat depth(camera.height(), camera.width(), CV_32F);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) depth.at<float>(y, x) = static_cast<float>(on_plane(*camera.unproject({x, y})).z());
  return depth;
}

// `off_ray_px`: how far from the sampled pixel's ray the point may lie (0.5 px for a map from
// points, which keeps them where they are).
void expect_on_plane(const RangeSurface& surface, const CameraModel& camera, double off_ray_px) {
  // Samples between pixel centres: the point map is interpolated linearly across a curved ray
  // pattern, which leaves a few micrometres off the plane; the normal within 0.5 degrees.
  int checked = 0;
  for (double y = 20.3; y < 236; y += 37.1) {
    for (double x = 20.7; x < 300; x += 41.3) {
      const auto s = surface.sample({x, y});
      ASSERT_TRUE(s) << x << ", " << y;
      EXPECT_LT(std::abs(kNormal.dot(s->point) - kOffset), 2e-5);
      EXPECT_GT(s->normal.dot(kNormal), std::cos(0.5 * M_PI / 180));
      const auto pixel = camera.project(s->point);
      ASSERT_TRUE(pixel);
      EXPECT_LT((*pixel - Eigen::Vector2d(x, y)).norm(), off_ray_px);
      ++checked;
    }
  }
  EXPECT_GT(checked, 30);
}

TEST(FittingRangeSurface, DepthMapOfAPlane) {
  const CameraModel camera = lens();
  const RangeSurface surface = RangeSurface::from_depth(plane_depth(camera), camera);
  EXPECT_EQ(surface.point_count(), 320L * 256);
  expect_on_plane(surface, camera, 0.05);
}

TEST(FittingRangeSurface, PointsOfAPlaneWithHoles) {
  // Points at 1.3 samples per pixel, shifted off the pixel centres; a 20 px square cut out stays a
  // hole (not filled over), while the scattered pixels no point lands in are filled.
  const CameraModel camera = lens();
  std::vector<Eigen::Vector3f> points;
  for (double y = -10; y < 266; y += 0.77)
    for (double x = -10; x < 330; x += 0.77) {
      if (x > 100 && x < 120 && y > 100 && y < 120) continue;
      if (const auto ray = camera.unproject({x + 0.21, y + 0.37})) points.push_back(on_plane(*ray).cast<float>());
    }
  Eigen::Matrix3Xf cloud(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) cloud.col(static_cast<Eigen::Index>(i)) = points[i];
  const RangeSurface surface = RangeSurface::from_points(cloud, camera);
  expect_on_plane(surface, camera, 0.75);
  EXPECT_FALSE(surface.sample({110, 110}));
  EXPECT_TRUE(std::isnan(surface.depth().at<float>(110, 110)));
}

TEST(FittingRangeSurface, RefusesADepthMapOfAnotherSize) {
  const CameraModel camera = lens();
  try {
    RangeSurface::from_depth(cv::Mat(100, 100, CV_32F, cv::Scalar(0.7)), camera);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::inconsistent);
  }
}

TEST(FittingOptions, SayWhatIsWrong) {
  FitOptions options;
  std::string why;
  EXPECT_TRUE(options.IsValid(&why));
  options.scan_sigma_m = 0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("scan_sigma_m"), std::string::npos);
  options = FitOptions{};
  options.rounds = 0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("rounds"), std::string::npos);
}

ErrorKind fit_error(const FitInputs& in, const FitOptions& options = {}) {
  static const StandardWireframe wireframe = load_standard_wireframe();
  try {
    fit_wireframe(wireframe, in, options);
  } catch (const Error& e) {
    return e.kind();
  }
  return ErrorKind::internal;  // no error: the caller's expectation fails with this kind
}

TEST(FittingInputs, BadInputsAreRefused) {
  const CameraModel camera = lens();
  const RangeSurface surface = RangeSurface::from_depth(plane_depth(camera), camera);
  FitInputs in;
  in.camera = camera;
  in.photo = cv::Mat(256, 320, CV_8UC3, cv::Scalar::all(128));
  in.range = &surface;
  // No valid landmark.
  EXPECT_EQ(fit_error(in), ErrorKind::inconsistent);
  // Invalid options come first.
  FitOptions bad;
  bad.threads = 0;
  EXPECT_EQ(fit_error(in, bad), ErrorKind::usage);
  // A photo of another size than the camera.
  for (int l = 0; l < 68; ++l) in.landmarks.valid[l] = true, in.landmarks.pixels[l] = {100 + l, 80 + (l * 7) % 60};
  in.photo = cv::Mat(100, 100, CV_8UC3);
  EXPECT_EQ(fit_error(in), ErrorKind::inconsistent);
  // No range surface.
  in.photo = cv::Mat(256, 320, CV_8UC3, cv::Scalar::all(128));
  in.range = nullptr;
  EXPECT_EQ(fit_error(in), ErrorKind::inconsistent);
  // A neutral fit without the neutral's photo.
  in.range = &surface;
  FitResult neutral;
  in.neutral = &neutral;
  EXPECT_EQ(fit_error(in), ErrorKind::inconsistent);
}

}  // namespace
}  // namespace facecap::fusion
