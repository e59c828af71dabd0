#include "facecap/calib/captures.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"

namespace facecap::calib {
namespace {

std::vector<std::filesystem::path> pngs_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".png") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

int opencv_graycode_frame_count(int projector_width, int projector_height) {
  const int columns = static_cast<int>(std::ceil(std::log2(projector_width)));
  const int rows = static_cast<int>(std::ceil(std::log2(projector_height)));
  return 2 * (columns + rows) + 2;
}

Captures read_captures(const std::filesystem::path& dir) {
  const std::filesystem::path manifest_path = dir / "manifest.json";
  const std::string text = read_file(manifest_path, 16u << 20);
  nlohmann::json m;
  try {
    m = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::malformed, manifest_path.string(), std::string("not JSON: ") + e.what());
  }
  if (!m.is_object() || m.value("format", std::string()) != "facecap-calib-captures")
    throw Error(ErrorKind::unsupported_version, manifest_path.string(), "format is not facecap-calib-captures");
  if (!m.contains("version") || !m["version"].is_number_integer() || m["version"].get<int>() != 1)
    throw Error(ErrorKind::unsupported_version, manifest_path.string(), "version must be 1");
  if (!m.contains("poses") || !m["poses"].is_array() || m["poses"].empty())
    throw Error(ErrorKind::malformed, manifest_path.string(), "'poses' must be a non-empty list of pose names");
  Captures c;
  c.dir = dir;
  c.board_file = dir / (m.contains("board") && m["board"].is_string() ? m["board"].get<std::string>() : "board.yaml");
  for (const auto& p : m["poses"]) {
    if (!p.is_string()) throw Error(ErrorKind::malformed, manifest_path.string(), "pose names must be strings");
    const std::string name = p.get<std::string>();
    if (name.empty() || name.find('/') != std::string::npos || name.find("..") != std::string::npos)
      throw Error(ErrorKind::malformed, manifest_path.string(), "pose name '" + name + "' is not a plain folder name");
    CapturePose pose{name, dir / "poses" / name / "photo.png", dir / "poses" / name / "range"};
    std::error_code ec;
    if (!std::filesystem::exists(pose.photo, ec))
      throw Error(ErrorKind::file_not_found, pose.photo.string(), "pose " + name + " has no photo");
    if (!std::filesystem::is_directory(pose.range_dir, ec))
      throw Error(ErrorKind::file_not_found, pose.range_dir.string(), "pose " + name + " has no range scan folder");
    c.poses.push_back(pose);
  }
  return c;
}

namespace {

// Projector size and frame files of a scan folder, checked against the OpenCV layout.
std::vector<std::filesystem::path> scan_layout(const std::filesystem::path& scan_dir, int default_projector_width,
                                               int default_projector_height, ScanFrames* info) {
  ScanFrames& scan = *info;
  scan.projector_width = default_projector_width;
  scan.projector_height = default_projector_height;
  std::error_code ec;
  const auto sequence = scan_dir / "sequence.json";
  if (std::filesystem::exists(sequence, ec)) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(read_file(sequence, 16u << 20));
    } catch (const nlohmann::json::exception& e) {
      throw Error(ErrorKind::malformed, sequence.string(), std::string("not JSON: ") + e.what());
    }
    if (j.contains("projector") && j["projector"].is_object()) {
      scan.projector_width = j["projector"].value("width", 0);
      scan.projector_height = j["projector"].value("height", 0);
    } else {
      scan.projector_width = j.value("projector_width", 0);
      scan.projector_height = j.value("projector_height", 0);
    }
    if (scan.projector_width < 2 || scan.projector_height < 2)
      throw Error(ErrorKind::malformed, sequence.string(), "no projector width/height");
  }
  const auto frames_dir = std::filesystem::is_directory(scan_dir / "frames", ec) ? scan_dir / "frames" : scan_dir;
  const auto files = pngs_in(frames_dir);
  const int expected = opencv_graycode_frame_count(scan.projector_width, scan.projector_height);
  if (static_cast<int>(files.size()) != expected)
    throw Error(ErrorKind::inconsistent, frames_dir.string(),
                std::to_string(files.size()) + " frames, but the Gray-code sequence of a " +
                    std::to_string(scan.projector_width) + "x" + std::to_string(scan.projector_height) +
                    " projector has " + std::to_string(expected) + " (patterns missing?)");
  return files;
}

}  // namespace

void check_scan(const std::filesystem::path& scan_dir, int default_projector_width, int default_projector_height) {
  ScanFrames info;
  scan_layout(scan_dir, default_projector_width, default_projector_height, &info);
}

ScanFrames read_scan(const std::filesystem::path& scan_dir, int default_projector_width, int default_projector_height) {
  ScanFrames scan;
  const auto files = scan_layout(scan_dir, default_projector_width, default_projector_height, &scan);
  for (const auto& f : files) {
    scan.frames.push_back(read_image(f));
    if (scan.frames.back().size() != scan.frames.front().size())
      throw Error(ErrorKind::inconsistent, f.string(), "frame size differs from the sequence's first frame");
  }
  return scan;
}

PoseObservations observe_pose(const BoardSpec& board, const CapturePose& pose, int default_projector_width,
                              int default_projector_height) {
  PoseObservations out;
  BoardDetector detector(board);
  out.photo = detector.detect(read_image(pose.photo));
  const ScanFrames scan = read_scan(pose.range_dir, default_projector_width, default_projector_height);
  out.projector_width = scan.projector_width;
  out.projector_height = scan.projector_height;
  out.range_camera = detector.detect(scan.white());
  std::vector<cv::Mat> grey;
  for (const cv::Mat& f : scan.frames) {
    cv::Mat g = to_grey8(f);
    grey.push_back(g);
  }
  const DecodedMap decoded = decode_opencv_graycode(grey, scan.projector_width, scan.projector_height);
  out.range_projector = projector_corners(out.range_camera, decoded, scan.projector_width, scan.projector_height);
  return out;
}

}  // namespace facecap::calib
