#pragma once
// Rigid registration of one take's scan to another's, restricted to the face's rigid areas
// (rigid_areas.h): PCL's ICP with the point-to-plane objective (IterativeClosestPointWithNormals),
// which slides along the skin instead of pinning the sampling of one scan to the other's, in stages
// of shrinking correspondence distance (coarse to fine). Points whose closest partner is further
// than the stage's distance do not pull: what the expression moved inside the areas (the skin above
// raised brows, a wrinkling nose) falls out once the rigid skin has locked on.
//
// The points of both scans are taken at their photo's instant (each scan moved by its own
// photo_from_scan, photo_scan_motion.h) and inside a mask of photo pixels, so the result maps the
// rig frame at one photo's instant to the other's: for a take against the neutral,
// neutral_from_take.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "facecap/core/rig.h"
#include "facecap/core/rigid3.h"
#include "facecap/structured_light/triangulate.h"

namespace facecap::fusion {

// Scan points with normals, rig frame at one instant.
struct AreaPoints {
  Eigen::Matrix3Xf points, normals;
  long size() const { return long(points.cols()); }
};

// The points of `scan` (those with a normal) moved by photo_from_scan, whose photo pixel lies inside
// `mask` (CV_8U of the photo's size, nonzero inside; empty: every point), every `stride`-th
// range-camera pixel each way. Built on the scan's PCL cloud (structured_light/pcl_adapter.h).
// Throws facecap::Error (inconsistent) for a mask not of the photo's size.
AreaPoints area_points(const structured_light::RangeScan& scan, const Rigid3d& photo_from_scan, const Rig& rig,
                       const cv::Mat& mask, int stride = 1);

struct ScanAlignmentOptions {
  // Correspondence distance per stage, metres: 12 mm catches the largest sway between takes (a few
  // degrees about the neck, a few millimetres), 4 mm and 1.5 mm keep only the skin that fits.
  std::vector<double> stages_m = {0.012, 0.004, 0.0015};
  int max_iterations = 30;  // per stage
  bool IsValid(std::string* error) const;
};

struct ScanAlignment {
  Rigid3d target_from_source;
  long source_points = 0, target_points = 0;
  long inliers = 0;         // source points within the last stage's distance of the target
  double inlier_share = 0;  // inliers / source points
  double rms_m = 0;         // point-to-plane residual RMS of the inliers
  bool converged = false;   // PCL's verdict on the last stage
  std::string FullReport() const;
};

// Aligns `source` to `target`, starting at `initial` (target_from_source). Throws facecap::Error:
// usage (options), malformed (fewer than 30 points in either: the areas missed the scans).
ScanAlignment align_areas(const AreaPoints& source, const AreaPoints& target, const ScanAlignmentOptions& options = {},
                          const Rigid3d& initial = Rigid3d::identity());

}  // namespace facecap::fusion
