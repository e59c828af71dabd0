#include "facecap/sim/capture_rig.h"

#include "facecap/sim/backend.h"
#include "facecap/sim/recordings.h"
#include "seeds.h"

namespace facecap::sim {

bool is_sim_uri(const std::string& uri) { return uri.rfind("sim://", 0) == 0; }

SimCaptureRig::SimCaptureRig(const std::string& uri, const std::filesystem::path& truth)
    : truth_(truth),
      world_(std::make_shared<SimWorld>(std::make_unique<VirtualRig>(sim_options_from_uri(uri)), uri)),
      photo_(open_sim_photo_camera(world_)),
      range_(open_sim_range_finder(world_)),
      takes_(world_->rig(), *world_, truth),
      board_poses_(world_->rig().board_poses()) {}

capture::RigDevices SimCaptureRig::devices() const { return {photo_.get(), range_.camera.get(), range_.projector.get()}; }

capture::CaptureHooks& SimCaptureRig::board_hooks(const std::string& name) {
  // The start's poses draw the noise `facecap sim session` draws for them; the end's their own.
  const std::uint64_t seed = mix_seed(rig().options().seed, name == "calibration" ? 99 : 98);
  boards_ = std::make_unique<BoardStaging>(rig(), *world_, board_poses_, seed, truth_ / name);
  return *boards_;
}

structured_light::PatternSequence SimCaptureRig::sequence() const { return session_scan_sequence(world_->rig()); }

}  // namespace facecap::sim
