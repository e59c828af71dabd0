// Synchronised acquisition: show, settle, trigger, take, check the pattern index.
#include "facecap/structured_light/acquire.h"

#include <opencv2/imgproc.hpp>
#include <thread>

#include "facecap/core/error.h"
#include "facecap/core/progress.h"

namespace facecap::structured_light {
namespace {

// Runs `step` of a scan's cleanup, which must not throw: a device already gone has nothing left
// to stop.
template <typename Step>
void quietly(Step&& step) noexcept {
  try {
    step();
  } catch (...) {
  }
}

// Stops the camera and blanks the projector however the scan ends.
struct Cleanup {
  devices::Camera& camera;
  devices::Projector& projector;
  ~Cleanup() {
    quietly([&] { camera.stop(); });
    quietly([&] { projector.blank(); });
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
  if (extra_frame_wait.count() <= 0) {
    if (error) *error = "extra_frame_wait must be positive";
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

namespace {

struct TriggeredCleanup {
  devices::Camera& camera;
  TriggeringProjector& projector;
  ~TriggeredCleanup() {
    quietly([&] { projector.stop(); });
    quietly([&] { camera.stop(); });
  }
};

}  // namespace

ScanFrames acquire_sequence_triggered(devices::Camera& camera, TriggeringProjector& projector,
                                      const PatternSequence& sequence, const AcquisitionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "acquisition options", why);
  const cv::Size psize = projector.size();
  if (psize.width != sequence.width() || psize.height != sequence.height())
    throw Error(ErrorKind::inconsistent, projector.uri(),
                "is " + std::to_string(psize.width) + "x" + std::to_string(psize.height) + " but the sequence is for " +
                    std::to_string(sequence.width()) + "x" + std::to_string(sequence.height()));
  const std::string cam = camera.info().uri;
  const int n = sequence.size();
  ScanFrames scan;
  scan.sequence = sequence;
  TriggeredCleanup cleanup{camera, projector};
  projector.load(sequence);
  camera.set_trigger(devices::TriggerSource::hardware);
  // Every frame of the sequence may queue up before the host takes one, and one more buffer
  // catches a doubled trigger rather than losing it.
  camera.start(n + 1);
  projector.play();
  Progress progress("scanning (hardware trigger)", static_cast<std::size_t>(n));
  std::uint64_t first_counter = 0;
  for (int i = 0; i < n; ++i) {
    const std::string at = "pattern " + std::to_string(i) + " of " + std::to_string(n) + ": ";
    devices::Frame frame;
    try {
      frame = camera.next_frame(options.frame_timeout);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::timeout) throw;
      throw Error(ErrorKind::incomplete_frame, cam,
                  at + "no frame within " + std::to_string(options.frame_timeout.count()) + " ms: only " +
                      std::to_string(i) + " of " + std::to_string(n) +
                      " triggers reached the camera (a missed trigger); the scan is abandoned rather than mis-decoded");
    }
    if (i == 0) first_counter = frame.meta.sequence;
    const std::uint64_t expected = first_counter + static_cast<std::uint64_t>(i);
    if (frame.meta.sequence != expected)
      throw Error(ErrorKind::incomplete_frame, cam,
                  at + "the camera's frame counter jumped from " + std::to_string(expected - 1) + " to " +
                      std::to_string(frame.meta.sequence) + " (a dropped frame); the scan is abandoned rather than mis-decoded");
    // Some cameras (the virtual rig's) know the pattern too: it must agree with the trigger order.
    if (frame.meta.pattern_index >= 0 && frame.meta.pattern_index != i)
      throw Error(ErrorKind::incomplete_frame, cam,
                  at + "the frame in this trigger's place shows pattern " + std::to_string(frame.meta.pattern_index) +
                      "; the scan is abandoned rather than mis-decoded");
    if (frame.image.empty()) throw Error(ErrorKind::incomplete_frame, cam, at + "empty frame");
    cv::Mat grey = as_grey(frame.image);
    if (!scan.images.empty() && grey.size() != scan.images.front().size())
      throw Error(ErrorKind::inconsistent, cam, at + "frame size changed during the scan");
    scan.images.push_back(grey.clone());  // the device may reuse its buffer
    progress.step();
  }
  // One frame more than patterns means some pulse triggered twice, and from there on the order no
  // longer tells which frame shows which pattern.
  bool extra = false;
  try {
    camera.next_frame(options.extra_frame_wait);
    extra = true;
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::timeout) throw;
  }
  if (extra)
    throw Error(ErrorKind::incomplete_frame, cam,
                "a frame more than the " + std::to_string(n) +
                    " patterns arrived (a doubled trigger), so frames cannot be matched to patterns by trigger order; "
                    "the scan is abandoned rather than mis-decoded");
  progress.done();
  return scan;
}

}  // namespace facecap::structured_light
