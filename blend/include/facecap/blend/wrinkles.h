#pragma once
// Wrinkle regions of a base-face model (MODEL_DIR/wrinkles.json, docs/formats.md): for each region
// (forehead lines, crow's feet, ...) the polyline that is the wrinkle's axis in each target's
// texture, in texture pixels (centre of the top-left pixel is (0, 0)). The neutral's polyline says
// where the axis lies at rest; a target without a polyline for a region does not wrinkle there.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace facecap::blend {

using Polyline = std::vector<cv::Point2f>;

struct WrinkleRegion {
  std::string name;
  Polyline neutral;                          // at least two points
  std::map<std::string, Polyline> targets;   // by target name; at least two points each
};

struct WrinkleSet {
  static constexpr int kVersion = 1;
  int texture_width = 0;   // the texture size the pixel coordinates refer to
  int texture_height = 0;
  std::vector<WrinkleRegion> regions;
};

// Reads wrinkles.json. Throws facecap::Error: file_not_found, malformed (naming the file and the
// region), unsupported_version.
WrinkleSet read_wrinkles(const std::filesystem::path& path);
WrinkleSet parse_wrinkles(const std::string& json_text, const std::string& source_name);

std::string format_wrinkles(const WrinkleSet& set);
// Atomic write; throws facecap::Error (io).
void write_wrinkles(const WrinkleSet& set, const std::filesystem::path& path);

// Length of a polyline in pixels.
double polyline_length(const Polyline& line);

// `count` points spaced evenly along the polyline by arc length, first and last on its ends
// (count >= 2). Polylines of different targets correspond by normalised arc length.
Polyline resample_polyline(const Polyline& line, int count);

}  // namespace facecap::blend
