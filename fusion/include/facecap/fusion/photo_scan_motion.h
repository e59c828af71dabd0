#pragma once
// The head motion between a take's scan and its photo: the subject sways in the second between
// them, so the scan, moved into the photo camera's frame by the rig extrinsics alone, lands a little
// off the face in the photo.
//
// Method, in two steps:
//  1. Features, where they suffice: SIFT (Lowe 2004) in the white frame and in the photo, each
//     white-frame feature matched among the photo's features near where it would appear without
//     motion (Lowe's ratio test among those), the matches' 3D points put into the photo camera by
//     PnP with RANSAC (solvePnPRansac, started at no motion) and Levenberg-Marquardt on the
//     inliers. On a face at a few hundred pixels the skin has too little texture for enough
//     matches; then the refinement starts at no motion.
//  2. Photometric refinement (always): every scan point carries the white frame's value at its
//     pixel; the pose is found where those values agree with the photo's at the points'
//     projections. Both images are first normalised locally (minus the Gaussian local mean, over
//     the local standard deviation), which takes out the two lightings' slow shading (the projector
//     from the left for the white frame, the studio lights for the photo) and their gains and keeps
//     the albedo's detail both share (brows, lids, lips, nostrils, skin texture where resolved).
//     Gauss-Newton with Huber weights over the six pose parameters plus a gain and an offset,
//     coarse to fine (both images blurred per level), over the points the photo camera sees at the
//     current pose (facing it, not behind the scan's own surface drawn into the photo) and inside
//     the scan's outline by a margin (the head's outline is a different curve on the skin from each
//     camera). A photo sees motion along its axis poorly (1 mm nearer at 0.7 m grows the face by
//     0.14 %), so that motion has a Gaussian prior centred on no motion, 1 mm wide: a seated
//     person's sway in the second between photo and scan.
// Figures: docs/accuracy.md ("Registration").

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "facecap/core/rig.h"
#include "facecap/core/rigid3.h"
#include "facecap/structured_light/triangulate.h"

namespace facecap::fusion::detail {
// Pixel sizes are at 320 px wide and scale with the photo's width.
struct PhotometricOptions {
  // Local normalisation's Gaussian sigma: 2 px (6 at 1280) is finer than the shading of the nose's
  // or the brows' relief and coarser than the albedo's marks.
  double normalise_px = 2.0;
  std::vector<double> levels_px = {3, 1.5, 0.7};  // coarse to fine: the blur of each level
  int iterations = 15;                            // Gauss-Newton steps per level
  double depth_prior_m = 0.001;                   // sigma of the motion along the photo camera's axis
  // Samples this far inside the scan's outline: at 2 px the outline pulled the face 1.2-1.4 mm
  // along the photo's axis (320x256); 8 px leaves the face's interior.
  int margin_px = 8;
};
}  // namespace facecap::fusion::detail

namespace facecap::fusion {

struct PhotoScanOptions {
  int max_features = 6000;       // SIFT keypoints per image (the strongest)
  double ratio = 0.8;            // Lowe's ratio test, among the candidates in the search window
  // Candidates lie within this fraction of the photo's width of where the feature would be without
  // motion: 4 % is 51 px at 1280 wide, ~15 mm on the face, twice the largest sway expected between
  // a photo and its scan (a few degrees about the neck) plus the rig's calibration error.
  double search_radius = 0.04;
  double ransac_px = 2.0;        // RANSAC and final inlier threshold, photo px
  // Fewer inliers: the features are not used and the refinement starts at no motion. 30: on the
  // virtual face at 640x512, 13-20 inliers at ~1 px RMS started it 2-3 mm off, worse than no motion.
  int min_inliers = 30;
  // The photometric refinement (below): local normalisation and blur levels at 320 px wide.
  detail::PhotometricOptions photometric;
  // More motion than this between a photo and its scan: the images do not show one face (refused).
  double max_motion_deg = 8, max_motion_mm = 30;
  // Less correlation than this between the photo's and the white frame's normalised values at the
  // final pose: the images do not show one face (refused). The virtual subject's takes give 0.71-0.82
  // at 320x256; a photo of noise, which the refinement still fits within the motion limits at
  // 1280x1024, gives about 0.
  double min_correlation = 0.3;
  bool IsValid(std::string* error) const;
};

struct PhotoScanMotion {
  // The rig frame at the photo's instant from the rig frame at the scan's: photo_from_scan * p moves a
  // scan point (RangeScan::xyz) to where that skin was when the photo was taken.
  Rigid3d photo_from_scan;
  int photo_features = 0, scan_features = 0;  // detected (scan: with a 3D point)
  int matches = 0, inliers = 0;
  double feature_rms_px = 0;  // reprojection RMS of the feature inliers
  bool from_features = false;  // the refinement started at the features' motion (else at no motion)
  long photometric_samples = 0;  // scan points compared with the photo at the last level
  double photometric_rms = 0;    // their robust residual RMS, in normalised grey levels
  double photometric_correlation = 0;  // of the two images' normalised values there
  std::string FullReport() const;
};

// Throws facecap::Error: usage (options), inconsistent (the photo or scan not of the rig's sizes),
// malformed (fewer than min_inliers inliers: the images do not show one face).
PhotoScanMotion estimate_photo_from_scan(const cv::Mat& photo, const structured_light::RangeScan& scan, const Rig& rig,
                                         const PhotoScanOptions& options = {});

}  // namespace facecap::fusion
