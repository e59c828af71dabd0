#include "facecap/fusion/rigid_areas.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "facecap/core/error.h"

namespace facecap::fusion {
namespace {

// iBUG 68 indices (0-based).
constexpr int kBrowFirst = 17, kBrowLast = 26, kNoseRoot = 27, kNoseBridgeEnd = 29, kNoseTip = 30;
constexpr int kInnerCanthusRight = 39, kInnerCanthusLeft = 42;

cv::Point to_cv(const Eigen::Vector2d& p) { return {int(std::lround(p.x())), int(std::lround(p.y()))}; }

void fill(cv::Mat& mask, const std::vector<Eigen::Vector2d>& polygon) {
  std::vector<cv::Point> pts;
  for (const auto& p : polygon) pts.push_back(to_cv(p));
  cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255));
}

void check_landmarks(const std::vector<Eigen::Vector2d>& lm) {
  if (lm.size() != 68)
    throw Error(ErrorKind::malformed, "landmarks", "need the 68 iBUG points, not " + std::to_string(lm.size()));
  for (const auto& p : lm)
    if (!p.allFinite()) throw Error(ErrorKind::malformed, "landmarks", "a point is not finite");
}

}  // namespace

bool RigidAreaOptions::IsValid(std::string* error) const {
  std::string why;
  if (!(forehead_gap >= 0 && forehead_height > forehead_gap)) why = "forehead_height must exceed forehead_gap >= 0";
  else if (!(bridge_half_width > 0)) why = "bridge_half_width must be positive";
  else if (!forehead && !nose_bridge) why = "at least one area is needed";
  if (error) *error = why;
  return why.empty();
}

cv::Mat rigid_area_mask(const std::vector<Eigen::Vector2d>& lm, cv::Size photo_size, const RigidAreaOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw Error(ErrorKind::usage, "rigid area options", why);
  check_landmarks(lm);
  const Eigen::Vector2d up_vector = lm[kNoseRoot] - lm[kNoseTip];
  const double nose = up_vector.norm(), eyes = (lm[kInnerCanthusLeft] - lm[kInnerCanthusRight]).norm();
  if (!(nose > 1 && eyes > 1)) throw Error(ErrorKind::malformed, "landmarks", "the nose or the eyes have no length");
  const Eigen::Vector2d up = up_vector / nose, across(-up.y(), up.x());
  cv::Mat mask(photo_size, CV_8U, cv::Scalar(0));
  if (options.forehead) {
    std::vector<Eigen::Vector2d> polygon;
    for (int i = kBrowFirst; i <= kBrowLast; ++i) polygon.push_back(lm[i] + options.forehead_gap * nose * up);
    for (int i = kBrowLast; i >= kBrowFirst; --i) polygon.push_back(lm[i] + options.forehead_height * nose * up);
    fill(mask, polygon);
  }
  if (options.nose_bridge) {
    const Eigen::Vector2d w = options.bridge_half_width * eyes * across;
    fill(mask, {lm[kNoseRoot] - w, lm[kNoseRoot] + w, lm[kNoseBridgeEnd] + w, lm[kNoseBridgeEnd] - w});
  }
  return mask;
}

cv::Mat rigid_area_mask(const std::vector<cv::Point2d>& landmarks, cv::Size photo_size,
                        const RigidAreaOptions& options) {
  std::vector<Eigen::Vector2d> points;
  for (const cv::Point2d& p : landmarks) points.emplace_back(p.x, p.y);
  return rigid_area_mask(points, photo_size, options);
}

}  // namespace facecap::fusion
