#pragma once
// From files on disk to calibration views: the image list a command is given, read and detected
// with one board, sizes checked.

#include <filesystem>
#include <string>
#include <vector>

#include "facecap/calib/board_detector.h"
#include "facecap/calib/camera_calibration.h"

namespace facecap::calib {

// The images named: files as given, folders expanded to their .png/.jpg/.jpeg/.tif/.tiff/.bmp/.pgm
// files in name order. Throws facecap::Error: file_not_found (a missing path), malformed (no image).
std::vector<std::filesystem::path> collect_images(const std::vector<std::string>& inputs);

struct DetectedViews {
  int width = 0;
  int height = 0;
  std::vector<CalibrationView> views;  // one per image, named by its path
};

// Reads and detects every image. Throws facecap::Error: file_not_found / malformed (an unreadable
// image), inconsistent (an image whose size differs from the first one's, naming both).
DetectedViews detect_views(const BoardSpec& board, const std::vector<std::filesystem::path>& images,
                           const BoardDetectorOptions& options = {});

}  // namespace facecap::calib
