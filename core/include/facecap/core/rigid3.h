#pragma once
// Rigid transforms, named by what they map: `rig_from_camera` takes a point given in the camera
// frame to the rig frame, so `a_from_b * b_from_c` is `a_from_c` and names chain left to right.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace facecap {

struct Rigid3d {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3d() = default;
  Rigid3d(const Eigen::Quaterniond& r, const Eigen::Vector3d& t) : rotation(r.normalized()), translation(t) {}

  static Rigid3d identity() { return {}; }

  // From a 4x4 homogeneous matrix. Empty `why` on success; otherwise the reason it is not rigid
  // (non-orthonormal rotation beyond `tolerance`, reflection, bad bottom row, non-finite values).
  static Rigid3d from_matrix(const Eigen::Matrix4d& m, std::string* why, double tolerance = 1e-6);

  Eigen::Matrix4d matrix() const;
  Rigid3d inverse() const;

  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const { return rotation * point + translation; }
  Rigid3d operator*(const Rigid3d& b_from_c) const {
    return Rigid3d(rotation * b_from_c.rotation, rotation * b_from_c.translation + translation);
  }

  // Angle of the rotation in radians, in [0, pi].
  double angle() const;
};

// Rotation angle between two transforms in radians and distance between their translations:
// the figures that accuracy tests compare with their tolerances.
double rotation_error(const Rigid3d& a, const Rigid3d& b);
double translation_error(const Rigid3d& a, const Rigid3d& b);

}  // namespace facecap
