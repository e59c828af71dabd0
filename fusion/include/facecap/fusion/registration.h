#pragma once
// Photo-range registration of a session's takes: each take's scan moved into the photo camera's
// frame by the rig extrinsics, then by the head motion between its scan and its photo
// (photo_scan_motion.h), then by the head motion between its photo and the neutral's photo
// (scan_alignment.h over the rigid areas, rigid_areas.h), so that every take's surface stands in
// the neutral's head pose: the rig frame at the neutral photo's instant. Beside it, the take's depth
// map aligned to its own photo (aligned_depth.h), for the texture.
//
//   neutral_from_take = the rig frame at the neutral photo's instant from the one at this take's
//   neutral_from_scan = neutral_from_take * photo_from_scan: moves RangeScan::xyz into the neutral's pose
//
// Accuracy on the virtual rig: docs/accuracy.md ("Registration"). Threads: each call runs on the
// calling thread (the rasteriser and OpenCV's filters use OpenCV's pool inside it) and keeps no
// state, so takes may be registered side by side. Nothing here takes ownership of its arguments.

#include <opencv2/core.hpp>
#include <string>

#include "facecap/core/rig.h"
#include "facecap/core/rigid3.h"
#include "facecap/fusion/aligned_depth.h"
#include "facecap/fusion/photo_scan_motion.h"
#include "facecap/fusion/scan_alignment.h"
#include "facecap/fusion/take_capture.h"

namespace facecap::fusion {

struct RegistrationOptions {
  PhotoScanOptions photo_scan;
  ScanAlignmentOptions alignment;
  AlignedDepthOptions depth;
  int alignment_stride = 1;  // area_points: every n-th range pixel each way
  bool IsValid(std::string* error) const;
};

struct TakeRegistration {
  std::string take;
  PhotoScanMotion photo_scan;
  ScanAlignment to_neutral;  // for the neutral itself: identity, with no points
  Rigid3d neutral_from_take;
  AlignedDepth depth;  // in the take's own photo
  Rigid3d neutral_from_scan() const { return neutral_from_take * photo_scan.photo_from_scan; }
  std::string FullReport() const;
};

// The neutral: its photo-vs-scan motion and depth map; neutral_from_take is the identity.
// Throws facecap::Error naming the take (one line): usage (options), malformed (photo and scan do
// not match), inconsistent (sizes).
TakeRegistration register_neutral(const TakeCapture& neutral, const Rig& rig, const RegistrationOptions& options = {});

// Another take against the registered neutral: its own photo-vs-scan motion, then its scan's rigid
// areas (`take_mask`, in its photo) aligned to the neutral's (`neutral_mask`, in the neutral's
// photo; rigid_area_mask from each photo's landmarks). Masks are CV_8U of the photo's size; empty
// ones use the whole scans. Same throws as register_neutral.
TakeRegistration register_take(const TakeCapture& take, const cv::Mat& take_mask, const TakeCapture& neutral,
                               const TakeRegistration& neutral_registration, const cv::Mat& neutral_mask, const Rig& rig,
                               const RegistrationOptions& options = {});

}  // namespace facecap::fusion
