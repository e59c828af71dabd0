#pragma once
// Line traces of a line-strength map (ridge_map.h): the map thinned to its centre lines across the
// lines' directions, thresholded with hysteresis, thinned to one-pixel curves, cut at junctions so that crossing or branching lines become separate traces, and each
// trace's pixels with its mean strength. Internal to fusion's wrinkle finder.

#include <vector>

#include <opencv2/core.hpp>

namespace facecap::fusion::internal {

struct LineTrace {
  std::vector<cv::Point> pixels;
  double mean_strength = 0;
  double length_px() const { return double(pixels.size()); }
};

// Traces of at least `min_length_px` pixels where `strength` > `min_strength` and `mask` (empty =
// everywhere) is non-zero; `direction` is the lines' direction map from dark_line_strength.
std::vector<LineTrace> trace_lines(const cv::Mat& strength, const cv::Mat& direction, const cv::Mat& mask,
                                   double min_strength, double min_length_px);

// An axis through points: their mean and principal direction (unit).
struct Axis {
  cv::Point2f centre;
  cv::Point2f direction;
};
Axis principal_axis(const std::vector<cv::Point>& pixels);

// `count` points along the pixels ordered by their position on `axis`: the first and last at the
// ends, the others evenly between, each the mean of the pixels near its place on the axis.
std::vector<cv::Point2f> polyline_along(const std::vector<cv::Point>& pixels, const Axis& axis, int count);

}  // namespace facecap::fusion::internal
