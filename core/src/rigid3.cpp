#include "facecap/core/rigid3.h"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

namespace facecap {

Rigid3d Rigid3d::from_matrix(const Eigen::Matrix4d& m, std::string* why, double tolerance) {
  why->clear();
  if (!m.allFinite()) {
    *why = "matrix has non-finite entries";
    return {};
  }
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > tolerance) {
    *why = "bottom row must be 0 0 0 1";
    return {};
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double off = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > tolerance) {
    std::ostringstream s;
    s << "rotation part is not orthonormal (R^T R differs from I by " << off << ")";
    *why = s.str();
    return {};
  }
  if (r.determinant() < 0) {
    *why = "rotation part is a reflection (determinant -1)";
    return {};
  }
  return Rigid3d(Eigen::Quaterniond(r), m.topRightCorner<3, 1>());
}

Eigen::Matrix4d Rigid3d::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation.toRotationMatrix();
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Rigid3d Rigid3d::inverse() const {
  const Eigen::Quaterniond r_inv = rotation.conjugate();
  return Rigid3d(r_inv, -(r_inv * translation));
}

double Rigid3d::angle() const {
  return Eigen::AngleAxisd(rotation.normalized()).angle();
}

double rotation_error(const Rigid3d& a, const Rigid3d& b) {
  return (a.inverse() * b).angle();
}

double translation_error(const Rigid3d& a, const Rigid3d& b) {
  return (a.translation - b.translation).norm();
}

}  // namespace facecap
