#pragma once
// The whole rig solved from a folder of calibration captures (docs/formats.md "Calibration
// captures"), as `facecap calib rig` solves it and as `facecap build` solves a session's own rig
// when it is given none: every pose's board detected in every device, the devices' inputs, one
// joint solve with the board's bend (hand-held boards bend; the virtual rig's do too).

#include <filesystem>

#include "facecap/calib/rig_calibration.h"
#include "facecap/core/rig.h"

namespace facecap::calib {

struct RigFromCaptures {
  RigCalibrationSummary summary;
  // When summary.usable: the solved rig, sigmas the captures do not determine dropped, its
  // provenance naming the captures.
  Rig rig;
  int poses = 0;
};

// `board_file`: the board's YAML; `projector_width/height`: the projector's size where a pose's
// scan does not say it. Throws facecap::Error as read_board_file, read_captures and observe_poses
// do (file_not_found, malformed, inconsistent: each names the file); a solve that fails comes back
// with summary.usable false (summary.require_usable() throws its error).
RigFromCaptures solve_rig_from_captures(const std::filesystem::path& board_file, const std::filesystem::path& captures_dir,
                                        int projector_width = 1024, int projector_height = 768);

}  // namespace facecap::calib
