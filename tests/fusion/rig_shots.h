#pragma once
// Photos of the virtual subject rendered through sim's VirtualRig for the landmark tests, with where
// the rig's ground truth puts the 68 landmarks in each (the true landmarks projected by the true rig)
// and which of them the photo camera sees. Ground truth only grades; it never reaches the detector.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace facecap::test {

struct RigShot {
  std::string expression;
  cv::Mat photo;  // 8-bit BGR
  std::vector<cv::Point2d> truth;
  std::vector<bool> visible;
  double mm_per_px = 0;  // at the landmarks' mean depth
};

// One photo per expression (take k with the head pose of take k), at width x height, of the subject
// in skin type `skin` (sim/skin_tone.h; 0: the head scan's own).
std::vector<RigShot> render_rig_shots(int width, int height, const std::vector<std::string>& expressions, int skin = 0);

}  // namespace facecap::test
