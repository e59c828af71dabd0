#pragma once
// Where a rig's range projector meets what its range camera sees: from a camera pixel and its true
// depth, the surface point in the projector's frame and the projector pixel on it. Accuracy tests
// count only the pixels the projector lights, since no decoder can decode the others.

#include <Eigen/Core>
#include <optional>

#include "facecap/core/rig.h"

namespace facecap::test {

struct ProjectorSight {
  Eigen::Vector3d point;  // the surface point, projector frame, metres
  Eigen::Vector2d pixel;  // the projector pixel through it, inside the projector's image
};

class RangeProjectorSight {
 public:
  // The rig's range_camera and range_projector. Throws facecap::Error (inconsistent) when one is missing.
  explicit RangeProjectorSight(const Rig& rig);

  // For camera pixel (x, y) seeing depth `z` (range camera frame, metres): nothing when z is not
  // finite, the pixel has no ray, or the point falls outside the projector's image.
  std::optional<ProjectorSight> at(int x, int y, double z) const;

  const CameraModel& camera() const { return camera_; }
  const CameraModel& projector() const { return projector_; }

 private:
  CameraModel camera_, projector_;
  Rigid3d projector_from_camera_;
};

}  // namespace facecap::test
