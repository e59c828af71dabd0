#pragma once
// Measures of a landmark detector against reference points, shared by the landmark tests: the
// normalised mean error of 300-W (mean point-to-point error over the outer-eye-corner distance)
// and per-region means (fusion/ibug68.h).

#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace facecap::test {

struct LandmarkErrors {
  double mean_px = 0;      // over the points compared
  double inner_mean_px = 0;  // iBUG 18-68
  double normalised = 0;   // mean_px / outer-eye-corner distance (of the reference)
  std::map<std::string, double> region_mean_px;
  cv::Point2d mean_offset;  // found minus reference, averaged: a shift common to every point
  int compared = 0;
};

// Compares `found` with `reference` (68 each) where `use` is true (all when empty).
LandmarkErrors landmark_errors(const std::vector<cv::Point2d>& found, const std::vector<cv::Point2d>& reference,
                               const std::vector<bool>& use = {});

std::string describe(const LandmarkErrors& e, double mm_per_px = 0);

}  // namespace facecap::test
