#include "facecap/core/camera_model.h"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

namespace facecap {

std::string CameraModel::validate() const {
  std::ostringstream why;
  if (width_ <= 0 || height_ <= 0) {
    why << "image size " << width_ << "x" << height_ << " is not positive";
  } else if (!(fx() > 0) || !(fy() > 0)) {
    why << "focal lengths fx " << fx() << ", fy " << fy() << " must be positive";
  } else {
    for (double p : params_) {
      if (!std::isfinite(p)) {
        why << "intrinsic parameters must be finite numbers";
        break;
      }
    }
  }
  return why.str();
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& point_in_device) const {
  Eigen::Vector2d pixel;
  if (!project(params_.data(), point_in_device.data(), pixel.data())) return std::nullopt;
  return pixel;
}

std::optional<Eigen::Vector2d> CameraModel::undistort(const Eigen::Vector2d& pixel, double tolerance_px) const {
  const double* p = params_.data();
  const Eigen::Vector2d target((pixel.x() - cx()) / fx(), (pixel.y() - cy()) / fy());
  const double scale = std::max(fx(), fy());
  Eigen::Vector2d x = target;  // the distortion is close to the identity near the centre
  for (int iteration = 0; iteration < 100; ++iteration) {
    double xd, yd;
    distort(p, x.x(), x.y(), &xd, &yd);
    const Eigen::Vector2d residual(xd - target.x(), yd - target.y());
    // Jacobian of distort() at x, written out from the formula above.
    const double k1 = p[kK1], k2 = p[kK2], k3 = p[kK3], p1 = p[kP1], p2 = p[kP2];
    const double u = x.x(), v = x.y();
    const double r2 = u * u + v * v;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double d_radial_d_r2 = k1 + r2 * (2 * k2 + 3 * k3 * r2);
    Eigen::Matrix2d J;
    J(0, 0) = radial + u * d_radial_d_r2 * 2 * u + 2 * p1 * v + p2 * 6 * u;
    J(0, 1) = u * d_radial_d_r2 * 2 * v + 2 * p1 * u + p2 * 2 * v;
    J(1, 0) = v * d_radial_d_r2 * 2 * u + p1 * 2 * u + 2 * p2 * v;
    J(1, 1) = radial + v * d_radial_d_r2 * 2 * v + p1 * 6 * v + 2 * p2 * u;
    const double det = J.determinant();
    if (residual.norm() * scale <= tolerance_px) {
      // A lens maps the scene without folding it over: a preimage where the map is folded
      // (negative radial factor or Jacobian) is an artefact of the polynomial, not a ray.
      if (radial > 0 && det > 0) return x;
      return std::nullopt;
    }
    if (!std::isfinite(det) || std::abs(det) < 1e-12) return std::nullopt;
    Eigen::Vector2d step = J.inverse() * residual;
    // Damp steps that would jump far: outside the invertible region Newton can run away.
    const double max_step = 0.5 * (1.0 + x.norm());
    if (step.norm() > max_step) step *= max_step / step.norm();
    x -= step;
    if (!x.allFinite()) return std::nullopt;
  }
  return std::nullopt;
}

std::optional<Eigen::Vector3d> CameraModel::unproject(const Eigen::Vector2d& pixel) const {
  const auto normalised = undistort(pixel);
  if (!normalised) return std::nullopt;
  return Eigen::Vector3d(normalised->x(), normalised->y(), 1.0);
}

bool CameraModel::in_image(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < width_ - 0.5 && pixel.y() < height_ - 0.5;
}

}  // namespace facecap
