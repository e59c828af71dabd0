#include "projector_sight.h"

#include <algorithm>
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

cv::Mat projector_lit(const cv::Mat& truth, const Rig& rig) {
  const RangeProjectorSight sight(rig);
  cv::Mat zbuf(sight.projector().height(), sight.projector().width(), CV_32FC1, cv::Scalar(1e9));
  cv::Mat pix(truth.size(), CV_32FC3, cv::Scalar(-1, -1, 0));
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const auto lit = sight.at(x, y, truth.at<float>(y, x));
      if (!lit) continue;
      const Eigen::Vector3d& p = lit->point;
      const Eigen::Vector2d& q = lit->pixel;
      pix.at<cv::Vec3f>(y, x) = cv::Vec3f(float(q.x()), float(q.y()), float(p.z()));
      const int u = int(std::lround(q.x())), v = int(std::lround(q.y()));
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= zbuf.cols || vv >= zbuf.rows) continue;
          float& zb = zbuf.at<float>(vv, uu);
          zb = std::min(zb, float(p.z()));
        }
    }
  cv::Mat seen(truth.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const cv::Vec3f q = pix.at<cv::Vec3f>(y, x);
      if (q[0] < 0) continue;
      const int u = int(std::lround(q[0])), v = int(std::lround(q[1]));
      seen.at<uchar>(y, x) = q[2] <= zbuf.at<float>(v, u) + 0.003f ? 255 : 0;
    }
  return seen;
}

DepthAccuracy compare_depth(const cv::Mat& truth, const cv::Mat& depth, const cv::Mat& lit) {
  CV_Assert(truth.size() == depth.size() && truth.size() == lit.size());
  DepthAccuracy a;
  double sum2 = 0;
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const float t = truth.at<float>(y, x), d = depth.at<float>(y, x);
      if (std::isnan(t) || !lit.at<uchar>(y, x)) continue;
      ++a.lit;
      if (std::isnan(d)) continue;
      ++a.both;
      sum2 += double(d - t) * double(d - t);
    }
  a.rms_m = std::sqrt(sum2 / double(std::max(1L, a.both)));
  return a;
}

}  // namespace facecap::test
