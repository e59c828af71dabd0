#pragma once
// A 2D thin-plate spline: the smoothest warp of the plane (least bending energy) that takes a set
// of source points near their targets. The fitting warps the wireframe's frontal projection onto
// a photo's landmarks with it.

#include <vector>

#include <Eigen/Core>

namespace facecap::fusion {

class ThinPlateSpline {
 public:
  // `regularisation` trades bending for closeness, in the units of the kernel (squared source
  // units); 0 interpolates exactly. Needs at least three sources, not all on one line; throws
  // facecap::Error (inconsistent) otherwise.
  ThinPlateSpline(const std::vector<Eigen::Vector2d>& sources, const std::vector<Eigen::Vector2d>& targets,
                  double regularisation);

  Eigen::Vector2d operator()(const Eigen::Vector2d& point) const;

 private:
  std::vector<Eigen::Vector2d> sources_;
  Eigen::MatrixX2d weights_;  // one row per source
  Eigen::Matrix<double, 3, 2> affine_;  // rows: 1, x, y
};

}  // namespace facecap::fusion
