#pragma once
// How well a rig file explains captures it was not solved from: the board is posed from the
// photo camera's corners (PnP with the rig's photo intrinsics), then every other device's corners
// are predicted through the rig's extrinsics and compared with what it saw (px), and the board
// corners triangulated by the range finder (range camera ray x projector ray) are compared with
// the same corners posed from the photo (mm).

#include <string>
#include <vector>

#include "facecap/calib/board.h"
#include "facecap/calib/captures.h"
#include "facecap/calib/board_detector.h"
#include "facecap/core/rig.h"

namespace facecap::calib {

struct RigCheckOptions {
  double max_reprojection_px = 1.0;  // RMS per device over all poses
  double max_range_mm = 1.0;         // RMS of range-vs-photo corner distances

  bool IsValid(std::string* error) const;
};

struct CornerResidual {
  int pose = 0;
  Eigen::Vector2d pixel;     // observed
  Eigen::Vector2d residual;  // observed - predicted
};

struct DeviceCheck {
  std::string name;
  int width = 0, height = 0;
  std::vector<CornerResidual> residuals;
  std::vector<double> pose_rms_px;  // NaN where the device saw nothing
  double rms_px = 0;
};

struct RigCheckSummary {
  std::vector<std::string> pose_names;
  std::vector<bool> pose_checked;  // false when the photo did not see enough of the board
  std::vector<DeviceCheck> devices;  // photo, range_camera, range_projector
  std::vector<double> range_errors_mm;  // every triangulated corner
  double range_rms_mm = 0, range_max_mm = 0;
  bool passed = false;
  std::string failure;  // one line when not passed

  std::string FullReport() const;
};

// `rig` must hold photo, range_camera and range_projector, and `pose_names` name `poses` one to one
// (facecap::Error inconsistent otherwise).
RigCheckSummary check_rig(const BoardSpec& board, const Rig& rig, const std::vector<std::string>& pose_names,
                          const std::vector<PoseObservations>& poses, const RigCheckOptions& options = {});

}  // namespace facecap::calib
