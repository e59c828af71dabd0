#pragma once
// The whole rig in one joint Ceres problem: every device's intrinsics, its pose in the rig
// (rig_from_device; the first device, the photo camera, is the rig frame and stays fixed) and the
// board's pose at every capture (rig_from_board), over every corner every device saw. Seeded from
// per-device calibrations (calibrate_camera) and their per-view poses.

#include <string>
#include <vector>

#include "facecap/calib/board.h"
#include "facecap/calib/board_detector.h"
#include "facecap/calib/camera_calibration.h"
#include "facecap/calib/rig_check.h"
#include "facecap/core/error.h"
#include "facecap/core/rig.h"

namespace facecap::calib {

struct RigDeviceInput {
  std::string name;  // "photo", "range_camera", "range_projector"
  DeviceKind kind = DeviceKind::camera;
  int width = 0;
  int height = 0;
  CameraCalibrationOptions intrinsics;  // what to fix when this device is solved alone and jointly
  // One observation per pose (empty when the device did not see the board at that pose).
  std::vector<BoardObservation> poses;
};

struct RigCalibrationOptions {
  double huber_px = 1.0;
  double outlier_sigmas = 5.0;
  double min_outlier_px = 1.0;
  int max_iterations = 200;
  int min_poses = 3;  // poses the reference device (devices[0]) must see
  // A held board bends (a millimetre at its centre is common): solve each pose's bend (a bow
  // along each axis and their product, see internal/reprojection.h) instead of assuming it flat.
  // Left flat, a bend biases the focal lengths and the extrinsics, since the devices see the
  // bulge from different sides. Off by default: for a truly flat (e.g. glass) board the three
  // extra parameters per pose only cost precision (the principal point most); `calib rig`
  // turns it on, as hand-held boards bend.
  bool solve_board_bow = false;
  int min_corners_for_bow = 24;  // corners (all devices, two or more seeing 8+) for its bend to be solved

  bool IsValid(std::string* error) const;
};

struct RigDeviceReport {
  RigDevice device;  // model, rig_from_device, params_stddev, pose_stddev, rms_reprojection_px
  int corners = 0;
  int outliers = 0;
  std::vector<double> pose_rms_px;  // per pose (NaN where the device saw nothing)
  std::vector<CornerResidual> residuals;  // every inlier corner: pose, observed pixel, residual
  std::array<double, 81> covariance{};    // intrinsics, row-major (infinite diagonal if unknown)
  CameraCalibrationSummary seed;    // its own calibration, the joint solve's starting point
};

struct RigCalibrationSummary {
  bool usable = false;
  std::string message;
  // When not usable, what kind of failure it is (docs/errors.md): malformed when the observations
  // hold too little to seed the solve (a device's own calibration, poses the devices share),
  // check_failed when the joint solve ran and did not converge (the message carries Ceres' summary).
  ErrorKind failure = ErrorKind::check_failed;
  std::vector<RigDeviceReport> devices;
  std::vector<Rigid3d> rig_from_board;  // per pose (identity where the reference did not see it)
  std::vector<bool> pose_used;
  double rms_px = 0;
  int iterations = 0;

  Rig rig() const;  // the devices as a rig file holds them
  std::string FullReport() const;
  // Throws facecap::Error of kind `failure`, "SUBJECT: rig calibration failed: MESSAGE", when not
  // usable.
  void require_usable(const std::string& subject) const;
};

// Throws facecap::Error: usage (invalid options), inconsistent (devices with different pose
// counts, or an observation whose size is not its device's). Solve failures come back as
// usable = false with the reason and its kind (require_usable() turns that into the error).
RigCalibrationSummary calibrate_rig(const BoardSpec& board, const std::vector<RigDeviceInput>& devices,
                                    const RigCalibrationOptions& options = {});

}  // namespace facecap::calib
