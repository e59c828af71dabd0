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

// Checks, without reading pixels, that a raw scan folder holds every frame of its sequence
// (sequence.json's frames, or for a folder without it the OpenCV GrayCodePattern layout of the
// default projector size), so that a captures folder with one incomplete pose fails at once,
// before any pose is decoded. Throws facecap::Error: file_not_found, inconsistent (naming the
// folder), malformed / unsupported_version (sequence.json).
void check_scan(const std::filesystem::path& scan_dir, int default_projector_width, int default_projector_height);

// What every device saw at one pose. The range finder's scan is read and decoded with
// devices/structured_light (read_scan_frames, decode); the range camera's view of the board is
// the sequence's white frame.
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
