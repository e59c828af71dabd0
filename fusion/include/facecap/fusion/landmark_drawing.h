#pragma once
// A picture of a photo's landmarks for an operator to check (facecap landmarks --draw): the photo
// in colour, the face box, each point as a small cross joined along the iBUG contours (jaw, brows,
// nose, eyes, lips), detector points in green and an operator's in orange, and optionally
// reference points (ground truth, an annotation) in magenta.

#include <opencv2/core.hpp>
#include <vector>

#include "facecap/fusion/landmarks.h"

namespace facecap::fusion {

// An 8-bit BGR picture the photo's size.
cv::Mat draw_landmarks(const cv::Mat& photo, const FaceLandmarks& landmarks,
                       const std::vector<cv::Point2d>& reference = {});

}  // namespace facecap::fusion
