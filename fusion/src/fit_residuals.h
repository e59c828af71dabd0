#pragma once
// The residuals of the wireframe fitting's refinement (fitting.h), each divided by its standard
// deviation. Every parameter block is one vertex (x, y, z in the photo camera's frame, metres).

#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Core>

#include "facecap/core/camera_model.h"

namespace facecap::fusion {

// A vertex's pixel through the full lens model against a target pixel (a landmark, or where the
// optical flow takes the vertex's pixel in the neutral).
struct PixelResidual {
  PixelResidual(const CameraModel& camera, const Eigen::Vector2d& target, double sigma_px)
      : params(camera.params()), target(target), inv_sigma(1.0 / sigma_px) {}
  template <typename T>
  bool operator()(const T* vertex, T* residual) const {
    T p[CameraModel::kNumParams];
    for (int k = 0; k < CameraModel::kNumParams; ++k) p[k] = T(params[k]);
    T pixel[2];
    if (!CameraModel::project(p, vertex, pixel)) return false;
    residual[0] = (pixel[0] - T(target.x())) * T(inv_sigma);
    residual[1] = (pixel[1] - T(target.y())) * T(inv_sigma);
    return true;
  }
  static ceres::CostFunction* create(const CameraModel& camera, const Eigen::Vector2d& target, double sigma_px) {
    return new ceres::AutoDiffCostFunction<PixelResidual, 2, 3>(new PixelResidual(camera, target, sigma_px));
  }
  CameraModel::Params params;
  Eigen::Vector2d target;
  double inv_sigma;
};

// Distance of a vertex from the tangent plane of the range surface where its ray met it.
class PointToPlaneResidual : public ceres::SizedCostFunction<1, 3> {
 public:
  PointToPlaneResidual(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double sigma_m)
      : point_(point), scaled_normal_(normal / sigma_m) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> v(parameters[0]);
    residuals[0] = scaled_normal_.dot(v - point_);
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::RowVector3d> jacobian(jacobians[0]);
      jacobian = scaled_normal_.transpose();
    }
    return true;
  }

 private:
  Eigen::Vector3d point_, scaled_normal_;
};

// The change of an edge's vector (one end minus the other) from the reference shape's: linear
// in the two vertices, so its Jacobians are constant (+-identity over sigma).
class EdgeResidual : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  EdgeResidual(const Eigen::Vector3d& reference_edge, double sigma_m) : reference_(reference_edge), inv_sigma_(1.0 / sigma_m) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    Eigen::Map<Eigen::Vector3d> residual(residuals);
    residual = (Eigen::Map<const Eigen::Vector3d>(parameters[0]) - Eigen::Map<const Eigen::Vector3d>(parameters[1]) - reference_) *
               inv_sigma_;
    if (!jacobians) return true;
    for (int k = 0; k < 2; ++k) {
      if (!jacobians[k]) continue;
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> jacobian(jacobians[k]);
      jacobian = (k == 0 ? inv_sigma_ : -inv_sigma_) * Eigen::Matrix3d::Identity();
    }
    return true;
  }

 private:
  Eigen::Vector3d reference_;
  double inv_sigma_;
};

}  // namespace facecap::fusion
