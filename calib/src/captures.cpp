#include "facecap/calib/captures.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <nlohmann/json.hpp>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/structured_light/decode.h"
#include "facecap/structured_light/scan_frames.h"
#include "facecap/structured_light/sequence.h"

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

void check_scan(const std::filesystem::path& scan_dir, int default_projector_width, int default_projector_height) {
  std::error_code ec;
  if (!std::filesystem::is_directory(scan_dir, ec))
    throw Error(ErrorKind::file_not_found, scan_dir.string(), "no such scan folder");
  const auto sequence_path = scan_dir / "sequence.json";
  const bool has_sequence = std::filesystem::exists(sequence_path, ec);
  const structured_light::PatternSequence sequence =
      has_sequence ? structured_light::read_sequence(sequence_path)
                   : structured_light::opencv_graycode_layout(default_projector_width, default_projector_height);
  const auto frames_dir = std::filesystem::is_directory(scan_dir / "frames", ec) ? scan_dir / "frames" : scan_dir;
  const auto files = pngs_in(frames_dir);
  if (static_cast<int>(files.size()) != sequence.size())
    throw Error(ErrorKind::inconsistent, frames_dir.string(),
                std::to_string(files.size()) + " frames, but the sequence " +
                    (has_sequence ? "of " + sequence_path.string() : std::string("(OpenCV Gray-code layout)")) +
                    " for a " + std::to_string(sequence.width()) + "x" + std::to_string(sequence.height()) +
                    " projector has " + std::to_string(sequence.size()) + " (patterns missing?)");
}

PoseObservations observe_pose(const BoardSpec& board, const CapturePose& pose, int default_projector_width,
                              int default_projector_height) {
  PoseObservations out;
  BoardDetector detector(board);
  out.photo = detector.detect(read_image(pose.photo));
  std::error_code ec;
  const bool has_sequence = std::filesystem::exists(pose.range_dir / "sequence.json", ec);
  const structured_light::ScanFrames scan = structured_light::read_scan_frames(
      pose.range_dir,
      has_sequence ? std::nullopt : std::optional<cv::Size>(cv::Size(default_projector_width, default_projector_height)));
  const structured_light::Decoded decoded = structured_light::decode(scan.sequence, scan.images);
  out.projector_width = scan.sequence.width();
  out.projector_height = scan.sequence.height();
  // The white frame, or in a sequence without one the brighter of the coarsest Gray pair.
  const cv::Mat white_frame = to_grey8(decoded.white);
  out.range_camera = detector.detect(white_frame);
  out.range_projector = projector_corners(out.range_camera, {decoded.column, decoded.row}, out.projector_width,
                                          out.projector_height);
  return out;
}

}  // namespace facecap::calib
