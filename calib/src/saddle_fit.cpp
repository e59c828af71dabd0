#include "internal/saddle_fit.h"

#include <Eigen/Dense>
#include <cmath>

namespace facecap::calib::detail {
namespace {

constexpr int kParams = 8;  // x, y, angle 1, angle 2, log blur, a, b, c
using Vec = Eigen::Matrix<double, kParams, 1>;
using Mat = Eigen::Matrix<double, kParams, kParams>;

struct Window {
  int x0 = 0, y0 = 0, size = 0;
  std::vector<double> values;  // row-major grey levels
};

// Sum of squared residuals over the window; with `normal`, also J^T J and J^T r.
double evaluate(const Window& w, const Vec& q, Mat* jtj, Vec* jtr) {
  const double s = std::exp(q[4]);
  const double k = 1 / (std::sqrt(2.0) * s);
  const double g_scale = 2 / std::sqrt(M_PI) * k;
  const Eigen::Vector2d n1(-std::sin(q[2]), std::cos(q[2])), n2(-std::sin(q[3]), std::cos(q[3]));
  const Eigen::Vector2d t1(-std::cos(q[2]), -std::sin(q[2])), t2(-std::cos(q[3]), -std::sin(q[3]));  // dn/dangle
  if (jtj) {
    jtj->setZero();
    jtr->setZero();
  }
  double cost = 0;
  for (int j = 0; j < w.size; ++j)
    for (int i = 0; i < w.size; ++i) {
      const Eigen::Vector2d p(w.x0 + i - q[0], w.y0 + j - q[1]);
      const double d1 = n1.dot(p), d2 = n2.dot(p);
      const double e1 = std::erf(d1 * k), e2 = std::erf(d2 * k);
      const double m = e1 * e2;
      const double r = q[5] + q[6] * m + q[7] * m * m - w.values[static_cast<size_t>(j * w.size + i)];
      cost += r * r;
      if (!jtj) continue;
      const double g1 = g_scale * std::exp(-d1 * d1 * k * k), g2 = g_scale * std::exp(-d2 * d2 * k * k);
      const double dm = q[6] + 2 * q[7] * m;  // dI/dm
      const Eigen::Vector2d dcorner = -dm * (g1 * e2 * n1 + e1 * g2 * n2);
      Vec jac;
      jac << dcorner.x(), dcorner.y(), dm * g1 * e2 * t1.dot(p), dm * e1 * g2 * t2.dot(p),
          -dm * (g1 * d1 * e2 + e1 * g2 * d2), 1, m, m * m;
      jtj->selfadjointView<Eigen::Lower>().rankUpdate(jac);
      *jtr += jac * r;
    }
  if (jtj) *jtj = jtj->selfadjointView<Eigen::Lower>();
  return cost;
}

}  // namespace

SaddleFit fit_saddle(const cv::Mat& grey, const Eigen::Vector2d& guess, double angle_1, double angle_2, int half) {
  SaddleFit out;
  CV_Assert(grey.type() == CV_8UC1);
  if (half < 2) return out;
  Window w;
  w.x0 = static_cast<int>(std::lround(guess.x())) - half;
  w.y0 = static_cast<int>(std::lround(guess.y())) - half;
  w.size = 2 * half + 1;
  if (w.x0 < 0 || w.y0 < 0 || w.x0 + w.size > grey.cols || w.y0 + w.size > grey.rows) return out;
  w.values.reserve(static_cast<size_t>(w.size * w.size));
  for (int j = 0; j < w.size; ++j)
    for (int i = 0; i < w.size; ++i) w.values.push_back(grey.at<std::uint8_t>(w.y0 + j, w.x0 + i));

  Vec q;
  q << guess.x(), guess.y(), angle_1, angle_2, 0.0, 0, 0, 0;
  {  // the grey levels first: linear in (a, b, c) for the guessed geometry
    Mat jtj;
    Vec jtr;
    evaluate(w, q, &jtj, &jtr);
    q.tail<3>() -= jtj.bottomRightCorner<3, 3>().ldlt().solve(jtr.tail<3>());
  }
  double cost = evaluate(w, q, nullptr, nullptr);
  double lambda = 1e-3;
  bool converged = false;
  for (int iteration = 0; iteration < 60 && !converged; ++iteration) {
    Mat jtj;
    Vec jtr;
    evaluate(w, q, &jtj, &jtr);
    bool stepped = false;
    for (int attempt = 0; attempt < 12 && !stepped; ++attempt) {
      Mat damped = jtj;
      damped.diagonal() *= 1 + lambda;
      damped.diagonal().array() += 1e-12;
      const Vec step = -damped.ldlt().solve(jtr);
      const Vec next = q + step;
      const double next_cost = evaluate(w, next, nullptr, nullptr);
      if (std::isfinite(next_cost) && next_cost <= cost) {
        converged = step.head<2>().norm() < 1e-5 || cost - next_cost < 1e-10 * cost;
        q = next;
        cost = next_cost;
        lambda = std::max(1e-9, lambda * 0.2);
        stepped = true;
      } else {
        lambda *= 10;
      }
    }
    if (!stepped) converged = true;  // no step lowers the cost: at the minimum to machine precision
  }
  out.corner = q.head<2>();
  out.blur_px = std::exp(q[4]);
  out.rms = std::sqrt(cost / (w.size * w.size));
  out.contrast = std::abs(q[6]);
  // A fit that ran off (into a neighbouring edge, or a blur as wide as the window) is no corner.
  out.ok = converged && std::isfinite(out.corner.x()) && std::isfinite(out.corner.y()) &&
           (out.corner - guess).norm() < 0.5 * half && out.blur_px > 0.05 && out.blur_px < half;
  return out;
}

}  // namespace facecap::calib::detail
