#pragma once
// A take as registration reads it from its session folder (docs/formats.md "Session directory"):
// the photo, and the range scan decoded and triangulated with the rig through the scanner's
// pipeline (structured_light/scanner.h), exactly as `facecap scan` processes a raw scan folder.

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include "facecap/core/rig.h"
#include "facecap/structured_light/scanner.h"
#include "facecap/structured_light/triangulate.h"

namespace facecap::fusion {

struct TakeCapture {
  std::string name;
  cv::Mat photo;                      // as stored: 8- or 16-bit, BGR or grey, the rig's photo size
  structured_light::RangeScan scan;   // rig frame at the scan's instant
};

// Reads TAKE_DIR/photo.png and TAKE_DIR/scan/ and processes the scan with `profile` over the rig's
// range_camera and range_projector. Throws facecap::Error naming the take, one line: file_not_found
// (photo or scan missing), malformed (unreadable, or a scan that does not decode), inconsistent (the
// rig lacks a device, or its photo, range camera or projector size differs from the take's files).
TakeCapture read_take(const std::filesystem::path& take_dir, const std::string& name, const Rig& rig,
                      const structured_light::ScannerProfile& profile = {});

}  // namespace facecap::fusion
