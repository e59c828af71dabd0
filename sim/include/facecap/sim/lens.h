#pragma once
// A real lens in two steps: the scene is drawn through an ideal pinhole at `supersample` times the
// sensor's resolution, over the whole (wider) field the distorted lens sees; then every sensor
// sub-pixel looks up the pinhole image through the inverse of the Brown-Conrady distortion, and
// the sub-pixels are averaged into sensor pixels (area anti-aliasing).

#include <opencv2/core.hpp>

#include "facecap/core/camera_model.h"
#include "facecap/sim/raster.h"

namespace facecap::sim {

struct LensView {
  CameraModel model;  // the real camera (with distortion)
  int supersample = 2;
  Pinhole pinhole;    // the ideal camera the scene is drawn with
  cv::Mat map_x, map_y;  // CV_32F, (height*ss) x (width*ss): pinhole pixel of each sensor sub-pixel

  // Pinhole pixel of a normalised undistorted coordinate (x/z, y/z).
  cv::Point2d pinhole_pixel(double x, double y) const { return {pinhole.fx * x + pinhole.cx, pinhole.fy * y + pinhole.cy}; }
};

// Builds the view; the maps cost one Newton inversion per sub-pixel, so build once per camera.
LensView make_lens_view(const CameraModel& model, int supersample);

// The sensor-resolution image (same type as `pinhole_image`, float) of a pinhole rendering.
cv::Mat through_lens(const LensView& view, const cv::Mat& pinhole_image);

}  // namespace facecap::sim
