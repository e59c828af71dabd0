#include "facecap/calib/projector_calibration.h"

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>

#include "facecap/core/error.h"

namespace facecap::calib {

bool ProjectorCornerOptions::IsValid(std::string* error) const {
  std::string why;
  if (half_window_px < 3 || half_window_px > 200) why = "half_window_px must be in [3, 200]";
  else if (!(min_decoded_fraction > 0 && min_decoded_fraction <= 1)) why = "min_decoded_fraction must be in (0, 1]";
  else if (!(max_fit_rms_px > 0)) why = "max_fit_rms_px must be positive";
  if (error) *error = why;
  return why.empty();
}

BoardObservation projector_corners(const BoardObservation& camera, const DecodedMap& decoded, int projector_width,
                                   int projector_height, const ProjectorCornerOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "projector corner options", why);
  if (decoded.column.type() != CV_32F || decoded.row.type() != CV_32F || decoded.column.size() != decoded.row.size())
    throw Error(ErrorKind::malformed, "decoded map", "column and row must be 32-bit float maps of one size");
  if (decoded.column.cols != camera.image_width || decoded.column.rows != camera.image_height)
    throw Error(ErrorKind::inconsistent, "decoded map",
                "is " + std::to_string(decoded.column.cols) + "x" + std::to_string(decoded.column.rows) +
                    " but the camera image is " + std::to_string(camera.image_width) + "x" +
                    std::to_string(camera.image_height));
  BoardObservation out;
  out.image_width = projector_width;
  out.image_height = projector_height;
  const int h = options.half_window_px;
  const int window_pixels = (2 * h + 1) * (2 * h + 1);
  for (size_t i = 0; i < camera.size(); ++i) {
    const Eigen::Vector2d c = camera.pixels[i];
    const int cx = static_cast<int>(std::lround(c.x())), cy = static_cast<int>(std::lround(c.y()));
    std::vector<cv::Point2f> cam, proj;
    for (int y = std::max(0, cy - h); y <= std::min(decoded.column.rows - 1, cy + h); ++y) {
      for (int x = std::max(0, cx - h); x <= std::min(decoded.column.cols - 1, cx + h); ++x) {
        const float u = decoded.column.at<float>(y, x), v = decoded.row.at<float>(y, x);
        if (std::isnan(u) || std::isnan(v)) continue;
        cam.emplace_back(static_cast<float>(x), static_cast<float>(y));
        proj.emplace_back(u, v);
      }
    }
    if (static_cast<double>(cam.size()) < options.min_decoded_fraction * window_pixels || cam.size() < 16) continue;
    // Least squares over the window, after a robust pass that drops decoding errors (a wrong
    // Gray bit puts a pixel hundreds of projector pixels away).
    cv::Mat inlier_mask;
    const cv::Mat robust = cv::findHomography(cam, proj, cv::RANSAC, 2.0, inlier_mask);
    if (robust.empty()) continue;
    std::vector<cv::Point2f> cam_in, proj_in;
    for (size_t k = 0; k < cam.size(); ++k)
      if (inlier_mask.at<unsigned char>(static_cast<int>(k))) {
        cam_in.push_back(cam[k]);
        proj_in.push_back(proj[k]);
      }
    if (cam_in.size() < 16) continue;
    const cv::Mat hm = cv::findHomography(cam_in, proj_in, 0);
    if (hm.empty()) continue;
    std::vector<cv::Point2f> mapped;
    cv::perspectiveTransform(cam_in, mapped, hm);
    double sum = 0;
    for (size_t k = 0; k < mapped.size(); ++k) {
      const cv::Point2f d = mapped[k] - proj_in[k];
      sum += d.dot(d);
    }
    if (std::sqrt(sum / static_cast<double>(mapped.size())) > options.max_fit_rms_px) continue;
    std::vector<cv::Point2f> corner{cv::Point2f(static_cast<float>(c.x()), static_cast<float>(c.y()))}, at;
    cv::perspectiveTransform(corner, at, hm);
    if (at[0].x < -0.5f || at[0].y < -0.5f || at[0].x > projector_width - 0.5f || at[0].y > projector_height - 0.5f)
      continue;
    out.ids.push_back(camera.ids[i]);
    out.pixels.emplace_back(at[0].x, at[0].y);
  }
  return out;
}

}  // namespace facecap::calib
