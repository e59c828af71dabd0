#include "thin_plate_spline.h"

#include <cmath>

#include <Eigen/Dense>

#include "facecap/core/error.h"

namespace facecap::fusion {
namespace {

double kernel(double r2) { return r2 > 0 ? 0.5 * r2 * std::log(r2) : 0.0; }  // r^2 log r

}  // namespace

ThinPlateSpline::ThinPlateSpline(const std::vector<Eigen::Vector2d>& sources, const std::vector<Eigen::Vector2d>& targets,
                                 double regularisation)
    : sources_(sources) {
  const int n = static_cast<int>(sources.size());
  if (n < 3 || targets.size() != sources.size())
    throw Error(ErrorKind::inconsistent, "thin-plate spline", "needs at least three source points, one target each");
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n + 3, n + 3);
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(n + 3, 2);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) system(i, j) = kernel((sources[i] - sources[j]).squaredNorm());
    system(i, i) += regularisation;
    const Eigen::Vector3d p(1, sources[i].x(), sources[i].y());
    system.block<1, 3>(i, n) = p.transpose();
    system.block<3, 1>(n, i) = p;
    rhs.row(i) = targets[i].transpose();
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(system);
  if (lu.rank() < n + 3) throw Error(ErrorKind::inconsistent, "thin-plate spline", "the source points lie on one line");
  const Eigen::MatrixX2d solution = lu.solve(rhs);
  weights_ = solution.topRows(n);
  affine_ = solution.bottomRows<3>();
}

Eigen::Vector2d ThinPlateSpline::operator()(const Eigen::Vector2d& point) const {
  Eigen::Vector2d result = (Eigen::RowVector3d(1, point.x(), point.y()) * affine_).transpose();
  for (std::size_t i = 0; i < sources_.size(); ++i)
    result += kernel((point - sources_[i]).squaredNorm()) * weights_.row(static_cast<Eigen::Index>(i)).transpose();
  return result;
}

}  // namespace facecap::fusion
