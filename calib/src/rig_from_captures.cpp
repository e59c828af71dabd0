#include "facecap/calib/rig_from_captures.h"

#include "facecap/calib/captures.h"
#include "facecap/calib/rig_inputs.h"
#include "facecap/calib/rig_update.h"

namespace facecap::calib {

RigFromCaptures solve_rig_from_captures(const std::filesystem::path& board_file, const std::filesystem::path& captures_dir,
                                        int projector_width, int projector_height) {
  const BoardSpec spec = read_board_file(board_file);
  const Captures captures = read_captures(captures_dir);
  const auto observed = observe_poses(spec, captures, projector_width, projector_height);
  const std::vector<RigDeviceInput> devices = standard_rig_inputs(captures, observed);
  RigCalibrationOptions options;
  options.solve_board_bow = true;
  RigFromCaptures out;
  out.poses = static_cast<int>(captures.poses.size());
  out.summary = calibrate_rig(spec, devices, options);
  if (!out.summary.usable) return out;
  out.rig = out.summary.rig();
  drop_undetermined_sigmas(out.rig);
  stamp_provenance(out.rig, "facecap calib rig (" + std::to_string(out.poses) + " poses of " + captures_dir.string() + ")");
  return out;
}

}  // namespace facecap::calib
