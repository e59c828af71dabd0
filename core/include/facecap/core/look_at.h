#pragma once
// Aiming a device: the pose of a camera or projector placed at one point and pointed at another.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "facecap/core/rigid3.h"

namespace facecap {

// `parent_from_device` for a device at `position` whose optical axis points at `target`, both in
// the parent frame (a rig's). Device axes as everywhere (docs/architecture.md): z forward, towards
// the target; x right, perpendicular to the parent's y axis (no roll); y down, on the same side as
// the parent's +y. Undefined when the target lies straight along the parent's y axis from the
// position.
inline Rigid3d looking_at(const Eigen::Vector3d& position, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - position).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z).normalized();
  Eigen::Matrix3d parent_from_device;
  parent_from_device.col(0) = x;
  parent_from_device.col(1) = z.cross(x);
  parent_from_device.col(2) = z;
  return Rigid3d(Eigen::Quaterniond(parent_from_device), position);
}

}  // namespace facecap
