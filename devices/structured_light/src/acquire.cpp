// Synchronised acquisition: show, settle, trigger, take, check the pattern index.
#include "facecap/structured_light/acquire.h"

#include <opencv2/imgproc.hpp>
#include <thread>

#include "facecap/core/error.h"
#include "facecap/core/progress.h"

namespace facecap::structured_light {
namespace {

// Stops the camera and blanks the projector however the scan ends.
struct Cleanup {
  devices::Camera& camera;
  devices::Projector& projector;
  ~Cleanup() {
    try {
      camera.stop();
    } catch (...) {  // a device already gone has nothing left to stop
    }
    try {
      projector.blank();
    } catch (...) {
    }
  }
};

cv::Mat as_grey(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return grey;
}

}  // namespace

bool AcquisitionOptions::IsValid(std::string* error) const {
  if (frame_timeout.count() <= 0) {
    if (error) *error = "frame_timeout must be positive";
    return false;
  }
  if (extra_settle.count() < 0) {
    if (error) *error = "extra_settle must not be negative";
    return false;
  }
  return true;
}

ScanFrames acquire_sequence(devices::Camera& camera, devices::Projector& projector, const PatternSequence& sequence,
                            const AcquisitionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "acquisition options", why);
  const devices::ProjectorInfo pinfo = projector.info();
  if (pinfo.width != sequence.width() || pinfo.height != sequence.height())
    throw Error(ErrorKind::inconsistent, pinfo.uri,
                "is " + std::to_string(pinfo.width) + "x" + std::to_string(pinfo.height) + " but the sequence is for " +
                    std::to_string(sequence.width()) + "x" + std::to_string(sequence.height()));
  const std::string cam = camera.info().uri;
  ScanFrames scan;
  scan.sequence = sequence;
  Cleanup cleanup{camera, projector};
  camera.set_trigger(devices::TriggerSource::software);
  camera.start(2);
  Progress progress("scanning", static_cast<std::size_t>(sequence.size()));
  int previous_index = -1;
  for (int i = 0; i < sequence.size(); ++i) {
    projector.show(sequence.render(i), i);
    if (options.extra_settle.count() > 0) std::this_thread::sleep_for(options.extra_settle);
    camera.trigger_software();
    devices::Frame frame = camera.next_frame(options.frame_timeout);
    const int got = frame.meta.pattern_index;
    const std::string at = "pattern " + std::to_string(i) + " of " + std::to_string(sequence.size()) + ": ";
    if (got != i) {
      std::string what;
      if (got < 0) what = "the frame records no pattern index";
      else if (got == previous_index) what = "a second frame of pattern " + std::to_string(got) + " arrived (duplicate)";
      else if (got < i) what = "a late frame of pattern " + std::to_string(got) + " arrived";
      else what = "a frame of pattern " + std::to_string(got) + " arrived, so the frame of this one is missing";
      throw Error(ErrorKind::incomplete_frame, cam, at + what + "; the scan is abandoned rather than mis-decoded");
    }
    if (frame.image.empty()) throw Error(ErrorKind::incomplete_frame, cam, at + "empty frame");
    cv::Mat grey = as_grey(frame.image);
    if (!scan.images.empty() && grey.size() != scan.images.front().size())
      throw Error(ErrorKind::inconsistent, cam, at + "frame size changed during the scan");
    scan.images.push_back(grey.clone());  // the device may reuse its buffer
    previous_index = got;
    progress.step();
  }
  progress.done();
  return scan;
}

}  // namespace facecap::structured_light
