// The virtual rig's board photos are geometrically true: calibrating the photo camera from them
// with calib/ (detection + Ceres) gives back the true intrinsics.
#include <gtest/gtest.h>

#include "facecap/calib/board_detector.h"
#include "facecap/calib/camera_calibration.h"
#include "facecap/sim/virtual_rig.h"

namespace facecap::sim {
namespace {

TEST(SimBoards, PhotoCameraCalibratesBackToTheTrueIntrinsics) {
  SimOptions o;  // full size, with noise: what `facecap sim calib` writes
  VirtualRig vr(o);
  const calib::BoardDetector detector(o.board);
  std::vector<calib::CalibrationView> views;
  const auto poses = vr.board_poses();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const cv::Mat photo = vr.photo(vr.board_surface(poses[i], 0.0), 100 + i);
    views.push_back({"pose " + std::to_string(i), detector.detect(photo)});
  }
  calib::CameraCalibrationOptions co;
  co.cross_validate = false;
  co.judge_views = false;
  const CameraModel& truth = vr.rig().require("photo").model;
  const auto summary = calib::calibrate_camera(o.board, views, truth.width(), truth.height(), co);
  ASSERT_TRUE(summary.usable) << summary.message;
  std::printf("sim board calibration: rms %.3f px, fx %.2f (true %.2f), cx %.2f (true %.2f), k1 %.4f (true %.4f)\n",
              summary.rms_px, summary.model.fx(), truth.fx(), summary.model.cx(), truth.cx(),
              summary.model.params()[CameraModel::kK1], truth.params()[CameraModel::kK1]);
  // Noise-level residuals (a sharp, noisy 8-bit render gives corners to ~0.1 px), and the true
  // focal length to 0.1 % and principal point to 2 px (measured: 0.005 px, 0.003 %, 0.04 px; 0.035 px and 0.6 px with cornerSubPix alone): a renderer with a lens or pixel-centre
  // error of a pixel would miss these by far.
  EXPECT_LT(summary.rms_px, 0.15);
  EXPECT_NEAR(summary.model.fx(), truth.fx(), 0.001 * truth.fx());
  EXPECT_NEAR(summary.model.fy(), truth.fy(), 0.001 * truth.fy());
  EXPECT_NEAR(summary.model.cx(), truth.cx(), 2.0);
  EXPECT_NEAR(summary.model.cy(), truth.cy(), 2.0);
  // Distortion: compare what it does, not the correlated coefficients: the displacement at the
  // image corner differs by less than a pixel.
  const Eigen::Vector3d corner_ray(truth.width() / 2.0 / truth.fx(), truth.height() / 2.0 / truth.fy(), 1.0);
  const auto a = truth.project(corner_ray), b = summary.model.project(corner_ray);
  ASSERT_TRUE(a && b);
  EXPECT_LT((*a - *b).norm(), 1.0);
}

}  // namespace
}  // namespace facecap::sim
