#pragma once
// Where a rig's range projector meets what its range camera sees: from a camera pixel and its true
// depth, the surface point in the projector's frame and the projector pixel on it. Accuracy tests
// count only the pixels the projector lights, since no decoder can decode the others.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "facecap/core/rig.h"

namespace facecap::test {

struct ProjectorSight {
  Eigen::Vector3d point;  // the surface point, projector frame, metres
  Eigen::Vector2d pixel;  // the projector pixel through it, inside the projector's image
};

class RangeProjectorSight {
 public:
  // The rig's range_camera and range_projector. Throws facecap::Error (inconsistent) when one is missing.
  explicit RangeProjectorSight(const Rig& rig);

  // For camera pixel (x, y) seeing depth `z` (range camera frame, metres): nothing when z is not
  // finite, the pixel has no ray, or the point falls outside the projector's image.
  std::optional<ProjectorSight> at(int x, int y, double z) const;

  const CameraModel& camera() const { return camera_; }
  const CameraModel& projector() const { return projector_; }

 private:
  CameraModel camera_, projector_;
  Rigid3d projector_from_camera_;
};

// Which camera pixels of the true depth map `truth` (CV_32F, range camera) the projector lights:
// projected into the projector, inside its image, and not behind a nearer point of the surface
// there (a z-buffer at projector resolution, 3x3 splats, 3 mm tolerance). CV_8U, 255 where lit.
// The ground truth covers every surface pixel the camera sees; only these can be decoded.
cv::Mat projector_lit(const cv::Mat& truth, const Rig& rig);

// A scan's depth against the truth over the lit pixels.
struct DepthAccuracy {
  double rms_m = 0;  // over the pixels both have
  long lit = 0;      // lit pixels with a true depth
  long both = 0;     // of those, the ones the scan has a depth for
  double coverage() const { return lit > 0 ? double(both) / double(lit) : 0.0; }
};
DepthAccuracy compare_depth(const cv::Mat& truth, const cv::Mat& depth, const cv::Mat& lit);

}  // namespace facecap::test
