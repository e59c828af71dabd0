#pragma once
// Wrinkle regions chosen from the textures themselves (docs/formats.md, "Wrinkle regions"): where a
// base face's texture is darker than the neutral's along a line, that line is one of the person's
// own wrinkles. The finder traces those lines in every target (ridge_map.h), groups the lines that
// lie on the same skin in several targets into one region, keeps the strongest regions, and gives
// each a short polyline along its axis: in the neutral (the union of the targets' lines, since a
// pixel shows the same skin in every normalised texture) and in every target that draws it.

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "facecap/blend/model.h"
#include "facecap/blend/wrinkles.h"
#include "facecap/fusion/ridge_map.h"

namespace facecap::fusion {

struct WrinkleFinderOptions {
  // Lengths below are for a 1024 px wide texture and scale with the texture's width.
  RidgeMapOptions ridges;               // its sigmas too are for 1024 px
  double min_strength = 2.0;            // levels: weaker line strength is not a furrow
  double min_length_px = 16;            // a shorter trace is a pore or noise, not a wrinkle
  double max_gap_px = 12;               // a furrow that fades this long is still one line
  double group_radius_px = 4;           // traces of two targets this close lie on the same skin
  int max_regions = 20;
  int polyline_points = 3;              // points per polyline, evenly along the axis (>= 2)
  // Where to look (CV_8UC1, non-zero = skin that may wrinkle; the texture's size), or empty for
  // everywhere. Fusion leaves out the eyes, the lips' opening and texels the photos did not see.
  cv::Mat mask;
  // The name of the part of the face a point lies in ("forehead"); regions are named NAME_1,
  // NAME_2, ... by it. Without one every region is named "wrinkle_N".
  std::function<std::string(const cv::Point2f&)> area_name;

  // Empty when valid, else what is wrong ("max_regions must be >= 1").
  std::string validate() const;
};

struct FoundWrinkle {
  std::string name;
  double score = 0;                  // summed over its targets: mean strength x length in pixels
  std::vector<std::string> targets;  // the targets that draw it, strongest first
};

struct WrinkleFinding {
  blend::WrinkleSet wrinkles;        // the regions, strongest first
  std::vector<FoundWrinkle> found;   // the same order
  int traces = 0;                    // line traces found over all targets before grouping
};

// Throws facecap::Error: usage (options), inconsistent (textures of different sizes, a mask of
// another size).
WrinkleFinding find_wrinkle_regions(const cv::Mat& neutral_texture,
                                    const std::vector<std::pair<std::string, cv::Mat>>& target_textures,
                                    const WrinkleFinderOptions& options = {});

// The same on a model's own textures (every target's against the neutral's).
WrinkleFinding find_wrinkle_regions(const blend::Model& model, const WrinkleFinderOptions& options = {});

}  // namespace facecap::fusion
