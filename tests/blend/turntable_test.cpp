// Turntable views (turntable.h): the strip's layout, its middle view against the single view, the
// sweep's ends turning the face away, and the errors of bad options.
#include <gtest/gtest.h>

#include <cmath>

#include "facecap/blend/turntable.h"
#include "facecap/core/error.h"

namespace facecap::blend {
namespace {

// A square facing the camera 1 m ahead, half red half blue.
Mesh facing_square() {
  Mesh m;
  m.positions.resize(3, 4);
  m.uvs.resize(2, 4);
  const float h = 0.2f;
  m.positions << -h, h, h, -h, -h, -h, h, h, 1, 1, 1, 1;
  m.uvs << 0, 1, 1, 0, 0, 0, 1, 1;
  m.triangles.resize(3, 2);
  m.triangles.col(0) << 0, 1, 2;
  m.triangles.col(1) << 0, 2, 3;
  return m;
}

// Pixels of the square (the background is black).
int lit_pixels(const cv::Mat& view) {
  std::vector<cv::Mat> channels;
  cv::split(view, channels);
  const cv::Mat brightest = cv::max(channels[0], cv::max(channels[1], channels[2]));
  return cv::countNonZero(brightest > 64);
}

TEST(Turntable, ViewsSideBySideWithTheMiddleOneUnturned) {
  cv::Mat texture(32, 32, CV_8UC3, cv::Scalar(0, 0, 255));
  texture(cv::Rect(16, 0, 16, 32)).setTo(cv::Scalar(255, 0, 0));
  const Mesh mesh = facing_square();
  const Viewpoint view{CameraModel(160, 120, {150, 150, 79.5, 59.5, 0, 0, 0, 0, 0}), Rigid3d::identity()};
  TurntableOptions options;
  options.render.shading = false;
  options.render.background = cv::Scalar(0, 0, 0);
  const cv::Mat single = render_turntable(mesh, texture, view, options);
  ASSERT_EQ(single.size(), cv::Size(160, 120));
  options.views = 3;
  const cv::Mat strip = render_turntable(mesh, texture, view, options);
  ASSERT_EQ(strip.size(), cv::Size(480, 120));
  // The middle view of a symmetric sweep is the unturned one, pixel for pixel.
  EXPECT_EQ(cv::norm(strip(cv::Rect(160, 0, 160, 120)), single, cv::NORM_INF), 0);
  // At +-60 degrees the square shows about half its width: fewer lit pixels than face on.
  const int front = lit_pixels(single);
  EXPECT_GT(front, 1000);
  EXPECT_LT(lit_pixels(strip(cv::Rect(0, 0, 160, 120)).clone()), 0.7 * front);
  EXPECT_LT(lit_pixels(strip(cv::Rect(320, 0, 160, 120)).clone()), 0.7 * front);
}

TEST(Turntable, BadOptionsAreUsageErrors) {
  const Mesh mesh = facing_square();
  const cv::Mat texture(8, 8, CV_8UC3, cv::Scalar::all(200));
  const Viewpoint view{CameraModel(64, 48, {60, 60, 31.5, 23.5, 0, 0, 0, 0, 0}), Rigid3d::identity()};
  TurntableOptions no_views, no_yaw;
  no_views.views = 0;
  no_yaw.views = 3;
  no_yaw.yaw_deg = std::nan("");
  for (const TurntableOptions& bad : {no_views, no_yaw}) {
    try {
      render_turntable(mesh, texture, view, bad);
      FAIL() << "accepted views " << bad.views << ", yaw " << bad.yaw_deg;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::usage);
    }
  }
}

TEST(Turntable, WithoutAPhotoCameraTheNeutralIsFramed) {
  const Mesh mesh = facing_square();
  const Viewpoint framed = view_from(std::nullopt, mesh, 96);
  EXPECT_EQ(framed.camera.width(), 96);
  EXPECT_EQ(framed.camera.height(), 96);
  const Viewpoint photo{CameraModel(1280, 1024, {2400, 2400, 639.5, 511.5, 0, 0, 0, 0, 0}), Rigid3d::identity()};
  const Viewpoint scaled = view_from(photo, mesh, 640);
  EXPECT_EQ(std::max(scaled.camera.width(), scaled.camera.height()), 640);
}

}  // namespace
}  // namespace facecap::blend
