#pragma once
// A photo's 68 iBUG landmarks in a file (docs/formats.md, "Landmark files"), as an operator or the
// console writes them to correct the detector: iBUG 300-W `.pts` (1-based pixels, so each point is
// shifted by -1 to the project's convention, the top-left pixel's centre at (0, 0)) or the
// project's JSON (`facecap-landmarks2d`, whose points may be null: "use the detector's").
// A take NAME's file is DIR/NAME.pts or DIR/NAME.json (`--landmarks DIR`).

#include <filesystem>
#include <optional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace facecap::fusion {

// 68 entries in iBUG order, pixels in the project's convention; an empty entry leaves the point to
// the detector.
using LandmarkOverrides = std::vector<std::optional<cv::Point2d>>;

// What a written file carries besides the points: where each came from and the face box.
struct LandmarkFileExtras {
  std::vector<std::string> sources;  // per point ("detector", "operator"), or empty
  std::optional<cv::Rect2d> face_box;
};

// Reads a .pts or .json landmark file (by extension). Throws facecap::Error: file_not_found,
// malformed (not 68 points, garbage, a point that is not a finite number), unsupported_version
// (a JSON file of another format or version), usage (another extension); each names the file.
LandmarkOverrides read_landmark_file(const std::filesystem::path& path);
LandmarkOverrides read_pts(const std::filesystem::path& path);
LandmarkOverrides read_landmarks2d_json(const std::filesystem::path& path);

// Whether `path` names a landmark file by its extension (.pts or .json, any case).
bool is_landmark_file_path(const std::filesystem::path& path);

// The file's text. .pts needs all 68 points; JSON writes null for an empty one.
std::string format_pts(const std::vector<cv::Point2d>& points);
std::string format_landmarks2d_json(const LandmarkOverrides& points, const LandmarkFileExtras& extras = {});
// Writes `points` (68) to a .pts or .json file (by extension), atomically. Throws facecap::Error:
// usage (another extension, or a .pts with an empty point), io.
void write_landmark_file(const std::filesystem::path& path, const LandmarkOverrides& points,
                         const LandmarkFileExtras& extras = {});

// The landmark file of take `take` in `dir`: DIR/TAKE.pts or DIR/TAKE.json, or nothing when
// neither exists. Throws facecap::Error (inconsistent) when both do, naming them.
std::optional<std::filesystem::path> take_landmark_file(const std::filesystem::path& dir, const std::string& take);

}  // namespace facecap::fusion
