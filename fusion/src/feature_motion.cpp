// The feature step of photo_scan_motion.h: SIFT in the white frame and the photo, matched near the
// positions predicted without motion, PnP-RANSAC and Levenberg-Marquardt.
#include "feature_motion.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "facecap/core/opencv_camera.h"

namespace facecap::fusion::detail {
namespace sl = structured_light;

namespace {

struct Features {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

Features detect(const cv::Mat& grey, const cv::Mat& mask, int max_features) {
  Features f;
  cv::SIFT::create(max_features)->detectAndCompute(grey, mask, f.keypoints, f.descriptors);
  return f;
}

// The scan's point at a sub-pixel position (bilinear), when the four pixels around it all have one
// and lie on one surface (within 2 % of their depth of each other).
std::optional<Eigen::Vector3d> point_at(const cv::Mat& xyz, const cv::Mat& depth, cv::Point2f at) {
  const int x0 = int(std::floor(at.x)), y0 = int(std::floor(at.y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= xyz.cols || y0 + 1 >= xyz.rows) return std::nullopt;
  const float fx = at.x - float(x0), fy = at.y - float(y0);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  float dmin = INFINITY, dmax = -INFINITY;
  for (int dy = 0; dy < 2; ++dy)
    for (int dx = 0; dx < 2; ++dx) {
      const float d = depth.at<float>(y0 + dy, x0 + dx);
      if (!std::isfinite(d)) return std::nullopt;
      dmin = std::min(dmin, d);
      dmax = std::max(dmax, d);
      const cv::Vec3f& p = xyz.at<cv::Vec3f>(y0 + dy, x0 + dx);
      const double w = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy);
      sum += w * Eigen::Vector3d(p[0], p[1], p[2]);
    }
  if (dmax - dmin > 0.02f * dmin) return std::nullopt;
  return sum;
}

// White-frame features with a 3D point, and where each would appear in the photo without motion.
struct ScanFeatures {
  cv::Mat descriptors;
  std::vector<cv::Point3d> points;     // rig frame, scan instant
  std::vector<cv::Point2f> predicted;  // photo px
};

ScanFeatures scan_features(const sl::RangeScan& scan, const RigDevice& photo, int max_features) {
  cv::Mat white, valid;
  scan.intensity.convertTo(white, CV_8U);
  valid = scan.depth == scan.depth;  // not NaN
  cv::erode(valid, valid, cv::Mat(), cv::Point(-1, -1), 2);  // keep descriptors off the silhouette
  const Features f = detect(white, valid, max_features);
  const Rigid3d photo_from_rig = photo.rig_from_device.inverse();
  ScanFeatures out;
  for (std::size_t i = 0; i < f.keypoints.size(); ++i) {
    const auto p = point_at(scan.xyz, scan.depth, f.keypoints[i].pt);
    if (!p) continue;
    const auto px = photo.model.project(photo_from_rig * *p);
    if (!px) continue;
    out.descriptors.push_back(f.descriptors.row(int(i)));
    out.points.emplace_back(p->x(), p->y(), p->z());
    out.predicted.emplace_back(float(px->x()), float(px->y()));
  }
  return out;
}

struct Correspondences {
  std::vector<cv::Point3d> points;
  std::vector<cv::Point2d> pixels;
};

// Each scan feature's best photo feature among those near its predicted position, kept when it
// passes the ratio test against the second best there.
Correspondences match(const ScanFeatures& scan, const Features& photo, double radius_px, double ratio) {
  Correspondences out;
  if (scan.points.empty() || photo.keypoints.empty()) return out;
  cv::Mat allowed(int(scan.points.size()), int(photo.keypoints.size()), CV_8U, cv::Scalar(0));
  const float r2 = float(radius_px * radius_px);
  for (int i = 0; i < allowed.rows; ++i)
    for (int j = 0; j < allowed.cols; ++j) {
      const cv::Point2f d = photo.keypoints[std::size_t(j)].pt - scan.predicted[std::size_t(i)];
      allowed.at<uchar>(i, j) = d.dot(d) <= r2 ? 1 : 0;
    }
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_L2).knnMatch(scan.descriptors, photo.descriptors, knn, 2, allowed);
  for (const auto& m : knn) {
    if (m.empty()) continue;
    if (m.size() > 1 && m[0].distance > ratio * m[1].distance) continue;
    out.points.push_back(scan.points[std::size_t(m[0].queryIdx)]);
    const cv::Point2f& px = photo.keypoints[std::size_t(m[0].trainIdx)].pt;
    out.pixels.emplace_back(px.x, px.y);
  }
  return out;
}

// The correspondences whose reprojection at (rvec, tvec) lies within `threshold` px, and the RMS.
std::vector<int> inliers_at(const Correspondences& c, const CameraModel& model, const cv::Mat& rvec, const cv::Mat& tvec,
                            double threshold, double* rms) {
  std::vector<cv::Point2d> projected;
  cv::projectPoints(c.points, rvec, tvec, opencv_camera_matrix(model), opencv_distortion(model), projected);
  std::vector<int> inliers;
  double sum = 0;
  for (std::size_t i = 0; i < projected.size(); ++i) {
    const cv::Point2d d = projected[i] - c.pixels[i];
    const double e2 = d.dot(d);
    if (e2 > threshold * threshold) continue;
    inliers.push_back(int(i));
    sum += e2;
  }
  *rms = inliers.empty() ? 0 : std::sqrt(sum / double(inliers.size()));
  return inliers;
}

void refine(const Correspondences& c, const std::vector<int>& inliers, const CameraModel& model, cv::Mat& rvec,
            cv::Mat& tvec) {
  Correspondences kept;
  for (const int i : inliers) {
    kept.points.push_back(c.points[std::size_t(i)]);
    kept.pixels.push_back(c.pixels[std::size_t(i)]);
  }
  cv::solvePnPRefineLM(kept.points, kept.pixels, opencv_camera_matrix(model), opencv_distortion(model), rvec, tvec);
}

}  // namespace

std::optional<Rigid3d> feature_motion(const cv::Mat& grey, const sl::RangeScan& scan, const RigDevice& photo_dev,
                                      const PhotoScanOptions& options, PhotoScanMotion& out) {
  const ScanFeatures sf = scan_features(scan, photo_dev, options.max_features);
  const Features pf = detect(grey, cv::Mat(), options.max_features);
  out.scan_features = int(sf.points.size());
  out.photo_features = int(pf.keypoints.size());
  const Correspondences c = match(sf, pf, options.search_radius * photo_dev.model.width(), options.ratio);
  out.matches = int(c.points.size());
  if (out.matches < options.min_inliers) return std::nullopt;
  cv::Mat rvec, tvec;
  to_opencv_pose(photo_dev.rig_from_device.inverse(), rvec, tvec);  // start at no motion
  std::vector<int> inliers;
  cv::solvePnPRansac(c.points, c.pixels, opencv_camera_matrix(photo_dev.model), opencv_distortion(photo_dev.model), rvec,
                     tvec, true, 500, float(options.ransac_px), 0.999, inliers, cv::SOLVEPNP_ITERATIVE);
  for (int round = 0; round < 2 && int(inliers.size()) >= options.min_inliers; ++round) {
    refine(c, inliers, photo_dev.model, rvec, tvec);
    inliers = inliers_at(c, photo_dev.model, rvec, tvec, options.ransac_px, &out.feature_rms_px);
  }
  out.inliers = int(inliers.size());
  if (out.inliers < options.min_inliers) return std::nullopt;
  return photo_dev.rig_from_device * from_opencv_pose(rvec, tvec);  // rvec, tvec: photo camera from the scan's rig frame
}


}  // namespace facecap::fusion::detail
