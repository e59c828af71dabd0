#include "facecap/fusion/range_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <opencv2/core.hpp>

#include "facecap/core/error.h"

namespace facecap::fusion {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void require_usable(const CameraModel& camera, const char* subject) {
  if (const std::string why = camera.validate(); !why.empty()) throw Error(ErrorKind::inconsistent, subject, why);
}

bool finite(const cv::Vec3f& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

// Pixels left empty between drawn ones: the mean of the 3x3 neighbourhood's points that lie
// within `max_step_m` in z of its median, when at least three do. One pass, so real holes stay holes.
cv::Mat fill_pinholes(const cv::Mat& points, double max_step_m) {
  cv::Mat filled = points.clone();
  for (int y = 1; y + 1 < points.rows; ++y) {
    for (int x = 1; x + 1 < points.cols; ++x) {
      if (finite(points.at<cv::Vec3f>(y, x))) continue;
      cv::Vec3f around[8];
      float z[8];
      int n = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (const cv::Vec3f& p = points.at<cv::Vec3f>(y + dy, x + dx); finite(p)) around[n] = p, z[n++] = p[2];
      if (n < 3) continue;
      float sorted[8];
      std::copy(z, z + n, sorted);
      std::nth_element(sorted, sorted + n / 2, sorted + n);
      const float median = sorted[n / 2];
      cv::Vec3f sum(0, 0, 0);
      int agreeing = 0;
      for (int i = 0; i < n; ++i)
        if (std::abs(z[i] - median) <= max_step_m) sum += around[i], ++agreeing;
      if (agreeing >= 3) filled.at<cv::Vec3f>(y, x) = sum / agreeing;
    }
  }
  return filled;
}

}  // namespace

RangeSurface RangeSurface::from_depth(const cv::Mat& depth, const CameraModel& camera) {
  require_usable(camera, "range surface camera");
  if (depth.type() != CV_32F || depth.cols != camera.width() || depth.rows != camera.height())
    throw Error(ErrorKind::inconsistent, "range surface depth map",
                "must be CV_32F of the photo's size " + std::to_string(camera.width()) + "x" +
                    std::to_string(camera.height()) + ", not " + std::to_string(depth.cols) + "x" +
                    std::to_string(depth.rows) + " of type " + std::to_string(depth.type()));
  RangeSurface surface;
  surface.camera_ = camera;
  surface.depth_ = depth.clone();
  surface.points_.create(depth.rows, depth.cols, CV_32FC3);
  surface.points_.setTo(cv::Scalar::all(kNaN));
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const float z = depth.at<float>(y, x);
      const auto ray = z > 0 ? camera.unproject({x, y}) : std::nullopt;  // false for NaN too
      if (!ray) continue;
      const Eigen::Vector3f p = (*ray * z).cast<float>();
      surface.points_.at<cv::Vec3f>(y, x) = cv::Vec3f(p.x(), p.y(), p.z());
    }
  }
  surface.build_normals();
  return surface;
}

RangeSurface RangeSurface::from_points(const Eigen::Matrix3Xf& points, const CameraModel& camera) {
  require_usable(camera, "range surface camera");
  // Each pixel keeps the nearest point that projects into it, as it is (off the pixel centre's
  // ray by up to half a pixel: the point-to-plane distance the fitting measures does not care
  // where on the surface the point lies).
  cv::Mat map(camera.height(), camera.width(), CV_32FC3, cv::Scalar::all(kNaN));
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::Vector3d p = points.col(i).cast<double>();
    if (!p.allFinite()) continue;
    const auto pixel = camera.project(p);
    if (!pixel || !camera.in_image(*pixel)) continue;
    cv::Vec3f& kept = map.at<cv::Vec3f>(static_cast<int>(std::lround(pixel->y())), static_cast<int>(std::lround(pixel->x())));
    if (!(kept[2] <= static_cast<float>(p.z()))) kept = cv::Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  RangeSurface surface;
  surface.camera_ = camera;
  surface.points_ = fill_pinholes(map, 0.002);
  cv::extractChannel(surface.points_, surface.depth_, 2);
  surface.build_normals();
  return surface;
}

void RangeSurface::build_normals() {
  const int w = points_.cols, h = points_.rows;
  // Normals from central differences of the point map, where both neighbours of each axis are on
  // the same side of any depth step.
  normals_.create(h, w, CV_32FC3);
  normals_.setTo(cv::Scalar::all(kNaN));
  constexpr float kMaxStep = 0.006f;  // per pixel: steep skin at the face's sides, not a silhouette
  for (int y = 1; y + 1 < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      const cv::Vec3f& c = points_.at<cv::Vec3f>(y, x);
      const cv::Vec3f& l = points_.at<cv::Vec3f>(y, x - 1);
      const cv::Vec3f& r = points_.at<cv::Vec3f>(y, x + 1);
      const cv::Vec3f& u = points_.at<cv::Vec3f>(y - 1, x);
      const cv::Vec3f& d = points_.at<cv::Vec3f>(y + 1, x);
      if (!finite(c) || !finite(l) || !finite(r) || !finite(u) || !finite(d)) continue;
      if (std::abs(r[2] - l[2]) > 2 * kMaxStep || std::abs(d[2] - u[2]) > 2 * kMaxStep) continue;
      const cv::Vec3f n = (r - l).cross(d - u);
      const float length = static_cast<float>(cv::norm(n));
      if (!(length > 0)) continue;
      normals_.at<cv::Vec3f>(y, x) = n.dot(c) > 0 ? -n / length : n / length;
    }
  }
}

long RangeSurface::point_count() const {
  long n = 0;
  for (int y = 0; y < depth_.rows; ++y)
    for (int x = 0; x < depth_.cols; ++x) n += std::isfinite(depth_.at<float>(y, x)) ? 1 : 0;
  return n;
}

std::optional<SurfaceSample> RangeSurface::sample(const Eigen::Vector2d& pixel, double max_step_m) const {
  if (points_.empty() || !pixel.allFinite()) return std::nullopt;
  const int x0 = static_cast<int>(std::floor(pixel.x())), y0 = static_cast<int>(std::floor(pixel.y()));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= points_.cols || y0 + 1 >= points_.rows) return std::nullopt;
  const double fx = pixel.x() - x0, fy = pixel.y() - y0;
  const double weights[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
  const cv::Point corners[4] = {{x0, y0}, {x0 + 1, y0}, {x0, y0 + 1}, {x0 + 1, y0 + 1}};
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
  double z_min = std::numeric_limits<double>::infinity(), z_max = -z_min;
  for (int k = 0; k < 4; ++k) {
    const cv::Vec3f& p = points_.at<cv::Vec3f>(corners[k]);
    const cv::Vec3f& n = normals_.at<cv::Vec3f>(corners[k]);
    if (!finite(p) || !finite(n)) return std::nullopt;
    point += weights[k] * Eigen::Vector3d(p[0], p[1], p[2]);
    normal += weights[k] * Eigen::Vector3d(n[0], n[1], n[2]);
    z_min = std::min(z_min, static_cast<double>(p[2]));
    z_max = std::max(z_max, static_cast<double>(p[2]));
  }
  if (z_max - z_min > max_step_m || !(normal.norm() > 0)) return std::nullopt;
  return SurfaceSample{point, normal.normalized()};
}

std::optional<SurfaceSample> RangeSurface::nearest(const Eigen::Vector3d& point, int window_px) const {
  const auto pixel = camera_.project(point);
  if (points_.empty() || !pixel) return std::nullopt;
  const int cx = static_cast<int>(std::lround(pixel->x())), cy = static_cast<int>(std::lround(pixel->y()));
  std::optional<SurfaceSample> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int y = std::max(0, cy - window_px); y <= std::min(points_.rows - 1, cy + window_px); ++y) {
    for (int x = std::max(0, cx - window_px); x <= std::min(points_.cols - 1, cx + window_px); ++x) {
      const cv::Vec3f& p = points_.at<cv::Vec3f>(y, x);
      const cv::Vec3f& n = normals_.at<cv::Vec3f>(y, x);
      if (!finite(p) || !finite(n)) continue;
      const Eigen::Vector3d q(p[0], p[1], p[2]);
      const double d = (q - point).squaredNorm();
      if (d < best_distance) best_distance = d, best = SurfaceSample{q, Eigen::Vector3d(n[0], n[1], n[2])};
    }
  }
  return best;
}

}  // namespace facecap::fusion
