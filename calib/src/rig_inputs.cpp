#include "facecap/calib/rig_inputs.h"

#include "facecap/core/error.h"
#include "facecap/core/progress.h"

namespace facecap::calib {

std::vector<PoseObservations> observe_poses(const BoardSpec& board, const Captures& captures,
                                            int default_projector_width, int default_projector_height) {
  for (const auto& pose : captures.poses) check_scan(pose.range_dir, default_projector_width, default_projector_height);
  std::vector<PoseObservations> out;
  Progress progress("detecting and decoding poses", captures.poses.size());
  for (const auto& pose : captures.poses) {
    out.push_back(observe_pose(board, pose, default_projector_width, default_projector_height));
    progress.step();
  }
  progress.done();
  return out;
}

std::vector<RigDeviceInput> standard_rig_inputs(const Captures& captures, const std::vector<PoseObservations>& observed) {
  std::vector<RigDeviceInput> devices(3);
  devices[0].name = "photo";
  devices[1].name = "range_camera";
  devices[2].name = "range_projector";
  devices[2].kind = DeviceKind::projector;
  for (auto& d : devices) d.intrinsics.fix_k3();
  for (std::size_t p = 0; p < observed.size(); ++p) {
    const PoseObservations& o = observed[p];
    const BoardObservation* seen[3] = {&o.photo, &o.range_camera, &o.range_projector};
    for (std::size_t d = 0; d < 3; ++d) {
      RigDeviceInput& dev = devices[d];
      // The projector's "image" is the projector itself: its size comes from the scan's sequence.
      const int width = d == 2 ? o.projector_width : seen[d]->image_width;
      const int height = d == 2 ? o.projector_height : seen[d]->image_height;
      if (p == 0) {
        dev.width = width;
        dev.height = height;
      } else if (width != dev.width || height != dev.height) {
        throw Error(ErrorKind::inconsistent, captures.poses[p].name,
                    dev.name + " size differs from pose " + captures.poses[0].name + "'s");
      }
      dev.poses.push_back(*seen[d]);
    }
  }
  return devices;
}

}  // namespace facecap::calib
