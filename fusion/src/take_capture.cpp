#include "facecap/fusion/take_capture.h"

#include "facecap/core/error.h"
#include "facecap/core/image_io.h"
#include "facecap/structured_light/scan_frames.h"

namespace facecap::fusion {
namespace fs = std::filesystem;
namespace sl = structured_light;

namespace {

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

void check_size(const std::string& take, const std::string& what, const cv::Size& seen, const CameraModel& model,
                const std::string& device) {
  if (seen.width == model.width() && seen.height == model.height()) return;
  throw Error(ErrorKind::inconsistent, "take " + take,
              what + " is " + size_text(seen.width, seen.height) + " but the rig's " + device + " is " +
                  size_text(model.width(), model.height()));
}

// The rig's devices against the take's files, before anything is decoded.
void check_rig(const std::string& take, const Rig& rig, const cv::Mat& photo, const sl::ScanFrames& frames) {
  for (const char* device : {"photo", "range_camera", "range_projector"})
    if (!rig.find(device)) throw Error(ErrorKind::inconsistent, "take " + take, std::string("the rig has no ") + device);
  check_size(take, "photo.png", photo.size(), rig.require("photo").model, "photo camera");
  if (!frames.images.empty())
    check_size(take, "the scan's frames", frames.images.front().size(), rig.require("range_camera").model,
               "range camera");
  const CameraModel& projector = rig.require("range_projector").model;
  check_size(take, "the scan's sequence", {frames.sequence.width(), frames.sequence.height()}, projector, "projector");
}

}  // namespace

TakeCapture read_take(const fs::path& take_dir, const std::string& name, const Rig& rig,
                      const sl::ScannerProfile& profile) {
  TakeCapture take;
  take.name = name;
  try {
    take.photo = read_image(take_dir / "photo.png");
    const sl::ScanFrames frames = sl::read_scan_frames(take_dir / "scan");
    check_rig(name, rig, take.photo, frames);
    take.scan = sl::process_scan(frames, rig, profile, (take_dir / "scan").string()).range;
  } catch (const Error& e) {
    if (e.subject() == "take " + name) throw;
    throw Error(e.kind(), "take " + name, e.subject() + ": " + e.problem());
  }
  return take;
}

}  // namespace facecap::fusion
