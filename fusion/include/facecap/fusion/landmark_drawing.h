#pragma once
// A picture of a photo's landmarks for an operator to check (facecap landmarks --draw, and the
// fit pictures of facecap build --debug, build_pictures.h): the photo in colour, the face box, each
// point as a small cross joined along the iBUG contours (jaw, brows, nose, eyes, lips), detector
// points in green and an operator's in orange, and optionally reference points (ground truth, an
// annotation) in magenta.

#include <opencv2/core.hpp>
#include <vector>

#include "facecap/fusion/landmarks.h"

namespace facecap::fusion {

// The crosses' colours (BGR), for whoever looks for them in a picture.
inline const cv::Scalar kDetectorLandmarkColour(60, 220, 60), kOperatorLandmarkColour(0, 140, 255),
    kReferenceLandmarkColour(255, 0, 255);

// An 8-bit BGR picture the photo's size.
cv::Mat draw_landmarks(const cv::Mat& photo, const FaceLandmarks& landmarks,
                       const std::vector<cv::Point2d>& reference = {});

// Draws 68 points (iBUG order) onto `canvas` (8-bit BGR) in place: the contours joined, each point
// a cross, in the operator's colour where `from_operator[i]`, else the detector's. Lines and crosses
// scale with the distance between the outer eye corners. The caller checks the counts (68 each).
void draw_landmark_points(cv::Mat& canvas, const std::vector<cv::Point2d>& points, const std::vector<bool>& from_operator);

}  // namespace facecap::fusion
