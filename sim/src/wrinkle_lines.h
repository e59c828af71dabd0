#pragma once
// Where a person's expression wrinkles lie (internal to sim/): the strokes of a wrinkle group in
// the subject's reference view, drawn per identity from a seeded stream, so that one person shows
// the same wrinkles in every expression and another person others.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace facecap::sim {

// One wrinkle line: reference-view pixels and, per point, its depth as a share of the group's
// (tapering to nothing at the line's free ends).
struct WrinkleStroke {
  std::string region;  // "forehead", "glabella_left", ... (docs/formats.md)
  std::vector<cv::Point2d> px;
  std::vector<float> depth;
};

// The strokes of `group` ("forehead", "glabella", "crows_feet", "lower_lid", "nasolabial",
// "nose_bridge", "chin_dimple") for `identity`, placed from the 68 landmarks' pixels `L` of the
// reference view at `px_per_mm` pixels per millimetre: irregular spacing, length, depth and
// curvature, tapered ends, and now and then a branch (docs/formats.md, "Virtual rig ground truth").
// Identity 0 keeps the evenly spaced strokes of one depth it has always had.
std::vector<WrinkleStroke> wrinkle_strokes(const std::string& group, const std::vector<cv::Point2d>& L, double px_per_mm,
                                           int identity);

}  // namespace facecap::sim
