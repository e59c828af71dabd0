#pragma once
// A take's registered range surface as the wireframe fitting reads it: the scan in the photo
// camera's frame, resampled as a point map aligned to the photo (one 3D point and normal per photo
// pixel, where the scan covers it), so that "the surface along a pixel's ray" is one lookup.
//
// The registration hands over either a depth map aligned to the photo or the scan's points already
// moved into the photo camera's frame; both become the same point map.

#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "facecap/core/camera_model.h"

namespace facecap::fusion {

struct SurfaceSample {
  Eigen::Vector3d point;   // photo camera frame, metres
  Eigen::Vector3d normal;  // unit, facing the camera
};

class RangeSurface {
 public:
  RangeSurface() = default;

  // `depth`: CV_32F of the camera's size, z in the photo camera's frame (metres), NaN where the
  // scan has no point. Each pixel's point lies on its ray through the full lens model. Throws
  // facecap::Error (inconsistent) for a map of another size or type, or an unusable camera.
  static RangeSurface from_depth(const cv::Mat& depth, const CameraModel& camera);

  // `points`: the scan's points in the photo camera's frame (metres), one column each. Each pixel
  // keeps the nearest point that projects into it (as it is, up to half a pixel off its ray), then pixels left empty between drawn
  // ones (the scan samples the face a little more sparsely than the photo in places) are filled
  // from their 3x3 neighbourhood when at least three of its points agree in depth. Throws
  // facecap::Error (inconsistent) for an unusable camera.
  static RangeSurface from_points(const Eigen::Matrix3Xf& points, const CameraModel& camera);

  // The surface where the ray through `pixel` meets it: the point map interpolated bilinearly,
  // with its normal (for a map from points, a point of the surface within half a pixel of the ray). Empty where any of the four pixels has no point or they straddle a depth step
  // (more than `max_step_m` apart along z: a silhouette or a hole's edge).
  std::optional<SurfaceSample> sample(const Eigen::Vector2d& pixel, double max_step_m = 0.004) const;

  // The point map's point nearest to `point` (3D distance) among the pixels within `window_px` of
  // the pixel `point` projects to, with its normal; empty when none has a normal. For a point whose
  // own ray misses the scan by a little: beyond the silhouette of steep skin, beside a hole.
  std::optional<SurfaceSample> nearest(const Eigen::Vector3d& point, int window_px) const;

  const CameraModel& camera() const { return camera_; }
  const cv::Mat& depth() const { return depth_; }  // CV_32F, z of the point map, NaN where none
  long point_count() const;

 private:
  void build_normals();

  CameraModel camera_;
  cv::Mat depth_;    // CV_32F
  cv::Mat points_;   // CV_32FC3, NaN where none
  cv::Mat normals_;  // CV_32FC3, NaN where none
};

}  // namespace facecap::fusion
