#include "facecap/fusion/landmark_drawing.h"

#include <opencv2/imgproc.hpp>

#include "facecap/fusion/face_box.h"
#include "facecap/fusion/ibug68.h"

namespace facecap::fusion {
namespace {

const cv::Scalar kDetectorColour(60, 220, 60), kOperatorColour(0, 140, 255), kReferenceColour(255, 0, 255),
    kBoxColour(255, 200, 0);

// The iBUG contours as runs of consecutive points; `closed` joins the last to the first.
struct Contour {
  int first, last;
  bool closed;
};
constexpr Contour kContours[] = {{0, 16, false},  {17, 21, false}, {22, 26, false}, {27, 30, false}, {31, 35, false},
                                 {36, 41, true},  {42, 47, true},  {48, 59, true},  {60, 67, true}};

// Sub-pixel drawing: OpenCV's shift bits.
constexpr int kShift = 4;
cv::Point fixed(const cv::Point2d& p) { return {cvRound(p.x * (1 << kShift)), cvRound(p.y * (1 << kShift))}; }

void draw_contours(cv::Mat& out, const std::vector<cv::Point2d>& points, const cv::Scalar& colour, int thickness) {
  for (const Contour& c : kContours)
    for (int i = c.first; i <= c.last; ++i) {
      const int next = i < c.last ? i + 1 : (c.closed ? c.first : -1);
      if (next >= 0) cv::line(out, fixed(points[i]), fixed(points[next]), colour, thickness, cv::LINE_AA, kShift);
    }
}

void draw_cross(cv::Mat& out, const cv::Point2d& p, int arm, const cv::Scalar& colour, int thickness) {
  cv::line(out, fixed(p + cv::Point2d(-arm, 0)), fixed(p + cv::Point2d(arm, 0)), colour, thickness, cv::LINE_AA, kShift);
  cv::line(out, fixed(p + cv::Point2d(0, -arm)), fixed(p + cv::Point2d(0, arm)), colour, thickness, cv::LINE_AA, kShift);
}

}  // namespace

cv::Mat draw_landmarks(const cv::Mat& photo, const FaceLandmarks& landmarks, const std::vector<cv::Point2d>& reference) {
  cv::Mat out = bgr8(photo).clone();
  // Line widths and crosses follow the face's size, so a 150-pixel portrait and a 1280-pixel
  // photo both read at a glance.
  const double eyes = cv::norm(landmarks.points[kIbugOuterEyeRight] - landmarks.points[kIbugOuterEyeLeft]);
  const int thickness = std::max(1, int(eyes / 150)), arm = std::max(2, int(eyes / 40));
  if (landmarks.face_box) {
    const cv::Rect2d& b = *landmarks.face_box;
    cv::rectangle(out, fixed({b.x, b.y}), fixed({b.x + b.width, b.y + b.height}), kBoxColour, thickness, cv::LINE_AA,
                  kShift);
  }
  if (reference.size() == landmarks.points.size()) {
    draw_contours(out, reference, kReferenceColour, thickness);
    for (const cv::Point2d& p : reference) draw_cross(out, p, arm, kReferenceColour, thickness);
  }
  draw_contours(out, landmarks.points, kDetectorColour * 0.6, thickness);
  for (std::size_t i = 0; i < landmarks.points.size(); ++i)
    draw_cross(out, landmarks.points[i], arm,
               landmarks.sources[i] == LandmarkSource::detector ? kDetectorColour : kOperatorColour, thickness);
  return out;
}

}  // namespace facecap::fusion
