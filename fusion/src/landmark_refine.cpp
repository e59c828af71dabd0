#include "facecap/fusion/landmark_refine.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "facecap/fusion/ibug68.h"

namespace facecap::fusion {
namespace {

// A run of iBUG points along one contour (0-based, inclusive); `closed` wraps around.
struct Run {
  int first, last;
  bool closed;
};
constexpr Run kOuterLip{48, 59, true}, kInnerLip{60, 67, true}, kRightBrow{17, 21, false}, kLeftBrow{22, 26, false},
    kRightEye{36, 41, true}, kLeftEye{42, 47, true}, kJaw{0, 16, false};

// The image evidence the steps read: the photo smoothed to the scale of the search, its
// gradients and its corner response, all as float.
struct Evidence {
  cv::Mat smooth, gx, gy, corners;
};

Evidence evidence_of(const cv::Mat& grey, double radius_px) {
  Evidence e;
  grey.convertTo(e.smooth, CV_32F);
  // Smooth a little in proportion to the search: noise and skin texture must not outshout the
  // feature's own edge, which is several pixels wide at the rig's resolution.
  const double sigma = std::max(0.8, radius_px / 8);
  cv::GaussianBlur(e.smooth, e.smooth, cv::Size(), sigma);
  cv::Sobel(e.smooth, e.gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(e.smooth, e.gy, CV_32F, 0, 1, 3, 1.0 / 8);
  cv::cornerMinEigenVal(e.smooth, e.corners, std::max(3, int(sigma * 2) | 1), 3);
  return e;
}

float sample(const cv::Mat& m, const cv::Point2d& p) {
  const int x = int(std::floor(p.x)), y = int(std::floor(p.y));
  if (x < 0 || y < 0 || x + 1 >= m.cols || y + 1 >= m.rows) return 0;
  const float fx = float(p.x - x), fy = float(p.y - y);
  const float* r0 = m.ptr<float>(y) + x;
  const float* r1 = m.ptr<float>(y + 1) + x;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

// A Gaussian prior on the move: the network's point is right more often than not.
double prior(double distance, double radius) { return std::exp(-0.5 * (distance * distance) / (radius * radius * 0.36)); }

cv::Point2d strongest_corner(const Evidence& e, const cv::Point2d& at, double radius) {
  cv::Point2d best = at;
  double best_score = 0;
  const int r = int(std::ceil(radius));
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const double d = std::hypot(dx, dy);
      if (d > radius) continue;
      const cv::Point2d p = at + cv::Point2d(dx, dy);
      const double score = sample(e.corners, p) * prior(d, radius);
      if (score > best_score) best_score = score, best = p;
    }
  return best;
}

// The point moved along the contour's normal to where the image's gradient across the contour is
// strongest (weighted by the prior), to a tenth of a pixel.
cv::Point2d strongest_edge(const Evidence& e, const cv::Point2d& at, const cv::Point2d& normal, double radius) {
  double best_t = 0, best_score = 0;
  for (double t = -radius; t <= radius; t += 0.25) {
    const cv::Point2d p = at + t * normal;
    const double across = std::abs(sample(e.gx, p) * normal.x + sample(e.gy, p) * normal.y);
    const double score = across * prior(std::abs(t), radius);
    if (score > best_score) best_score = score, best_t = t;
  }
  return at + best_t * normal;
}

void refine_run(const Evidence& e, std::vector<cv::Point2d>& points, const Run& run, double radius) {
  const std::vector<cv::Point2d> before = points;
  const int n = run.last - run.first + 1;
  for (int k = 0; k < n; ++k) {
    const int prev = run.first + (k == 0 ? (run.closed ? n - 1 : 0) : k - 1);
    const int next = run.first + (k == n - 1 ? (run.closed ? 0 : n - 1) : k + 1);
    const cv::Point2d tangent = before[next] - before[prev];
    const double length = cv::norm(tangent);
    if (length < 1e-6) continue;
    const cv::Point2d normal(-tangent.y / length, tangent.x / length);
    points[run.first + k] = strongest_edge(e, before[run.first + k], normal, radius);
  }
}

// The lid points only (not the corners, which the corner step owns): 2, 3, 5, 6 of each eye run.
void refine_lids(const Evidence& e, std::vector<cv::Point2d>& points, const Run& eye, double radius) {
  const std::vector<cv::Point2d> before = points;
  for (int k : {1, 2, 4, 5}) {
    const int i = eye.first + k;
    const cv::Point2d tangent = before[i + 1] - before[i - 1];
    const double length = cv::norm(tangent);
    if (length < 1e-6) continue;
    points[i] = strongest_edge(e, before[i], {-tangent.y / length, tangent.x / length}, radius);
  }
}

}  // namespace

bool RefineOptions::IsValid(std::string* error) const {
  if (!(search_fraction > 0 && search_fraction < 0.5)) {
    if (error) *error = "search_fraction must be in (0, 0.5)";
    return false;
  }
  return true;
}

void refine_landmarks(const cv::Mat& grey, std::vector<cv::Point2d>& points, const RefineOptions& o) {
  if (!(o.eye_corners || o.mouth_corners || o.lips || o.brows || o.lids || o.jaw)) return;
  const double eyes = cv::norm(points[kIbugOuterEyeRight] - points[kIbugOuterEyeLeft]);
  const double radius = std::max(1.5, o.search_fraction * eyes);
  const Evidence e = evidence_of(grey, radius);
  if (o.lips) {
    refine_run(e, points, kOuterLip, radius);
    refine_run(e, points, kInnerLip, radius);
  }
  if (o.brows) {
    refine_run(e, points, kRightBrow, radius);
    refine_run(e, points, kLeftBrow, radius);
  }
  if (o.lids) {
    refine_lids(e, points, kRightEye, radius);
    refine_lids(e, points, kLeftEye, radius);
  }
  if (o.jaw) refine_run(e, points, kJaw, radius);
  if (o.eye_corners)
    for (int i : {36, 39, 42, 45}) points[i] = strongest_corner(e, points[i], radius);
  if (o.mouth_corners)
    for (int i : {48, 54}) points[i] = strongest_corner(e, points[i], radius);
}

}  // namespace facecap::fusion
