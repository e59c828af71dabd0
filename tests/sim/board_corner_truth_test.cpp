// calib's board corners on the virtual rig's images against the truth: every corner the detector
// finds in a board photo (and in the range camera's white frame, and every projector corner from
// the decoded patterns) is compared with the true projection of that board corner through the
// true device model. The sim knows both; a bias here is a bias of the calibration.
//
// Why this matters more than the corners' noise: the poses of `facecap sim calib` are the same in
// every seed, so a fixed per-corner error (detector or render) is the same in every seed and
// moves the solved principal point and translations one way in all of them. Before the saddle fit
// and the band-limited print, these corners were 0.04 px RMS off (cornerSubPix's sub-pixel-phase
// error, and aliasing of the print on boards square to the image) and the 20-seed sweep's
// principal point was off by (-0.35, +0.55) px on average.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <map>

#include "facecap/calib/board_detector.h"
#include "facecap/calib/projector_calibration.h"
#include "facecap/sim/virtual_rig.h"
#include "facecap/structured_light/decode.h"

namespace facecap::sim {
namespace {

struct Residuals {
  std::vector<Eigen::Vector2d> at;     // true pixel
  std::vector<Eigen::Vector2d> error;  // found - true
  void add(const Eigen::Vector2d& truth, const Eigen::Vector2d& found) {
    at.push_back(truth);
    error.push_back(found - truth);
  }
  void add(const Residuals& o) {
    at.insert(at.end(), o.at.begin(), o.at.end());
    error.insert(error.end(), o.error.begin(), o.error.end());
  }
  Eigen::Vector2d mean() const {
    Eigen::Vector2d s = Eigen::Vector2d::Zero();
    for (const auto& e : error) s += e;
    return error.empty() ? s : Eigen::Vector2d(s / static_cast<double>(error.size()));
  }
  double rms() const {
    double s = 0;
    for (const auto& e : error) s += e.squaredNorm();
    return error.empty() ? 0 : std::sqrt(s / static_cast<double>(error.size()));
  }
  // The largest change of the error across the image (px per image width or height): the
  // least-squares slopes of error = a + B (pixel - centre) / size.
  double largest_slope(double width, double height) const {
    Eigen::MatrixXd a(static_cast<long>(at.size()), 3), b(static_cast<long>(at.size()), 2);
    for (size_t i = 0; i < at.size(); ++i) {
      a.row(static_cast<long>(i)) << 1, (at[i].x() - width / 2) / width, (at[i].y() - height / 2) / height;
      b.row(static_cast<long>(i)) = error[i].transpose();
    }
    const Eigen::MatrixXd fit = a.colPivHouseholderQr().solve(b);
    return fit.bottomRows(2).cwiseAbs().maxCoeff();
  }
};

SimOptions demo_size_options() {
  SimOptions o;  // what `facecap sim calib --size 640x512` renders: defocus and sensor noise on
  o.rig.set_camera_size(640, 512);
  return o;
}

// The true pixel of every corner `obs` lists, for a device at rig_from_device.
Residuals compare(const calib::BoardObservation& obs, const std::map<int, Eigen::Vector3d>& board_points,
                  const RigDevice& device, const Rigid3d& rig_from_board) {
  Residuals r;
  const Rigid3d device_from_board = device.rig_from_device.inverse() * rig_from_board;
  for (size_t k = 0; k < obs.size(); ++k) {
    const auto truth = device.model.project(device_from_board * board_points.at(obs.ids[k]));
    if (truth) r.add(*truth, obs.pixels[k]);
  }
  return r;
}

std::map<int, Eigen::Vector3d> corner_positions(const calib::BoardSpec& spec) {
  std::map<int, Eigen::Vector3d> out;
  for (const auto& p : calib::board_corners(spec)) out[p.id] = p.position;
  return out;
}

TEST(BoardCornerTruth, PhotoCornersHaveNoBias) {
  const SimOptions o = demo_size_options();
  VirtualRig vr(o);
  const calib::BoardDetector detector(o.board);
  calib::BoardDetectorOptions subpix_only;
  subpix_only.saddle_fit = false;
  const calib::BoardDetector plain(o.board, subpix_only);
  const auto points = corner_positions(o.board);
  const RigDevice& photo = vr.rig().require("photo");
  const auto poses = vr.board_poses();
  Residuals all, all_plain;
  double worst_pose_rms = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    const cv::Mat image = vr.photo(vr.board_surface(poses[i], 0.0), 100 + i);
    const Residuals r = compare(detector.detect(image), points, photo, poses[i]);
    const Residuals p = compare(plain.detect(image), points, photo, poses[i]);
    std::printf("pose %2zu: %zu corners, mean (%+.4f, %+.4f) rms %.4f px; cornerSubPix alone rms %.4f px\n", i,
                r.error.size(), r.mean().x(), r.mean().y(), r.rms(), p.rms());
    EXPECT_GE(r.error.size(), 40u) << "pose " << i;  // the whole board is in view in every pose
    worst_pose_rms = std::max(worst_pose_rms, r.rms());
    all.add(r);
    all_plain.add(p);
  }
  const double slope = all.largest_slope(640, 512);
  std::printf("photo: %zu corners, mean (%+.4f, %+.4f) rms %.4f px, worst pose %.4f px, largest slope %.4f px; "
              "cornerSubPix alone: mean (%+.4f, %+.4f) rms %.4f px\n",
              all.error.size(), all.mean().x(), all.mean().y(), all.rms(), worst_pose_rms, slope, all_plain.mean().x(),
              all_plain.mean().y(), all_plain.rms());
  // A shift common to all corners is a principal point shift one for one: 0.005 px is 1 % of
  // the 0.5 px target of docs/accuracy.md (measured: under 0.001 px).
  EXPECT_LT(std::abs(all.mean().x()), 0.005);
  EXPECT_LT(std::abs(all.mean().y()), 0.005);
  // Nor may the error change across the image (what a wrong distortion or principal point
  // would do): under 0.005 px per image width (measured: ~0.002).
  EXPECT_LT(slope, 0.005);
  // The fixed per-corner error enters the solve like noise of that size, but the same in every
  // seed: 0.015 px RMS (measured 0.007 with the sensor's noise; 0.04 with cornerSubPix alone or
  // an aliased print) keeps the principal point's share well under the 0.5 px target. The worst
  // pose checks the boards square to the image, where the print's aliasing showed (0.039 px).
  EXPECT_LT(all.rms(), 0.015);
  EXPECT_LT(worst_pose_rms, 0.02);
  // And the fit must earn its place over cornerSubPix alone (measured: 6x better).
  EXPECT_LT(all.rms(), 0.5 * all_plain.rms());
}

TEST(BoardCornerTruth, RangeCameraAndProjectorCornersHaveNoBias) {
  const SimOptions o = demo_size_options();
  VirtualRig vr(o);
  const calib::BoardDetector detector(o.board);
  const auto points = corner_positions(o.board);
  const RigDevice& camera = vr.rig().require("range_camera");
  const RigDevice& projector = vr.rig().require("range_projector");
  const auto poses = vr.board_poses();
  const int white = vr.sequence().find(structured_light::PatternKind::white);
  ASSERT_GE(white, 0);
  Residuals cam_all, proj_all, proj_from_true_all;
  // Four of the twelve poses (a scan is 42 frames): frontal, tilted about both axes, steeply
  // pitched, turned (the worst projector pose).
  for (const size_t i : {size_t{0}, size_t{1}, size_t{5}, size_t{8}}) {
    // At the exposure `facecap sim calib` uses for the board (the white paper does not clip).
    const auto frames = vr.scan(vr.board_surface(poses[i], 0.0), 200 + i, nullptr, 0.45);
    const calib::BoardObservation cam_obs = detector.detect(frames[static_cast<size_t>(white)]);
    const Residuals cam = compare(cam_obs, points, camera, poses[i]);
    const structured_light::Decoded decoded = structured_light::decode(vr.sequence(), frames);
    const calib::BoardObservation proj_obs = calib::projector_corners(
        cam_obs, {decoded.column, decoded.row}, projector.model.width(), projector.model.height());
    const Residuals proj = compare(proj_obs, points, projector, poses[i]);
    // The local homographies alone: the same from the true camera corners.
    calib::BoardObservation true_obs = cam_obs;
    for (size_t k = 0; k < cam.at.size(); ++k) true_obs.pixels[k] = cam.at[k];
    const Residuals proj_from_true =
        compare(calib::projector_corners(true_obs, {decoded.column, decoded.row}, projector.model.width(),
                                         projector.model.height()),
                points, projector, poses[i]);
    std::printf("pose %2zu: range camera %zu corners, mean (%+.4f, %+.4f) rms %.4f px; projector %zu, mean (%+.4f, "
                "%+.4f) rms %.4f px (from the true camera corners: rms %.4f)\n",
                i, cam.error.size(), cam.mean().x(), cam.mean().y(), cam.rms(), proj.error.size(), proj.mean().x(),
                proj.mean().y(), proj.rms(), proj_from_true.rms());
    EXPECT_GE(proj.error.size(), 30u) << "pose " << i;
    cam_all.add(cam);
    proj_all.add(proj);
    proj_from_true_all.add(proj_from_true);
  }
  std::printf("range camera: mean (%+.4f, %+.4f) rms %.4f px; projector: mean (%+.4f, %+.4f) rms %.4f px, from the "
              "true camera corners rms %.4f px\n",
              cam_all.mean().x(), cam_all.mean().y(), cam_all.rms(), proj_all.mean().x(), proj_all.mean().y(),
              proj_all.rms(), proj_from_true_all.rms());
  // The range camera as the photo camera, with room for its noisier sensor (measured: mean under
  // 0.001 px, rms 0.012 px; 0.008 px without noise, 0.047 px before the fix).
  EXPECT_LT(cam_all.mean().cwiseAbs().maxCoeff(), 0.005);
  EXPECT_LT(cam_all.rms(), 0.02);
  // The projector's corners come from Gray codes (whole projector pixels) fitted over a window:
  // 0.06 px RMS measured on these poses (0.10 before the camera corners were fixed; 0.058 from the
  // true camera corners, so what is left is the local homographies'). A common shift of 0.02 px
  // would move the projector's principal point by about as much, a tenth of its 0.3 px sigma.
  EXPECT_LT(proj_all.mean().cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LT(proj_all.rms(), 0.08);
}

}  // namespace
}  // namespace facecap::sim
