#pragma once
// The feature step of photo_from_scan (photo_scan_motion.h), internal to fusion/.

#include <optional>
#include <opencv2/core.hpp>

#include "facecap/fusion/photo_scan_motion.h"

namespace facecap::fusion::detail {

// SIFT + PnP-RANSAC + LM on the 8-bit grey photo: the motion, or nothing when fewer than
// options.min_inliers features agree. Fills the feature counts of `out`.
std::optional<Rigid3d> feature_motion(const cv::Mat& photo_grey8, const structured_light::RangeScan& scan,
                                      const RigDevice& photo, const PhotoScanOptions& options, PhotoScanMotion& out);

}  // namespace facecap::fusion::detail
