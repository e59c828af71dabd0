#pragma once
// The virtual rig as `facecap capture` drives it from sim://rig[?seed=N&size=WxH] (backend.h's
// options; target and expression do not apply: the flow seats the subject take by take): the
// still camera and the range finder on one world, with the hooks that seat the virtual subject for
// each take and stage the board for each calibration pose, writing the ground truth into the
// session's ground_truth/ as `facecap sim session` does.

#include <filesystem>
#include <memory>
#include <string>

#include "facecap/capture/photo_and_scan.h"
#include "facecap/devices/backend.h"
#include "facecap/sim/staging.h"
#include "facecap/structured_light/sequence.h"

namespace facecap::sim {

// Whether `uri` names the virtual rig.
bool is_sim_uri(const std::string& uri);

class SimCaptureRig {
 public:
  // Throws facecap::Error (usage) for a URI that is not sim://rig or has unknown options.
  SimCaptureRig(const std::string& uri, const std::filesystem::path& truth);
  SimCaptureRig(const SimCaptureRig&) = delete;
  SimCaptureRig& operator=(const SimCaptureRig&) = delete;

  capture::RigDevices devices() const;
  capture::CaptureHooks& take_hooks() { return takes_; }
  // The board's hooks for the calibration captures `name` ("calibration", "calibration_end").
  capture::CaptureHooks& board_hooks(const std::string& name);
  VirtualRig& rig() { return world_->rig(); }
  // What the range finder projects for every take and pose (the scanner's sequence).
  structured_light::PatternSequence sequence() const;

 private:
  std::filesystem::path truth_;
  std::shared_ptr<SimWorld> world_;
  std::unique_ptr<devices::Camera> photo_;
  devices::RangeFinderDevices range_;
  SessionStaging takes_;
  std::vector<Rigid3d> board_poses_;
  std::unique_ptr<BoardStaging> boards_;
};

}  // namespace facecap::sim
