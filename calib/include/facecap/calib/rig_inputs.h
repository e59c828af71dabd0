#pragma once
// From calibration captures to the joint solve's inputs: what every device of the standard rig
// (photo, range_camera, range_projector) saw at every pose, as calibrate_rig takes it. `calib rig`,
// `calib check` and capture all read captures through here.

#include <string>
#include <vector>

#include "facecap/calib/captures.h"
#include "facecap/calib/rig_calibration.h"

namespace facecap::calib {

// Every pose's observations, with progress. Each pose's scan is checked first (check_scan), so an
// incomplete pose fails at once, naming it, before any pose is decoded. Throws what check_scan and
// observe_pose throw.
std::vector<PoseObservations> observe_poses(const BoardSpec& board, const Captures& captures,
                                            int default_projector_width, int default_projector_height);

// The standard rig's three devices, each with its observation of every pose. k3 is held at 0: it
// needs wide-angle views to be determined. Throws facecap::Error (inconsistent) naming the pose
// where a device's image size differs from the first pose's.
std::vector<RigDeviceInput> standard_rig_inputs(const Captures& captures, const std::vector<PoseObservations>& observed);

}  // namespace facecap::calib
