#include "photometric_alignment.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "facecap/fusion/aligned_depth.h"

namespace facecap::fusion::detail {
namespace sl = structured_light;

namespace {

// (I - mean) / std over Gaussian windows of `sigma`: the image's local detail, free of shading.
cv::Mat normalised(const cv::Mat& image, double sigma) {
  cv::Mat f, mean, var;
  image.convertTo(f, CV_32F);
  cv::GaussianBlur(f, mean, cv::Size(), sigma);
  f -= mean;
  cv::GaussianBlur(f.mul(f), var, cv::Size(), sigma);
  cv::sqrt(var + 4.0f, var);  // +4: two grey levels, so flat dark areas are not blown up to noise
  return f / var;
}

cv::Mat blurred(const cv::Mat& image, double sigma) {
  cv::Mat out;
  if (sigma > 0) cv::GaussianBlur(image, out, cv::Size(), sigma);
  else out = image.clone();
  return out;
}

float bilinear(const cv::Mat& img, double x, double y) {
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  const float fx = float(x - x0), fy = float(y - y0);
  const float* r0 = img.ptr<float>(y0);
  const float* r1 = img.ptr<float>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

struct Sample {
  Eigen::Vector3d point;  // rig frame at the scan's instant
  Eigen::Vector3d normal;
  int pixel = 0;          // its range-camera pixel, y * width + x
  float white = 0;        // normalised white frame at that pixel (at the level's blur)
};

// The scan points with a normal, `margin_px` or more from the scan's edges: the outline of the head
// is a different curve on the skin from each camera (an occluding contour), and the local
// normalisation spreads its edge a few sigmas inwards, which would pull the pose.
std::vector<Sample> scan_samples(const sl::RangeScan& scan, int margin_px) {
  cv::Mat valid = scan.depth == scan.depth;
  cv::erode(valid, valid, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * margin_px + 1, 2 * margin_px + 1}));
  std::vector<Sample> out;
  for (int y = 0; y < scan.depth.rows; ++y)
    for (int x = 0; x < scan.depth.cols; ++x) {
      if (!valid.at<uchar>(y, x)) continue;
      const cv::Vec3f& n = scan.normal.at<cv::Vec3f>(y, x);
      if (!std::isfinite(n[0])) continue;
      const cv::Vec3f& p = scan.xyz.at<cv::Vec3f>(y, x);
      out.push_back({Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Vector3d(n[0], n[1], n[2]), y * scan.depth.cols + x, 0.f});
    }
  return out;
}

// Which samples the photo camera sees at `photo_from_scan`: facing it, and not behind the scan's
// own surface drawn into the photo at that pose.
std::vector<char> seen_from_photo(const std::vector<Sample>& samples, const sl::RangeScan& scan, const Rig& rig,
                                  const Rigid3d& photo_from_scan) {
  AlignedDepthOptions o;
  o.max_hole_area = 0;
  const cv::Mat depth = depth_in_photo(scan, photo_from_scan, rig, o).depth;
  const RigDevice& photo = rig.require("photo");
  const Rigid3d camera_from_scan = photo.rig_from_device.inverse() * photo_from_scan;
  std::vector<char> seen(samples.size(), 0);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector3d p = camera_from_scan * samples[i].point;
    const Eigen::Vector3d n = camera_from_scan.rotation * samples[i].normal;
    if (n.dot(-p.normalized()) < 0.3) continue;  // grazing: the photo sees it foreshortened 3x or more
    const auto px = photo.model.project(p);
    if (!px || px->x() < 1 || px->y() < 1 || px->x() > depth.cols - 2 || px->y() > depth.rows - 2) continue;
    const float z = depth.at<float>(int(std::lround(px->y())), int(std::lround(px->x())));
    seen[i] = std::isfinite(z) && p.z() <= double(z) + 0.002;
  }
  return seen;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// One level: Gauss-Newton with Huber weights on r = P(pi(D C M X)) - (a W + b), D = exp of the step
// in the photo camera's frame. Returns the robust RMS of the last iteration.
struct Level {
  const cv::Mat& photo;  // normalised, blurred, CV_32F
  const RigDevice& device;
  const std::vector<Sample>& samples;
  const std::vector<char>& seen;
  // The depth prior: the scan's centroid, its depth without motion, and the weight of one
  // metre of depth change in units of the data's residual variance (see add_depth_prior).
  Eigen::Vector3d centroid;
  double still_depth = 0;  // the centroid's depth with no motion (the rig extrinsics alone)
  double prior_weight = 0;
};

// The prior on the motion along the photo camera's axis, at the scan's centroid, centred on no
// motion (a seated person sways by a millimetre or so in the second between photo and scan; a
// feature start is no better there, being seen through the same photo): the one direction a photo
// sees poorly (moving the face 1 mm nearer at 0.7 m grows it by 0.14 %, a tenth of a pixel
// at its edges at 320 px wide). Its weight is sigma_r^2 k / sigma_z^2 (MAP with a residual sigma_r,
// k samples per independent blur area, sigma_z the prior's width), added to the normal equations.
void add_depth_prior(const Level& level, const Rigid3d& camera_from_scan, double residual_variance,
                     Eigen::Matrix<double, 8, 8>& h, Eigen::Matrix<double, 8, 1>& g) {
  const Eigen::Vector3d c = camera_from_scan * level.centroid;
  Eigen::Matrix<double, 1, 8> j = Eigen::Matrix<double, 1, 8>::Zero();
  j << c.y(), -c.x(), 0, 0, 0, 1, 0, 0;  // d(c + w x c + v).z / d(w, v)
  const double w = level.prior_weight * residual_variance;
  h += w * j.transpose() * j;
  g += w * j.transpose() * (c.z() - level.still_depth);
}

double solve_level(const Level& level, Rigid3d& camera_from_scan, double& gain, double& offset, int iterations,
                   long* used, int* done) {
  cv::Mat gx, gy;
  cv::Sobel(level.photo, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(level.photo, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  const CameraModel& model = level.device.model;
  double rms = 0;
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix<double, 8, 8> h = Eigen::Matrix<double, 8, 8>::Zero();
    Eigen::Matrix<double, 8, 1> g = Eigen::Matrix<double, 8, 1>::Zero();
    std::vector<double> residuals;
    std::vector<Eigen::Matrix<double, 1, 8>> jacobians;
    for (std::size_t i = 0; i < level.samples.size(); ++i) {
      if (!level.seen[i]) continue;
      const Eigen::Vector3d p = camera_from_scan * level.samples[i].point;
      const auto px = model.project(p);
      if (!px || px->x() < 1 || px->y() < 1 || px->x() > model.width() - 3 || px->y() > model.height() - 3) continue;
      const double w = level.samples[i].white;
      const double r = bilinear(level.photo, px->x(), px->y()) - (gain * w + offset);
      const Eigen::RowVector2d grad(bilinear(gx, px->x(), px->y()), bilinear(gy, px->x(), px->y()));
      Eigen::Matrix<double, 2, 3> dpi;  // pinhole part of the projection (distortion is a small correction)
      dpi << model.fx() / p.z(), 0, -model.fx() * p.x() / (p.z() * p.z()), 0, model.fy() / p.z(),
          -model.fy() * p.y() / (p.z() * p.z());
      Eigen::Matrix<double, 3, 6> dp;  // p + w x p + v
      dp << -skew(p), Eigen::Matrix3d::Identity();
      Eigen::Matrix<double, 1, 8> j;
      j << grad * dpi * dp, -w, -1;
      residuals.push_back(r);
      jacobians.push_back(j);
    }
    *used = long(residuals.size());
    if (residuals.size() < 100) return rms;
    std::vector<double> abs_r(residuals.size());
    std::transform(residuals.begin(), residuals.end(), abs_r.begin(), [](double r) { return std::abs(r); });
    std::nth_element(abs_r.begin(), abs_r.begin() + long(abs_r.size() / 2), abs_r.end());
    const double k = 1.345 * std::max(1e-6, 1.4826 * abs_r[abs_r.size() / 2]);  // Huber at 1.345 robust sigmas
    double sum = 0;
    for (std::size_t i = 0; i < residuals.size(); ++i) {
      const double r = residuals[i], weight = std::abs(r) <= k ? 1.0 : k / std::abs(r);
      h += weight * jacobians[i].transpose() * jacobians[i];
      g += weight * jacobians[i].transpose() * r;
      sum += weight * r * r;
    }
    rms = std::sqrt(sum / double(residuals.size()));
    add_depth_prior(level, camera_from_scan, rms * rms, h, g);
    const Eigen::Matrix<double, 8, 1> step = -h.ldlt().solve(g);
    const Eigen::Vector3d omega = step.head<3>();
    const Eigen::Quaterniond dq =
        omega.norm() > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(omega.norm(), omega / omega.norm())) : Eigen::Quaterniond::Identity();
    camera_from_scan = Rigid3d(dq, step.segment<3>(3)) * camera_from_scan;
    gain += step(6);
    offset += step(7);
    *done += 1;
    if (omega.norm() < 1e-7 && step.segment<3>(3).norm() < 1e-7) break;
  }
  return rms;
}

// The correlation of the photo's values at the samples' projections with the white frame's: near 1
// where both images show one face in register, near 0 for unrelated images.
double agreement(const Level& level, const Rigid3d& camera_from_scan) {
  double n = 0, sp = 0, sw = 0, spp = 0, sww = 0, spw = 0;
  const CameraModel& model = level.device.model;
  for (std::size_t i = 0; i < level.samples.size(); ++i) {
    if (!level.seen[i]) continue;
    const auto px = model.project(camera_from_scan * level.samples[i].point);
    if (!px || px->x() < 1 || px->y() < 1 || px->x() > model.width() - 3 || px->y() > model.height() - 3) continue;
    const double p = bilinear(level.photo, px->x(), px->y()), w = level.samples[i].white;
    n += 1;
    sp += p;
    sw += w;
    spp += p * p;
    sww += w * w;
    spw += p * w;
  }
  if (n < 2) return 0;
  const double cov = spw - sp * sw / n, vp = spp - sp * sp / n, vw = sww - sw * sw / n;
  return vp > 0 && vw > 0 ? cov / std::sqrt(vp * vw) : 0;
}

}  // namespace

PhotometricResult refine_photometric(const cv::Mat& photo_grey8, const sl::RangeScan& scan, const Rig& rig,
                                     const Rigid3d& start, const PhotometricOptions& options) {
  const RigDevice& photo = rig.require("photo");
  const double scale = photo.model.width() / 320.0;
  const cv::Mat photo_n = normalised(photo_grey8, options.normalise_px * scale);
  const cv::Mat white_n = normalised(scan.intensity, options.normalise_px * scale);
  std::vector<Sample> samples = scan_samples(scan, int(std::lround(options.margin_px * scale)));
  PhotometricResult out;
  Rigid3d camera_from_scan = photo.rig_from_device.inverse() * start;
  double gain = 1, offset = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Sample& sm : samples) centroid += sm.point / double(samples.size());
  const double still_depth = (photo.rig_from_device.inverse() * centroid).z();
  for (const double level_px : options.levels_px) {
    const cv::Mat white_level = blurred(white_n, level_px * scale);
    for (Sample& sm : samples) sm.white = white_level.ptr<float>()[sm.pixel];
    const std::vector<char> seen = seen_from_photo(samples, scan, rig, photo.rig_from_device * camera_from_scan);
    const cv::Mat photo_level = blurred(photo_n, level_px * scale);
    const double blur_px = std::hypot(level_px, options.normalise_px) * scale, per_area = 4 * blur_px * blur_px;
    const double sigma_z = options.depth_prior_m;
    const Level level{photo_level, photo, samples, seen, centroid, still_depth, per_area / (sigma_z * sigma_z)};
    out.rms = solve_level(level, camera_from_scan, gain, offset, options.iterations,
                          &out.samples, &out.iterations);
    out.correlation = agreement(level, camera_from_scan);
  }
  out.photo_from_scan = photo.rig_from_device * camera_from_scan;
  return out;
}

}  // namespace facecap::fusion::detail
