#pragma once
// The raw scan folder (docs/formats.md "Raw scan frames"): one structured-light sequence as the
// range camera saw it. SCAN/sequence.json says what was projected; SCAN/frames/000.png, 001.png,
// ... are the camera frames in sequence order (8- or 16-bit grey, all of one size).
//
// A folder of images without sequence.json (such as a capture made with OpenCV's GrayCodePattern)
// is read in file-name order as opencv_graycode_layout() of the projector size given.

#include <filesystem>
#include <optional>
#include <opencv2/core.hpp>
#include <vector>

#include "facecap/structured_light/sequence.h"

namespace facecap::structured_light {

struct ScanFrames {
  PatternSequence sequence;
  std::vector<cv::Mat> images;  // CV_8UC1 or CV_16UC1, one per sequence frame, all of one size
  std::vector<std::filesystem::path> files;
  std::optional<SequenceExposure> exposure;  // when the scanner controlled the camera's exposure
};

// Reads a raw scan folder. `projector` (width, height) is required for a folder without
// sequence.json and, when given for one with it, must agree with it. The frames are decoded on
// OpenCV's thread pool (cv::setNumThreads; 1 reads them one by one on the calling thread), with the
// same frames and, on bad input, the same error either way: the first bad frame in sequence order.
// Throws facecap::Error: file_not_found (no folder), usage (no sequence.json and no projector size),
// malformed (an unreadable or truncated image, colour depth other than 8/16 bits),
// inconsistent (a frame missing or extra, frames of different sizes, projector size mismatch).
ScanFrames read_scan_frames(const std::filesystem::path& dir, std::optional<cv::Size> projector = std::nullopt);

// Writes sequence.json and frames/NNN.png (each atomically). Throws facecap::Error: inconsistent
// (frame count or sizes), io.
void write_scan_frames(const std::filesystem::path& dir, const PatternSequence& sequence,
                       const std::vector<cv::Mat>& images,
                       const std::optional<SequenceExposure>& exposure = std::nullopt);

// The file name of frame i inside SCAN/frames/: "000.png" ...
std::string scan_frame_name(int i);

}  // namespace facecap::structured_light
