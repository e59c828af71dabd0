#include "facecap/fusion/landmark_drawing.h"

#include <opencv2/imgproc.hpp>

#include "facecap/fusion/face_box.h"
#include "facecap/fusion/ibug68.h"

namespace facecap::fusion {
namespace {

const cv::Scalar kBoxColour(255, 200, 0);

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

// Line width and cross arm, following the face's size, so a 150-pixel portrait and a 1280-pixel
// photo both read at a glance.
struct Pen {
  int thickness, arm;
};
Pen pen_for(const std::vector<cv::Point2d>& points) {
  const double eyes = cv::norm(points[kIbugOuterEyeRight] - points[kIbugOuterEyeLeft]);
  return {std::max(1, int(eyes / 150)), std::max(2, int(eyes / 40))};
}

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

void draw_landmark_points(cv::Mat& canvas, const std::vector<cv::Point2d>& points, const std::vector<bool>& from_operator) {
  const Pen pen = pen_for(points);
  draw_contours(canvas, points, kDetectorLandmarkColour * 0.6, pen.thickness);
  for (std::size_t i = 0; i < points.size(); ++i)
    draw_cross(canvas, points[i], pen.arm, from_operator[i] ? kOperatorLandmarkColour : kDetectorLandmarkColour,
               pen.thickness);
}

cv::Mat draw_landmarks(const cv::Mat& photo, const FaceLandmarks& landmarks, const std::vector<cv::Point2d>& reference) {
  cv::Mat out = bgr8(photo).clone();
  const Pen pen = pen_for(landmarks.points);
  if (landmarks.face_box) {
    const cv::Rect2d& b = *landmarks.face_box;
    cv::rectangle(out, fixed({b.x, b.y}), fixed({b.x + b.width, b.y + b.height}), kBoxColour, pen.thickness,
                  cv::LINE_AA, kShift);
  }
  if (reference.size() == landmarks.points.size()) {
    draw_contours(out, reference, kReferenceLandmarkColour, pen.thickness);
    for (const cv::Point2d& p : reference) draw_cross(out, p, pen.arm, kReferenceLandmarkColour, pen.thickness);
  }
  std::vector<bool> from_operator(landmarks.sources.size());
  for (std::size_t i = 0; i < from_operator.size(); ++i)
    from_operator[i] = landmarks.sources[i] == LandmarkSource::operator_file;
  draw_landmark_points(out, landmarks.points, from_operator);
  return out;
}

}  // namespace facecap::fusion
