#include "projector_sight.h"

#include <cmath>

namespace facecap::test {

RangeProjectorSight::RangeProjectorSight(const Rig& rig)
    : camera_(rig.require("range_camera").model),
      projector_(rig.require("range_projector").model),
      projector_from_camera_(rig.require("range_projector").rig_from_device.inverse() *
                             rig.require("range_camera").rig_from_device) {}

std::optional<ProjectorSight> RangeProjectorSight::at(int x, int y, double z) const {
  if (!std::isfinite(z)) return std::nullopt;
  const auto ray = camera_.unproject({double(x), double(y)});  // z = 1
  if (!ray) return std::nullopt;
  const Eigen::Vector3d point = projector_from_camera_ * (*ray * z);
  const auto pixel = projector_.project(point);
  if (!pixel || !projector_.in_image(*pixel)) return std::nullopt;
  return ProjectorSight{point, *pixel};
}

}  // namespace facecap::test
