#pragma once
// Calibration captures on disk (docs/formats.md "Calibration captures"): what `facecap sim calib`
// writes and `facecap calib rig` / `calib check` read, and the board corners every device saw.

#include <filesystem>
#include <string>
#include <vector>

#include "facecap/calib/board.h"
#include "facecap/calib/board_detector.h"
#include "facecap/calib/projector_calibration.h"

namespace facecap::calib {

struct CapturePose {
  std::string name;                 // "000", ...
  std::filesystem::path photo;      // DIR/poses/NNN/photo.png
  std::filesystem::path range_dir;  // DIR/poses/NNN/range (a raw scan folder)
};

struct Captures {
  std::filesystem::path dir;
  std::filesystem::path board_file;  // DIR/board.yaml as the manifest names it
  std::vector<CapturePose> poses;
};

// Reads DIR/manifest.json. Throws facecap::Error: file_not_found (manifest, a pose's photo or
// range folder), malformed (not JSON, missing keys), unsupported_version (format/version).
Captures read_captures(const std::filesystem::path& dir);

// One raw scan folder: its frames in sequence order and the projector's size.
struct ScanFrames {
  std::vector<cv::Mat> frames;
  int projector_width = 0;
  int projector_height = 0;
  const cv::Mat& white() const { return frames[frames.size() - 2]; }
};

// Reads SCAN/frames/*.png (or, for a folder without frames/, its own *.png in name order, as
// ../shared/data's procam captures are laid out). The projector size comes from
// SCAN/sequence.json when there is one (keys projector.width/height or projector_width/height),
// else from `default_projector_width/height`. Only the OpenCV GrayCodePattern layout (column then
// row bit planes with inverses, then white and black) is decoded here. Throws facecap::Error:
// file_not_found (no frames), inconsistent (frame count not that of the layout, naming the
// folder; a pose missing its patterns), malformed (unreadable frames).
ScanFrames read_scan(const std::filesystem::path& scan_dir, int default_projector_width, int default_projector_height);

// The checks of read_scan that need no pixels (projector size, frame count), so that a captures
// folder with one incomplete pose fails at once, before any pose is decoded.
void check_scan(const std::filesystem::path& scan_dir, int default_projector_width, int default_projector_height);

// Number of frames the OpenCV Gray-code layout has for a projector (patterns + white + black).
int opencv_graycode_frame_count(int projector_width, int projector_height);

// What every device saw at one pose.
struct PoseObservations {
  BoardObservation photo;
  BoardObservation range_camera;     // in the range camera's white frame
  BoardObservation range_projector;  // projector pixels of the range camera's corners
  int projector_width = 0;
  int projector_height = 0;
};

PoseObservations observe_pose(const BoardSpec& board, const CapturePose& pose, int default_projector_width,
                              int default_projector_height);

}  // namespace facecap::calib
