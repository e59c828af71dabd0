#pragma once
// The range camera's exposure, set from white frames before a sequence: the most signal the face
// can give without clipping it. Dark skin returns a fraction of the projector's light that light
// skin does, and a fixed exposure that suits one leaves the other's stripes in the noise or
// clipped; a lab's operator would otherwise set it by eye for every person.
//
// The control shows black, then white, takes a frame of each, and counts as lit the pixels whose
// white exceeds their black by `min_lit_contrast` of full scale (the face and whatever else the
// projector reaches; the room's light alone is not). The `percentile` of the lit pixels' white is
// the face's bright end; the exposure is scaled so that it lands at `target_level` of full scale
// (the range camera is linear: its signal, room light included, scales with the exposure), and
// measured again until it is within `tolerance`, or the limits stop it. A white frame with that
// percentile at full scale says only that the exposure is too long, so it is halved. The camera
// keeps the exposure for the sequence that follows.
//
// Threads: runs on the calling thread; the devices are used from it only.

#include <optional>
#include <string>

#include "facecap/devices/camera.h"
#include "facecap/devices/projector.h"
#include "facecap/structured_light/acquire.h"
#include "facecap/structured_light/sequence.h"

namespace facecap::structured_light {

struct ExposureControlOptions {
  double target_level = 0.85;  // where the face's bright end should sit, share of full scale
  double percentile = 0.99;    // which of the lit pixels is the bright end
  double tolerance = 0.06;     // done when the bright end is within this share of the target
  double min_lit_contrast = 0.02;  // white minus black, share of full scale, for a pixel to count as lit
  double min_lit_fraction = 0.002;  // fewer lit pixels than this share of the frame: nothing to expose for
  // The exposure's limits: the device's range, or shorter than its longest where the subject has
  // to hold still through the sequence (a face for ~60 frames).
  double min_exposure_us = 10;
  double max_exposure_us = 100000;
  // The exposure to start from; unset: the camera's own, as its frames report it.
  std::optional<double> start_exposure_us;
  int max_white_frames = 5;

  bool IsValid(std::string* error) const;
};

// Sets `camera`'s exposure for the face in front of it (see above) and returns what it did. Does
// not take ownership of the devices; leaves the projector blank and the camera idle.
// Throws facecap::Error: usage (options), unsupported_setting (a camera whose frames report no
// exposure when no start is given; the device refusing an exposure within the limits), and the
// devices' errors.
SequenceExposure control_exposure(devices::Camera& camera, devices::Projector& projector,
                                  const ExposureControlOptions& options, const AcquisitionOptions& acquisition = {});

// What a white and a black frame of the same exposure say (the measurement above), for tests and
// reports. `white` and `black` are CV_8UC1 or CV_16UC1 of one size.
struct WhiteFrameLevel {
  double bright_level = 0;  // the lit pixels' percentile, share of full scale
  long lit_pixels = 0;
  bool clipped = false;     // the percentile is at full scale
};
WhiteFrameLevel measure_white_frame(const cv::Mat& white, const cv::Mat& black, const ExposureControlOptions& options);

}  // namespace facecap::structured_light
