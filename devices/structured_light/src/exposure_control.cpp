#include "facecap/structured_light/exposure_control.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <thread>
#include <vector>

#include "facecap/core/error.h"

namespace facecap::structured_light {
namespace {

// Stops the camera and blanks the projector however the control ends (neither may throw here:
// a device already gone has nothing left to stop).
struct Cleanup {
  devices::Camera& camera;
  devices::Projector& projector;
  ~Cleanup() {
    camera.stop();
    try {
      projector.blank();
    } catch (...) {
    }
  }
};

// One frame of `pattern`, shown and triggered as acquire_sequence does; the camera is streaming.
devices::Frame frame_of(devices::Camera& camera, devices::Projector& projector, const cv::Mat& pattern, int i,
                        const AcquisitionOptions& options) {
  projector.show(pattern, i);
  if (options.extra_settle.count() > 0) std::this_thread::sleep_for(options.extra_settle);
  camera.trigger_software();
  devices::Frame frame = camera.next_frame(options.frame_timeout);
  if (frame.meta.pattern_index >= 0 && frame.meta.pattern_index != i)
    throw Error(ErrorKind::incomplete_frame, camera.info().uri,
                "exposure control: the frame of pattern " + std::to_string(frame.meta.pattern_index) +
                    " came for pattern " + std::to_string(i));
  if (frame.image.channels() == 3) cv::cvtColor(frame.image, frame.image, cv::COLOR_BGR2GRAY);
  return frame;
}

// The exposure that brings `level` to the target, within the limits.
double next_exposure(double exposure_us, const WhiteFrameLevel& level, const ExposureControlOptions& o) {
  double next = exposure_us * 4;  // nothing lit: the face is too dark to see yet
  if (level.clipped) next = exposure_us / 2;
  else if (level.lit_pixels > 0 && level.bright_level > 0) next = exposure_us * o.target_level / level.bright_level;
  return std::clamp(next, o.min_exposure_us, o.max_exposure_us);
}

}  // namespace

bool ExposureControlOptions::IsValid(std::string* error) const {
  std::string why;
  if (!(target_level > 0.05 && target_level < 1)) why = "target_level must be 0.05..1 (share of full scale)";
  else if (!(percentile > 0 && percentile < 1)) why = "percentile must be between 0 and 1";
  else if (!(tolerance > 0 && tolerance < 0.5)) why = "tolerance must be between 0 and 0.5";
  else if (!(min_lit_contrast > 0 && min_lit_contrast < 1)) why = "min_lit_contrast must be between 0 and 1";
  else if (!(min_lit_fraction >= 0 && min_lit_fraction < 1)) why = "min_lit_fraction must be 0..1";
  else if (!(min_exposure_us > 0 && max_exposure_us >= min_exposure_us)) why = "exposure limits must be 0 < min <= max (us)";
  else if (start_exposure_us && !(*start_exposure_us >= min_exposure_us && *start_exposure_us <= max_exposure_us))
    why = "start exposure must lie within the limits";
  else if (max_white_frames < 1 || max_white_frames > 20) why = "max_white_frames must be 1..20";
  if (error) *error = why;
  return why.empty();
}

WhiteFrameLevel measure_white_frame(const cv::Mat& white, const cv::Mat& black, const ExposureControlOptions& o) {
  CV_Assert(white.size() == black.size() && white.type() == black.type() && white.channels() == 1);
  const double full_scale = white.depth() == CV_16U ? 65535.0 : 255.0;
  cv::Mat w, b;
  white.convertTo(w, CV_32F, 1.0 / full_scale);
  black.convertTo(b, CV_32F, 1.0 / full_scale);
  std::vector<float> lit;
  for (int y = 0; y < w.rows; ++y) {
    const float* pw = w.ptr<float>(y);
    const float* pb = b.ptr<float>(y);
    for (int x = 0; x < w.cols; ++x)
      if (pw[x] - pb[x] > o.min_lit_contrast) lit.push_back(pw[x]);
  }
  WhiteFrameLevel out;
  if (lit.size() < o.min_lit_fraction * double(w.total())) return out;
  out.lit_pixels = static_cast<long>(lit.size());
  const auto nth = lit.begin() + static_cast<std::ptrdiff_t>(o.percentile * double(lit.size() - 1));
  std::nth_element(lit.begin(), nth, lit.end());
  out.bright_level = *nth;
  out.clipped = *nth >= 1.0 - 0.5 / full_scale;
  return out;
}

SequenceExposure control_exposure(devices::Camera& camera, devices::Projector& projector,
                                  const ExposureControlOptions& o, const AcquisitionOptions& acquisition) {
  std::string why;
  if (!o.IsValid(&why)) throw Error(ErrorKind::usage, "exposure control options", why);
  if (!acquisition.IsValid(&why)) throw Error(ErrorKind::usage, "acquisition options", why);
  // White and black as a sequence shows them (255 and 0), indexed 0 and 1 for the frames' check.
  const devices::ProjectorInfo projector_info = projector.info();
  const cv::Mat white(projector_info.height, projector_info.width, CV_8UC1, cv::Scalar(255));
  const cv::Mat black(projector_info.height, projector_info.width, CV_8UC1, cv::Scalar(0));
  if (o.start_exposure_us) camera.set_exposure_us(*o.start_exposure_us);
  Cleanup cleanup{camera, projector};
  camera.set_trigger(devices::TriggerSource::software);
  SequenceExposure out;
  out.target_level = o.target_level;
  out.percentile = o.percentile;
  double exposure_us = o.start_exposure_us.value_or(0);
  while (out.white_frames < o.max_white_frames) {
    // Streaming only for the two frames: some cameras cannot change their exposure while streaming.
    camera.start(2);
    const devices::Frame b = frame_of(camera, projector, black, 1, acquisition);
    const devices::Frame w = frame_of(camera, projector, white, 0, acquisition);
    camera.stop();
    ++out.white_frames;
    if (exposure_us <= 0) exposure_us = w.meta.exposure_us;
    if (!(exposure_us > 0))
      throw Error(ErrorKind::unsupported_setting, camera.info().uri,
                  "reports no exposure in its frames: exposure control needs a start exposure");
    const WhiteFrameLevel level = measure_white_frame(w.image, b.image, o);
    out.bright_level = level.bright_level;
    out.lit_pixels = level.lit_pixels;
    const bool on_target = level.lit_pixels > 0 && !level.clipped &&
                           std::abs(level.bright_level / o.target_level - 1) <= o.tolerance;
    const double next = next_exposure(exposure_us, level, o);
    out.at_limit = !on_target && next == exposure_us;
    if (on_target || out.at_limit) break;
    camera.set_exposure_us(next);
    exposure_us = next;
  }
  out.exposure_us = exposure_us;
  return out;
}

}  // namespace facecap::structured_light
