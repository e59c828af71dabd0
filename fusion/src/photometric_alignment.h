#pragma once
// The photometric refinement of photo_from_scan, internal to fusion/ (the method: photo_scan_motion.h).

#include <opencv2/core.hpp>
#include <vector>

#include "facecap/core/rig.h"
#include "facecap/core/rigid3.h"
#include "facecap/fusion/photo_scan_motion.h"

namespace facecap::fusion::detail {

struct PhotometricResult {
  Rigid3d photo_from_scan;
  long samples = 0;        // scan points used at the last level
  double rms = 0;          // robust residual RMS at the last level (normalised units)
  int iterations = 0;
  double correlation = 0;  // of the photo's and the white frame's values at the end (agreement())
};

PhotometricResult refine_photometric(const cv::Mat& photo_grey8, const structured_light::RangeScan& scan, const Rig& rig,
                                     const Rigid3d& start, const PhotometricOptions& options = {});

}  // namespace facecap::fusion::detail
